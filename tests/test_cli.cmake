# Tests of the rotkit command, the example programs and the Python bindings
# (included by tests/CMakeLists.txt). The targets are defined later, in
# examples/; $<TARGET_FILE:...> resolves at generate time, so order does
# not matter.
if(ROTKIT_BUILD_EXAMPLES)
  set(ROTKIT_DATA_FR1 ${PROJECT_SOURCE_DIR}/examples/data/tum-fr1-xyz)

  # The command on the recorded data and on broken inputs (tests/cli_test.sh:
  # plain sh + awk).
  add_test(NAME cli_rotkit
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:rotkit_cli>
            ${ROTKIT_DATA_FR1} ${CMAKE_CURRENT_BINARY_DIR}/cli_work)

  # File handling and resample on recorded files with duplicates and gaps
  # (tests/cli_io_test.sh: -o targets and signals, --at, --duplicates,
  # --max-gap, CSV headers, exact --rate times, exit codes).
  add_test(NAME cli_io
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli_io_test.sh $<TARGET_FILE:rotkit_cli>
            ${ROTKIT_DATA_FR1} ${CMAKE_CURRENT_SOURCE_DIR}/data
            ${CMAKE_CURRENT_BINARY_DIR}/cli_io_work)

  # smooth in seconds, across gaps, exp and the bounded correction, and the
  # streaming mean, against the library's batch functions
  # (tests/cli_smooth_test.sh; cli_smooth_ref prints the batch results).
  add_executable(cli_smooth_ref ${CMAKE_CURRENT_SOURCE_DIR}/cli_smooth_ref.c)
  rotkit_program(cli_smooth_ref)
  target_link_libraries(cli_smooth_ref PRIVATE rotkit_exutil rotkit_static)
  add_test(NAME cli_smooth
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli_smooth_test.sh $<TARGET_FILE:rotkit_cli>
            $<TARGET_FILE:cli_smooth_ref> ${ROTKIT_DATA_FR1}
            ${CMAKE_CURRENT_SOURCE_DIR}/data/fr1xyz_dups_gap.txt
            ${CMAKE_CURRENT_BINARY_DIR}/cli_smooth_work)

  # The README's Quick start demo writes no file outside build/.
  add_test(NAME quickstart_clean
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_quickstart.sh ${PROJECT_SOURCE_DIR}/README.md
            ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/quickstart_work)

  # Number printing and timestamp conversions of the trajectory writer.
  add_test(NAME trajio_check COMMAND trajio_check)

  # Smoke runs of the examples (each must exit 0 and write its plot).
  add_test(NAME example_core_tour COMMAND core_tour)
  add_test(NAME example_stabilize
    COMMAND stabilize --plot ${CMAKE_CURRENT_BINARY_DIR}/stabilize.svg)
  set_tests_properties(example_stabilize PROPERTIES
    PASS_REGULAR_EXPRESSION "wrote the plot to .*stabilize.svg")
  add_test(NAME example_stabilize_noise
    COMMAND stabilize --noise 0.5 --seed 3 --window 0.21 --kernel triweight --tau 0.03
            --max-correction 0.6 --plot ${CMAKE_CURRENT_BINARY_DIR}/stabilize-noise.svg)
  set_tests_properties(example_stabilize_noise PROPERTIES
    PASS_REGULAR_EXPRESSION "bounded +[0-9.]+ +[0-9.]+ +[0-9.]+ +0.60000 +[0-9.]+ +[0-9.]+")
  # EuRoC input (nanoseconds: the windows are in seconds all the same), a
  # given --max-gap, no plot
  add_test(NAME example_stabilize_euroc
    COMMAND sh -c "$<TARGET_FILE:rotkit_cli> smooth --width 1 --out-format euroc \"$1\" > \"$2\" && $<TARGET_FILE:stabilize> --format euroc --in \"$2\" --max-gap 0.05"
            sh ${ROTKIT_DATA_FR1}/groundtruth.txt ${CMAKE_CURRENT_BINARY_DIR}/stabilize-gt.csv)
  set_tests_properties(example_stabilize_euroc PROPERTIES
    PASS_REGULAR_EXPRESSION "110 ms at t = 10.17 s")
  # every gap, largest first, on the recorded file with repeated lines and
  # a 1 s cut-out
  add_test(NAME example_stabilize_gaps
    COMMAND stabilize --in ${CMAKE_CURRENT_SOURCE_DIR}/data/fr1xyz_dups_gap.txt --duplicates first)
  set_tests_properties(example_stabilize_gaps PROPERTIES
    PASS_REGULAR_EXPRESSION "2 steps longer than 0.1 s.*largest first.*\n +1010 ms at t = 20.00 s\n +110 ms at t = 10.17 s\n")
  add_test(NAME example_keyframes
    COMMAND keyframes --out ${CMAKE_CURRENT_BINARY_DIR}/keyframes.svg)
  # the program checks every curve's measured continuity against its
  # claim and prints MISMATCH (exit 1) otherwise; a pass regex makes ctest
  # ignore the exit code, so the failure is matched explicitly
  set_tests_properties(example_keyframes PROPERTIES
    PASS_REGULAR_EXPRESSION "spline +C2 .* C2 .*gltf-cubicspline +C1 .* C1 "
    FAIL_REGULAR_EXPRESSION "MISMATCH|evaluation failed")

  # Python bindings over numpy: run with a python3 that has numpy (the
  # first python3 on PATH may not: e.g. pyenv's, while Debian's does);
  # skipped (exit 77) when none has. Not under the sanitizers: an
  # ASan-instrumented library cannot be loaded into a plain interpreter.
  if(NOT ROTKIT_SANITIZE AND NOT ROTKIT_TSAN)
    set(ROTKIT_NUMPY_PYTHON "")
    foreach(py ${ROTKIT_PYTHON3} /usr/bin/python3 /usr/local/bin/python3)
      if(py AND EXISTS ${py} AND NOT ROTKIT_NUMPY_PYTHON)
        execute_process(COMMAND ${py} -c "import numpy"
          RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
        if(rc EQUAL 0)
          set(ROTKIT_NUMPY_PYTHON ${py})
        endif()
      endif()
    endforeach()
    if(NOT ROTKIT_NUMPY_PYTHON)
      set(ROTKIT_NUMPY_PYTHON ${ROTKIT_PYTHON3})
    endif()
    if(ROTKIT_NUMPY_PYTHON)
      add_test(NAME python_ffi_numpy
        COMMAND ${ROTKIT_NUMPY_PYTHON} ${PROJECT_SOURCE_DIR}/examples/python/ffi.py
                $<TARGET_FILE:rotkit> ${ROTKIT_DATA_FR1})
      set_tests_properties(python_ffi_numpy PROPERTIES SKIP_RETURN_CODE 77)
    endif()
  endif()
endif()
