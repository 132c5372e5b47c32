# Benchmarks (make bench); never part of the tests.
add_executable(bench_fabrication bench_fabrication.cpp)
target_link_libraries(bench_fabrication PRIVATE rotpatch::fabrication rotpatch::examples)
rotpatch_warnings(bench_fabrication)
add_executable(bench_fit bench_fit.cpp)
target_link_libraries(bench_fit PRIVATE rotpatch::geometry rotpatch::examples)
rotpatch_warnings(bench_fit)
