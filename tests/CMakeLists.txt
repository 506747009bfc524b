# Check test suites: every tests/test_*.c is one suite, one executable, one
# ctest entry. Check is found through pkg-config when it is there, otherwise
# by its header and library (tests/run.sh installs it where it is missing).
find_package(PkgConfig QUIET)
if(PKG_CONFIG_FOUND)
  pkg_check_modules(CHECK IMPORTED_TARGET check)
endif()
if(TARGET PkgConfig::CHECK)
  set(ROTKIT_CHECK_LIBS PkgConfig::CHECK)
else()
  find_path(CHECK_INCLUDE_DIR check.h)
  find_library(CHECK_LIBRARY NAMES check_pic check)
  if(NOT CHECK_INCLUDE_DIR OR NOT CHECK_LIBRARY)
    message(WARNING "The Check framework was not found: the test suites are not built. "
                    "tests/run.sh installs it (Debian: apt-get install check pkg-config).")
    return()
  endif()
  find_library(SUBUNIT_LIBRARY subunit)
  find_library(RT_LIBRARY rt)
  set(ROTKIT_CHECK_LIBS ${CHECK_LIBRARY})
  foreach(l SUBUNIT_LIBRARY RT_LIBRARY)
    if(${l})
      list(APPEND ROTKIT_CHECK_LIBS ${${l}})
    endif()
  endforeach()
  set(ROTKIT_CHECK_INCLUDE ${CHECK_INCLUDE_DIR})
endif()

find_package(Threads REQUIRED)
set(ROTKIT_TEST_DATA ${PROJECT_SOURCE_DIR}/tests/data)
set(ROTKIT_EXAMPLE_DATA ${PROJECT_SOURCE_DIR}/examples/data)

file(GLOB ROTKIT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.c)
foreach(src ${ROTKIT_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR}
    ${ROTKIT_CHECK_INCLUDE})
  target_compile_definitions(${name} PRIVATE
    ROT_TEST_DATA="${ROTKIT_TEST_DATA}" ROT_EXAMPLE_DATA="${ROTKIT_EXAMPLE_DATA}")
  rotkit_program(${name})
  target_link_libraries(${name} PRIVATE rotkit_static ${ROTKIT_CHECK_LIBS} Threads::Threads)
  add_test(NAME ${name} COMMAND ${name})
  # CK_FORK=no keeps ASan/TSan/valgrind reports in one process.
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "CK_FORK=no" TIMEOUT 600 LABELS unit)
endforeach()

# The shared library loaded from Python through ctypes (plain data, no numpy).
find_program(ROTKIT_PYTHON3 NAMES python3)
if(ROTKIT_PYTHON3 AND NOT ROTKIT_SANITIZE AND NOT ROTKIT_TSAN)
  add_test(NAME ffi_ctypes_smoke
    COMMAND ${ROTKIT_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/ffi_smoke.py $<TARGET_FILE:rotkit>)
endif()

# The Python package's pytest suite (python/tests) against the build tree's
# library, with a python3 that has numpy and pytest (Debian's python3-numpy,
# python3-pytest; python3-scipy for the comparisons with scipy); skipped
# (exit 77) when none has. Not under the sanitizers (an instrumented library
# cannot be loaded into a plain interpreter).
if(NOT ROTKIT_SANITIZE AND NOT ROTKIT_TSAN)
  set(ROTKIT_PYTEST_PYTHON "")
  foreach(py ${ROTKIT_PYTHON3} /usr/bin/python3 /usr/local/bin/python3)
    if(py AND EXISTS ${py} AND NOT ROTKIT_PYTEST_PYTHON)
      execute_process(COMMAND ${py} -c "import numpy, pytest"
        RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
      if(rc EQUAL 0)
        set(ROTKIT_PYTEST_PYTHON ${py})
      endif()
    endif()
  endforeach()
  if(NOT ROTKIT_PYTEST_PYTHON)
    set(ROTKIT_PYTEST_PYTHON ${ROTKIT_PYTHON3})
  endif()
  if(ROTKIT_PYTEST_PYTHON)
    add_test(NAME python_pytest
      COMMAND ${ROTKIT_PYTEST_PYTHON} ${PROJECT_SOURCE_DIR}/python/tests/run_suite.py
              $<TARGET_FILE:rotkit> ${PROJECT_SOURCE_DIR}/examples/data/tum-fr1-xyz)
    set_tests_properties(python_pytest PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
  endif()
endif()

# Extra test scripts registered by other parts of the project.
file(GLOB ROTKIT_TEST_CMAKE CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(f ${ROTKIT_TEST_CMAKE})
  include(${f})
endforeach()

# ---- labels (ctest -L / -LE) ---------------------------------------------
#   unit   the Check suites (test_*.c)
#   slow   test_scale (10^7 elements; minutes): CI legs other than the
#          README's command skip it with `ctest -LE slow`
#   build  build system, packaging and ABI: install, subproject, abi,
#          README snippets, -ffast-math refusal
#   cli    the rotkit command, the example programs
#   ffi    the shared library from Python
#   fuzz   replay of the fuzz corpora and regression inputs
if(TEST test_scale)
  set_tests_properties(test_scale PROPERTIES LABELS "unit;slow")
endif()
foreach(t install_consumer abi_hygiene readme_snippets fastmath_refused subproject_consumer)
  if(TEST ${t})
    set_tests_properties(${t} PROPERTIES LABELS build)
  endif()
endforeach()
foreach(t cli_rotkit cli_io trajio_check example_core_tour example_stabilize
          example_stabilize_noise example_keyframes cli_smooth quickstart_clean
          example_stabilize_euroc example_stabilize_gaps)
  if(TEST ${t})
    set_tests_properties(${t} PROPERTIES LABELS cli)
  endif()
endforeach()
foreach(t ffi_ctypes_smoke python_ffi_numpy python_pytest)
  if(TEST ${t})
    set_tests_properties(${t} PROPERTIES LABELS ffi)
  endif()
endforeach()
foreach(h ${ROTKIT_FUZZ_HARNESSES})
  get_filename_component(name ${h} NAME_WE)
  if(TEST replay_${name})
    set_tests_properties(replay_${name} PROPERTIES LABELS fuzz)
  endif()
endforeach()
