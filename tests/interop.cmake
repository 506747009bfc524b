# The README's Eigen and cglm recipes (section "From Eigen and glm/cglm")
# compile and give the same rotations as rotkit; each test exists only when
# its library is found (neither is needed to build rotkit). Skipped in the
# sanitizer builds, whose static library needs the sanitizer runtimes.
if(NOT ROTKIT_SANITIZE AND NOT ROTKIT_TSAN)
  find_path(ROTKIT_EIGEN_INCLUDE Eigen/Geometry PATH_SUFFIXES eigen3)
  include(CheckLanguage)
  check_language(CXX)
  if(ROTKIT_EIGEN_INCLUDE AND CMAKE_CXX_COMPILER)
    add_test(NAME readme_eigen COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_readme_interop.sh
      ${PROJECT_SOURCE_DIR}/README.md cpp ${PROJECT_SOURCE_DIR}/include
      $<TARGET_FILE:rotkit_static> ${CMAKE_CXX_COMPILER} -std=c++14 -I${ROTKIT_EIGEN_INCLUDE})
    set_tests_properties(readme_eigen PROPERTIES LABELS build)
  endif()
  find_path(ROTKIT_CGLM_TEST_INCLUDE cglm/cglm.h)
  if(ROTKIT_CGLM_TEST_INCLUDE)
    add_test(NAME readme_cglm COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_readme_interop.sh
      ${PROJECT_SOURCE_DIR}/README.md "c cglm" ${PROJECT_SOURCE_DIR}/include
      $<TARGET_FILE:rotkit_static> ${CMAKE_C_COMPILER} -std=c11 -Wall -Wextra -Werror
      -I${ROTKIT_CGLM_TEST_INCLUDE})
    set_tests_properties(readme_cglm PROPERTIES LABELS build)
  endif()
endif()
