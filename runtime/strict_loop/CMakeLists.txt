# The strict-feedback closed loop of `tfsim strict` (issue 15): the true
# plant and the controller, both generated evals compiled through the
# cache, a reference with exact derivatives, V of spec section 3. Links the
# simulation core only; `tfsim strict` (cli/) generates the plant.
add_library(tfgen_strict_loop STATIC
  reference.cpp  # y_r ... y_r^(n): filtered step, sines, in closed form
  loop.cpp       # the loop X = (x, theta_hat, Q): plant, controller, V
  identity.cpp   # the tolerance of V(t) - V(0) + Q(t) = 0 from the integrator's
  run.cpp        # one run: integration, finite escape, the statistics
  record.cpp     # trajectory.csv columns, summary.json
  figures.cpp)   # figures.gp and its PNGs
target_link_libraries(tfgen_strict_loop PUBLIC tfgen_sim)
target_compile_options(tfgen_strict_loop PRIVATE -Wall -Wextra)
