# `rotkit fit` end to end (tests/cli_fit_test.sh; included by
# tests/CMakeLists.txt like test_cli.cmake).
if(ROTKIT_BUILD_EXAMPLES)
  add_test(NAME cli_fit
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli_fit_test.sh $<TARGET_FILE:rotkit_cli>
            ${PROJECT_SOURCE_DIR}/examples/data/tum-fr1-xyz ${CMAKE_CURRENT_SOURCE_DIR}/data
            ${CMAKE_CURRENT_BINARY_DIR}/cli_fit_work)
endif()
