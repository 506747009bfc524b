# ABI hygiene: exported symbols, header as C/C++/cdef, version agreement.
include(CheckLanguage)
check_language(CXX)
set(ROTKIT_ABI_CXX "")
if(CMAKE_CXX_COMPILER)
  set(ROTKIT_ABI_CXX ${CMAKE_CXX_COMPILER})
endif()
find_program(ROTKIT_NM nm)
if(ROTKIT_NM AND NOT ROTKIT_SANITIZE AND NOT ROTKIT_TSAN)
  add_test(NAME abi_hygiene COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_abi.sh
    $<TARGET_FILE:rotkit> ${PROJECT_SOURCE_DIR}/include ${CMAKE_C_COMPILER} ${ROTKIT_ABI_CXX})
  set_tests_properties(abi_hygiene PROPERTIES ENVIRONMENT "ROTKIT_PROJECT_VERSION=${PROJECT_VERSION}")
endif()
