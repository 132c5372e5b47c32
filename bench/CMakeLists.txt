# Benchmarks (make bench); never part of the tests.
add_executable(bench_run bench_run.cpp)
target_link_libraries(bench_run PRIVATE rotpatch::geometry rotpatch::examples)
rotpatch_warnings(bench_run)
add_executable(bench_fabrication bench_fabrication.cpp)
target_link_libraries(bench_fabrication PRIVATE rotpatch::fabrication rotpatch::examples)
rotpatch_warnings(bench_fabrication)
add_executable(bench_fit bench_fit.cpp)
target_link_libraries(bench_fit PRIVATE rotpatch::geometry rotpatch::examples)
rotpatch_warnings(bench_fit)

add_executable(bench_segment bench_segment.cpp)
target_link_libraries(bench_segment PRIVATE rotpatch::geometry rotpatch::examples)
get_filename_component(ROTPATCH_BENCH_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" ABSOLUTE)
target_compile_definitions(bench_segment PRIVATE ROTPATCH_SHARED_DIR="${ROTPATCH_BENCH_SHARED_DIR}")
rotpatch_warnings(bench_segment)

add_executable(bench_export bench_export.cpp)
target_link_libraries(bench_export PRIVATE rotpatch::exporters rotpatch::fabrication rotpatch::examples)
rotpatch_warnings(bench_export)

# `make bench` builds this target: every benchmark, and no test.
add_custom_target(rotpatch_bench)
add_dependencies(rotpatch_bench bench_run bench_fabrication bench_fit bench_segment bench_export)

add_executable(bench_scaling bench_scaling.cpp)
target_link_libraries(bench_scaling PRIVATE rotpatch::geometry rotpatch::examples)
rotpatch_warnings(bench_scaling)
add_dependencies(rotpatch_bench bench_scaling)

add_executable(bench_closeness bench_closeness.cpp)
target_link_libraries(bench_closeness PRIVATE rotpatch::geometry rotpatch::examples)
rotpatch_warnings(bench_closeness)
add_dependencies(rotpatch_bench bench_closeness)

add_executable(bench_io bench_io.cpp)
target_link_libraries(bench_io PRIVATE rotpatch::input)
rotpatch_warnings(bench_io)
add_dependencies(rotpatch_bench bench_io)
