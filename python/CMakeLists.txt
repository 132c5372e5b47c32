# The Python module `rotpatch` (pybind11, numpy in and out): built into build/python/rotpatch/
# with the rest (PYTHONPATH=build/python), installed where Debian's python3 finds it, tested
# with pytest under ctest. See docs/python.md.
set(ROTPATCH_PYTHON_DIR "${PROJECT_BINARY_DIR}/python")

pybind11_add_module(rotpatch_python MODULE NO_EXTRAS src/rotpatch_module.cpp)
set_target_properties(rotpatch_python PROPERTIES
  OUTPUT_NAME _rotpatch
  LIBRARY_OUTPUT_DIRECTORY "${ROTPATCH_PYTHON_DIR}/rotpatch"
  CXX_VISIBILITY_PRESET hidden)
target_link_libraries(rotpatch_python PRIVATE rotpatch_cli_config rotpatch::geometry
  rotpatch::fabrication rotpatch::exporters rotpatch::version nlohmann_json::nlohmann_json)
rotpatch_warnings(rotpatch_python)
configure_file(rotpatch/__init__.py "${ROTPATCH_PYTHON_DIR}/rotpatch/__init__.py" COPYONLY)

# Debian's python3 reads PREFIX/lib/python3.X/dist-packages for PREFIX /usr/local and /usr
# alike (and /usr/lib/python3/dist-packages, Debian's own packages): one directory for both,
# whatever prefix `cmake --install --prefix` is given at install time.
set(default_dir "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages")
set(ROTPATCH_PYTHON_INSTALL_DIR "${default_dir}" CACHE STRING
  "Where the Python module is installed, relative to the prefix")
install(TARGETS rotpatch_python LIBRARY DESTINATION "${ROTPATCH_PYTHON_INSTALL_DIR}/rotpatch")
install(FILES rotpatch/__init__.py DESTINATION "${ROTPATCH_PYTHON_INSTALL_DIR}/rotpatch")

# pytest under ctest, one test per file (python/tests/test_<name>.py as Python.<name>), labelled
# quick or slow like the GoogleTest suites (tests/test_labels.cmake: slow at 4 s or more).
if(ROTPATCH_BUILD_TESTS)
  set(python_tests
    input quick         # bad input and options (0.3 s alone, 2 s in ctest -j2)
    formats slow        # the eight JSON outputs against docs/schemas/, newer majors refused (5-7 s)
    revolution slow     # cylinder and sphere cap: run, fit, fabricate, verify, export (13-40 s)
    cli_parity slow)    # the canopy against `rotpatch run`, `rotpatch fabricate`; the example (21-58 s)
  while(python_tests)
    list(POP_FRONT python_tests name label)
    add_test(NAME Python.${name}
      COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
        ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_${name}.py)
    set_tests_properties(Python.${name} PROPERTIES
      ENVIRONMENT "PYTHONPATH=${ROTPATCH_PYTHON_DIR};PYTHONDONTWRITEBYTECODE=1;ROTPATCH_CLI=$<TARGET_FILE:rotpatch>;ROTPATCH_EXAMPLE=${CMAKE_CURRENT_SOURCE_DIR}/examples/run_and_fabricate.py"
      LABELS "${label};python")
  endwhile()
endif()
