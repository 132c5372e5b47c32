# Labels and scheduling of every test, read by ctest after the tests that gtest_discover_tests
# found (tests/CMakeLists.txt appends this file to TEST_INCLUDE_FILES):
#   slow   the tests named in ROTPATCH_SLOW_TESTS (longer than about 5 s on a shared 2-core
#          machine); `make test-quick` runs everything else, `ctest -L quick`
#   quick  every other test: a new test is quick until it is listed here
# ROTPATCH_SERIAL_TESTS run alone (RUN_SERIAL: they send signals at a moment of a run);
# ROTPATCH_THREADED_TESTS compare results at several thread counts and claim both cores.
include("${CMAKE_CURRENT_LIST_DIR}/slow_tests.cmake")

set(ROTPATCH_SERIAL_TESTS
  Interrupt.SigintStopsTheRunWithExit130AndNothingIsWritten
  Interrupt.APreviousRunInTheOutputDirectoryStaysAsItWas)
set(ROTPATCH_THREADED_TESTS
  FaceDirections.DeterministicWithThreads
  CliSegment.SameInputSeedGiveTheSameFilesWhateverTheThreads)

foreach(suite geometry_tests fabrication_tests exporters_tests cli_tests)
  foreach(test IN LISTS ${suite}_TESTS)
    if(test IN_LIST ROTPATCH_SLOW_TESTS)
      set_tests_properties("${test}" PROPERTIES LABELS "slow")
    else()
      set_tests_properties("${test}" PROPERTIES LABELS "quick")
    endif()
    if(test IN_LIST ROTPATCH_SERIAL_TESTS)
      set_tests_properties("${test}" PROPERTIES RUN_SERIAL TRUE)
    endif()
    if(test IN_LIST ROTPATCH_THREADED_TESTS)
      set_tests_properties("${test}" PROPERTIES PROCESSORS 2)
    endif()
  endforeach()
endforeach()
