# Benchmarks (make bench); never part of the tests.
add_executable(bench_fit bench_fit.cpp)
target_link_libraries(bench_fit PRIVATE rotpatch::geometry rotpatch::examples)
rotpatch_warnings(bench_fit)

add_executable(bench_run bench_run.cpp)
target_link_libraries(bench_run PRIVATE rotpatch::geometry rotpatch::examples)
rotpatch_warnings(bench_run)

add_executable(bench_fabrication bench_fabrication.cpp)
target_link_libraries(bench_fabrication PRIVATE rotpatch::fabrication rotpatch::examples)
rotpatch_warnings(bench_fabrication)
add_executable(bench_export bench_export.cpp)
target_link_libraries(bench_export PRIVATE rotpatch::exporters rotpatch::fabrication rotpatch::examples)
rotpatch_warnings(bench_export)
