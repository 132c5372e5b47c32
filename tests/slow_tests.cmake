# The slow tests (label `slow`): measured with `ctest -j2` on the shared 2-core machine, seconds
# in the comments. Everything else is `quick` (tests/test_labels.cmake).
set(ROTPATCH_SLOW_TESTS
)
