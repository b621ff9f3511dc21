# Install rules and the exported package (find_package(tfgen)), issue 6:
#   bin/tfgen, bin/tfsim, bin/tfbuild (the commands the docs call installed;
#                          tfsim needs only a C++ compiler at run time)
#   lib/cmake/tfgen/       tfgenConfig.cmake, version, targets, tfgenAddController.cmake
#   share/tfgen/templates/ the templates compiled into tfgen (dependencies of the generation)
#   include/tfgen/runtime/{sim,tfloop}/ and lib/libtfgen_{sim,tfloop}.a: component `runtime`
# Included from the top-level CMakeLists.txt after the subdirectories.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(TFGEN_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/tfgen)
set(TFGEN_INSTALL_TEMPLATEDIR ${CMAKE_INSTALL_DATADIR}/tfgen/templates)

install(TARGETS tfgen EXPORT tfgenTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The runtime's commands: programs, not part of the exported package.
install(TARGETS tfsim tfbuild RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT tfgenTargets NAMESPACE tfgen:: DESTINATION ${TFGEN_INSTALL_CMAKEDIR})

get_property(tfgen_template_files GLOBAL PROPERTY TFGEN_TEMPLATE_FILES)
install(FILES ${tfgen_template_files} DESTINATION ${TFGEN_INSTALL_TEMPLATEDIR})
set(TFGEN_TEMPLATE_NAMES "")
foreach(f IN LISTS tfgen_template_files)
  get_filename_component(base "${f}" NAME)
  string(APPEND TFGEN_TEMPLATE_NAMES " ${base}")
endforeach()
string(STRIP "${TFGEN_TEMPLATE_NAMES}" TFGEN_TEMPLATE_NAMES)

# The closed-loop runtime and its headers (component `runtime`): the
# simulation core and the tuning-functions loop, with their folders kept
# (include/tfgen/runtime/sim, .../tfloop), installed only while everything
# they link is an imported target its config can find.
set(tfgen_runtime_libs tfgen_linalg tfgen_sim tfgen_tfloop)
set(tfgen_runtime_installable TRUE)
foreach(target IN LISTS tfgen_runtime_libs)
  get_target_property(links ${target} LINK_LIBRARIES)
  foreach(lib IN LISTS links)
    if(TARGET ${lib} AND NOT lib IN_LIST tfgen_runtime_libs)
      get_target_property(imported ${lib} IMPORTED)
      if(NOT imported)
        set(tfgen_runtime_installable FALSE)
        message(STATUS "tfgen: not installing the runtime component (${target} links the non-exported target ${lib})")
      endif()
    endif()
  endforeach()
endforeach()
if(tfgen_runtime_installable)
  foreach(folder sim tfloop)
    file(GLOB headers ${PROJECT_SOURCE_DIR}/runtime/${folder}/*.hpp)
    install(FILES ${headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/tfgen/runtime/${folder})
  endforeach()
  target_include_directories(tfgen_sim PUBLIC $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/tfgen/runtime>)
  set_target_properties(tfgen_sim PROPERTIES EXPORT_NAME runtime_sim)
  set_target_properties(tfgen_tfloop PROPERTIES EXPORT_NAME runtime_tfloop)
  set_target_properties(tfgen_runtime PROPERTIES EXPORT_NAME runtime)
  install(TARGETS tfgen_linalg tfgen_sim tfgen_tfloop tfgen_runtime EXPORT tfgenRuntimeTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(EXPORT tfgenRuntimeTargets NAMESPACE tfgen:: DESTINATION ${TFGEN_INSTALL_CMAKEDIR})
endif()

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/tfgenConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/tfgenConfig.cmake
  INSTALL_DESTINATION ${TFGEN_INSTALL_CMAKEDIR}
  PATH_VARS TFGEN_INSTALL_TEMPLATEDIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/tfgenConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES
  ${CMAKE_CURRENT_BINARY_DIR}/tfgenConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/tfgenConfigVersion.cmake
  ${PROJECT_SOURCE_DIR}/cmake/tfgenAddController.cmake
  ${PROJECT_SOURCE_DIR}/cmake/tfgenRunCertified.cmake
  DESTINATION ${TFGEN_INSTALL_CMAKEDIR})
