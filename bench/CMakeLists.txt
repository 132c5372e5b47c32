# Benchmarks (make bench); never part of the tests.
add_executable(bench_fabrication bench_fabrication.cpp)
target_link_libraries(bench_fabrication PRIVATE rotpatch::fabrication rotpatch::examples)
rotpatch_warnings(bench_fabrication)
