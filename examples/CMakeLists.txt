# rotpatch::examples — generators of exact and free-form test surfaces (used by tests, the CLI's
# built-in examples and the benchmarks).
add_library(rotpatch_examples
  generators/c1_assembly.cpp
  generators/c1_sweep.cpp
  generators/grid_layout.cpp
  generators/quad_region.cpp
  generators/showcase.cpp
  generators/sampling.cpp
  generators/surfaces.cpp
)
add_library(rotpatch::examples ALIAS rotpatch_examples)
target_link_libraries(rotpatch_examples PUBLIC rotpatch::geometry)
rotpatch_warnings(rotpatch_examples)
