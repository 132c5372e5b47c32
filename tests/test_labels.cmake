# Labels and scheduling of every test, read by ctest after the tests that gtest_discover_tests
# found (tests/CMakeLists.txt appends this file to TEST_INCLUDE_FILES):
#   slow   the tests named in ROTPATCH_SLOW_TESTS (4 s or longer on a shared 2-core
#          machine); `make test-quick` runs everything else, `ctest -L quick`
#   quick  every other test: a new test is quick until it is listed here
# ROTPATCH_SERIAL_TESTS run alone (RUN_SERIAL: they send signals at a moment of a run);
# ROTPATCH_THREADED_TESTS compare results at several thread counts and claim both cores.
include("${CMAKE_CURRENT_LIST_DIR}/slow_tests.cmake")

set(ROTPATCH_SERIAL_TESTS
  Interrupt.SigintStopsTheRunWithExit130AndNothingIsWritten
  Interrupt.APreviousRunInTheOutputDirectoryStaysAsItWas
  Interrupt.SigtermStopsTheRunWithExit143AndNothingIsWritten
  InterruptCommand.FabricateSigintLeavesAPreviousFabdirAsItWas
  InterruptCommand.FabricateSigtermIntoANewFabdirWritesNothing
  InterruptCommand.ASecondSignalAbortsAtOnceAndRemovesTheStagingDirectory
  InterruptCommand.ExportSigintDuringStepLeavesFabdirAsItWas
  InterruptCommand.ExportSigtermDuringDxfLeavesAPreviousExportAsItWas
  InterruptCommand.ReportSigtermWritesNoReport
  Interrupt.ASecondSigtermEndsTheSweepAndItsRuns)
set(ROTPATCH_THREADED_TESTS
  FaceDirections.DeterministicWithThreads
  CliSegment.SameInputSeedGiveTheSameFilesWhateverTheThreads
  CliThreads.RunFabricateAndExportWriteTheSameBytesAtOneTwoAndAllThreads)

# list(FIND) rather than if(IN_LIST): ctest reads this file with no policies set.
foreach(suite geometry_tests fabrication_tests exporters_tests cli_tests)
  foreach(test IN LISTS ${suite}_TESTS)
    list(FIND ROTPATCH_SLOW_TESTS "${test}" slow)
    list(FIND ROTPATCH_SERIAL_TESTS "${test}" serial)
    list(FIND ROTPATCH_THREADED_TESTS "${test}" threaded)
    if(slow GREATER -1)
      set_tests_properties("${test}" PROPERTIES LABELS "slow")
    else()
      set_tests_properties("${test}" PROPERTIES LABELS "quick")
    endif()
    if(serial GREATER -1)
      set_tests_properties("${test}" PROPERTIES RUN_SERIAL TRUE)
    endif()
    if(threaded GREATER -1)
      set_tests_properties("${test}" PROPERTIES PROCESSORS 2)
    endif()
  endforeach()
endforeach()
