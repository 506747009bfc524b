# Build-system checks (label build): -ffast-math is refused, and rotkit
# works as a subproject without changing its parent.
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  add_test(NAME fastmath_refused
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_fastmath.sh ${CMAKE_C_COMPILER} ${PROJECT_SOURCE_DIR})
endif()
if(NOT ROTKIT_SANITIZE AND NOT ROTKIT_TSAN)
  add_test(NAME subproject_consumer
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_subproject.sh ${PROJECT_SOURCE_DIR}
            ${CMAKE_C_COMPILER} ${CMAKE_GENERATOR})
endif()
