# Helpers of rotkit's own build (included by the top-level CMakeLists.txt).

# rotkit_c11(TARGET): strict C11 (-std=c11, no GNU extensions) on one
# target. Per target, never through CMAKE_C_STANDARD, so that a parent
# project including rotkit keeps its own settings.
function(rotkit_c11 tgt)
  target_compile_features(${tgt} PRIVATE c_std_11)
  set_target_properties(${tgt} PROPERTIES
    C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
endfunction()

# rotkit_program(TARGET): the settings every test, example and benchmark
# program of the project gets: C11, the floating-point settings and the
# warning set (not the library-only warnings).
function(rotkit_program tgt)
  rotkit_c11(${tgt})
  target_link_libraries(${tgt} PRIVATE rotkit_fp rotkit_warnings)
endfunction()

# Warn when a source file under src/ is missing from ROTKIT_SOURCES (the
# list is explicit; a file added by hand elsewhere would silently not be
# built). Only a check: the build never uses this glob.
function(rotkit_check_source_list)
  file(GLOB_RECURSE present RELATIVE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src/*.c)
  foreach(f ${present})
    if(NOT "${PROJECT_SOURCE_DIR}/${f}" IN_LIST ROTKIT_SOURCES AND
       NOT "${PROJECT_SOURCE_DIR}/${f}" IN_LIST ROTKIT_AVX2_SOURCES)
      message(WARNING "${f} is not in ROTKIT_SOURCES (CMakeLists.txt): it is not built")
    endif()
  endforeach()
endfunction()

function(rotkit_summary)
  if(ROTKIT_SIMD)
    set(simd "ON (SIMD code paths where the target has them)")
  else()
    set(simd "OFF (ROTKIT_NO_SIMD: portable scalar code only)")
  endif()
  if(ROTKIT_SANITIZE)
    set(san "address,undefined")
  elseif(ROTKIT_TSAN)
    set(san "thread")
  else()
    set(san "none")
  endif()
  if(ROTKIT_TOP_LEVEL)
    set(top "top-level project")
  else()
    set(top "subproject")
  endif()
  message(STATUS "rotkit ${PROJECT_VERSION} (soversion ${ROTKIT_SOVERSION}), ${top}")
  message(STATUS "  compiler      ${CMAKE_C_COMPILER_ID} ${CMAKE_C_COMPILER_VERSION}")
  message(STATUS "  build type    ${CMAKE_BUILD_TYPE}${CMAKE_CONFIGURATION_TYPES}")
  message(STATUS "  C flags       ${CMAKE_C_FLAGS}")
  message(STATUS "  SIMD          ${simd}")
  message(STATUS "  -Werror       ${ROTKIT_WERROR}")
  message(STATUS "  sanitizers    ${san}")
  message(STATUS "  tests ${ROTKIT_BUILD_TESTS}, examples ${ROTKIT_BUILD_EXAMPLES}, bench ${ROTKIT_BUILD_BENCH}, fuzz ${ROTKIT_FUZZ}")
  message(STATUS "  install ${ROTKIT_INSTALL}, install the rotkit command ${ROTKIT_INSTALL_CLI}")
endfunction()
