# The Part II closed loops (issue 13): x' = f + g u with a synthesised
# state feedback, the plant generated from the problem file. Links the
# simulation core only; `tfsim state` (cli/) generates the plant.
add_library(tfgen_state STATIC
  system.cpp     # the loop from two generated evals: plant and controller
  labels.cpp     # names beside values in summary.json and report.md
  run.cpp        # one run: outcome, time to converge, max |u|, min G
  portrait.cpp   # boundary starts and equilibria (Figures 6.3-6.5, 7.1)
  basin.cpp      # the seeded Monte Carlo over initial states
  roa.cpp        # a certified set {V < gamma}: inside, the counts, the curve
  roa_study.cpp  # its part of summary.json, report.md and the figures
  design.cpp     # an LMI design: |u| against --umax, the family over the vertices
  study.cpp      # summary.json
  report.cpp     # report.md
  figures.cpp)   # figures.gp and its PNGs
target_link_libraries(tfgen_state PUBLIC tfgen_sim PRIVATE tfgen_linalg)
target_compile_options(tfgen_state PRIVATE -Wall -Wextra)
