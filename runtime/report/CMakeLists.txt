# The sensitivity report (thesis Section 5.3): the closed loop plus the design
# DAG (CLN reference of u) and the symbolic analysis of the front end.
add_library(tfgen_report STATIC sensitivity.cpp nu.cpp fp_error.cpp report_run.cpp report.cpp poles.cpp session.cpp)
target_link_libraries(tfgen_report PUBLIC tfgen_tfloop tfgen_tf)
target_compile_options(tfgen_report PRIVATE -Wall -Wextra)
target_compile_definitions(tfgen_report PRIVATE TFGEN_VERSION="${PROJECT_VERSION}")
