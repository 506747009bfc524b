# The README's C snippets compile and run (each ```c block is a program).
# Skipped in the sanitizer build, whose static library needs the ASan runtime.
if(NOT ROTKIT_SANITIZE AND NOT ROTKIT_TSAN)
  add_test(NAME readme_snippets COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_readme.sh
    ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/include
    $<TARGET_FILE:rotkit_static> ${CMAKE_C_COMPILER})
endif()
