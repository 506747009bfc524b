# rotkit: interpolation and smoothing of 3-D rotations (C11, libc + libm).
#
# CMake 3.16 or newer builds the project. CMakePresets.json is optional: its
# presets (file version 3) need CMake 3.21 or newer; plain
# `cmake -S . -B build` works with any supported CMake.
#
# Used as a subproject (add_subdirectory / FetchContent) rotkit sets nothing
# global: no CMAKE_C_STANDARD, no build type, no directory-wide flags; its
# tests, examples and benchmark are off and the `rotkit` command is not
# installed unless asked for. Only the targets rotkit / rotkit_static (and
# the aliases rotkit::rotkit / rotkit::rotkit_static) are meant for use.
cmake_minimum_required(VERSION 3.16)
# VERSION: 0.3.0 (0.2.0 changed the ABI with the refactor; 0.2.1 only added
# the smoothers in time; 0.3.0 changes what BEZIER and SQUAD compute (C1 at
# any spacing: rotation-vector offsets), grows rot_curve_options and
# rot_pose_curve_options to version 2 (version-1 callers still work) and
# adds the animation-curve functions, so the soname moves to 0.3).
# include/rotkit.h's ROT_VERSION_* must agree (the abi_hygiene test checks it).
project(rotkit VERSION 0.3.0 DESCRIPTION "Interpolation and smoothing of 3-D rotations" LANGUAGES C)

# ---- the library sources: THE one list ----------------------------------
# Every library source file is named here (no file(GLOB)): a new src/*.c
# must be added to this list. The SIMD kernels, once they exist, go here too
# (src/simd/*.c), compiled like the rest (see ROTKIT_SIMD below).
set(ROTKIT_SOURCES
  src/align.c
  src/bspline.c
  src/bspline_basis.c
  src/curve.c
  src/curve_bezier.c
  src/curve_many.c
  src/curve_gltf.c
  src/curve_slerp.c
  src/curve_spline.c
  src/curve_step.c
  src/cubic.c
  src/euler.c
  src/knots.c
  src/mean.c
  src/mean_iter.c
  src/mean_quat.c
  src/mean_table.c
  src/bspline_fit.c
  src/convert_n.c
  src/options.c
  src/pose_bspline.c
  src/pose_bspline_fit.c
  src/pose_curve.c
  src/pose_smooth.c
  src/pose_smooth_timed.c
  src/quat.c
  src/rotation_tools.c
  src/se3.c
  src/se3_jacobian.c
  src/slerp.c
  src/smooth.c
  src/smooth_exp.c
  src/smooth_quat.c
  src/smooth_timed.c
  src/smooth_window.c
  src/smooth_karcher.c
  src/so3.c
  src/stabilize.c
  src/svd3.c
  src/simd/dispatch.c
  src/simd/slerp_sse2.c
)
# Kernels for AVX2 + FMA (x86-64, GCC/Clang): compiled with -mavx2 -mfma,
# called only when the run-time dispatch (src/simd/dispatch.h) chose AVX2.
# Listed here, not in ROTKIT_SOURCES, because they get those flags; other
# targets compile none of them.
set(ROTKIT_AVX2_SOURCES
  src/pose_curve_avx2.c
  src/simd/mean_avx2.c
  src/simd/slerp_avx2.c
  src/simd/karcher_avx2.c
  src/simd/smooth_quat_avx2.c
  src/simd/smooth_svd_avx2.c
)
list(TRANSFORM ROTKIT_SOURCES PREPEND "${PROJECT_SOURCE_DIR}/")
list(TRANSFORM ROTKIT_AVX2_SOURCES PREPEND "${PROJECT_SOURCE_DIR}/")

# PROJECT_IS_TOP_LEVEL needs CMake 3.21; compute it for 3.16.
string(COMPARE EQUAL "${CMAKE_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}" ROTKIT_TOP_LEVEL)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
include(CheckLibraryExists)
include(${PROJECT_SOURCE_DIR}/cmake/rotkit_build.cmake)

option(ROTKIT_BUILD_TESTS "Build the Check test suites" ${ROTKIT_TOP_LEVEL})
option(ROTKIT_BUILD_EXAMPLES "Build the example programs and the rotkit command" ${ROTKIT_TOP_LEVEL})
option(ROTKIT_BUILD_BENCH "Build the benchmark program" ${ROTKIT_TOP_LEVEL})
option(ROTKIT_INSTALL "Install the library, its header and its CMake/pkg-config files" ON)
option(ROTKIT_INSTALL_CLI "Install the rotkit command (with ROTKIT_BUILD_EXAMPLES)" ${ROTKIT_TOP_LEVEL})
option(ROTKIT_SIMD "Use the SIMD code paths where the target has them (OFF: portable scalar code only)" ON)
option(ROTKIT_WERROR "Treat compiler warnings as errors (CI)" OFF)
option(ROTKIT_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ROTKIT_TSAN "Build everything with ThreadSanitizer (clang or gcc)" OFF)
option(ROTKIT_FUZZ "Build the libFuzzer harnesses (needs clang)" OFF)

if(ROTKIT_SANITIZE AND ROTKIT_TSAN)
  message(FATAL_ERROR "ROTKIT_SANITIZE and ROTKIT_TSAN cannot be combined")
endif()

# The build type is chosen here only when rotkit is the top-level project.
if(ROTKIT_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# ---- build settings (interface targets; see cmake/rotkit_build.cmake) -----
#   rotkit_fp        floating-point settings that must not change: every
#                    target of the project (library, tests, examples, bench)
#   rotkit_warnings  warning set (+ -Werror, sanitizers): every target
#   rotkit_libflags  extra warnings for the library's own sources only
add_library(rotkit_fp INTERFACE)
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  # No contraction into FMA (results must not depend on compiler, flags or
  # -march; see src/fpenv.h). Never -ffast-math: src/fpenv.h refuses it.
  target_compile_options(rotkit_fp INTERFACE -ffp-contract=off -fno-math-errno)
elseif(MSVC)
  target_compile_options(rotkit_fp INTERFACE /fp:precise)
endif()
if(NOT ROTKIT_SIMD)
  # Portable scalar code only; SIMD code checks #if !defined(ROTKIT_NO_SIMD).
  # On every target: tests include src/internal.h and must see the same code.
  target_compile_definitions(rotkit_fp INTERFACE ROTKIT_NO_SIMD=1)
endif()

add_library(rotkit_warnings INTERFACE)
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(rotkit_warnings INTERFACE
    -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wdouble-promotion
    -Wstrict-prototypes -Wmissing-prototypes)
  if(ROTKIT_WERROR)
    target_compile_options(rotkit_warnings INTERFACE -Werror)
  endif()
elseif(MSVC AND ROTKIT_WERROR)
  target_compile_options(rotkit_warnings INTERFACE /WX)
endif()
if(ROTKIT_SANITIZE)
  set(ROTKIT_SANITIZER_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
elseif(ROTKIT_TSAN)
  set(ROTKIT_SANITIZER_FLAGS -fsanitize=thread -fno-omit-frame-pointer)
else()
  set(ROTKIT_SANITIZER_FLAGS "")
endif()
if(ROTKIT_SANITIZER_FLAGS)
  target_compile_options(rotkit_warnings INTERFACE ${ROTKIT_SANITIZER_FLAGS})
  target_link_options(rotkit_warnings INTERFACE ${ROTKIT_SANITIZER_FLAGS})
endif()

add_library(rotkit_libflags INTERFACE)
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  # Library sources only (tests switch over enums with default: freely).
  target_compile_options(rotkit_libflags INTERFACE -Wswitch-enum)
endif()

# ---- the library: shared and static -------------------------------------
# Two object libraries, because the objects differ: the shared library's are
# compiled with ROT_BUILDING_SHARED (dllexport on Windows), the static
# library's with ROT_STATIC (no dllimport/dllexport). Both are
# position-independent (the static library may end up in a shared object)
# and hidden-visibility (only ROT_API symbols are exported).
# AVX2 kernels: only where the compiler takes per-file -mavx2 -mfma and the
# target is x86-64 (the dispatch then picks them at run time).
set(ROTKIT_HAVE_AVX2 OFF)
if(ROTKIT_SIMD AND CMAKE_C_COMPILER_ID MATCHES "GNU|Clang" AND
   CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set(ROTKIT_HAVE_AVX2 ON)
  set_source_files_properties(${ROTKIT_AVX2_SOURCES} PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
endif()
foreach(kind shared static)
  set(o rotkit_objects_${kind})
  if(ROTKIT_HAVE_AVX2)
    add_library(${o} OBJECT ${ROTKIT_SOURCES} ${ROTKIT_AVX2_SOURCES})
    target_compile_definitions(${o} PRIVATE ROTKIT_HAVE_AVX2=1)
  else()
    add_library(${o} OBJECT ${ROTKIT_SOURCES})
  endif()
  rotkit_c11(${o})
  set_target_properties(${o} PROPERTIES
    POSITION_INDEPENDENT_CODE ON C_VISIBILITY_PRESET hidden)
  target_include_directories(${o} PRIVATE ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${o} PRIVATE rotkit_fp rotkit_warnings rotkit_libflags)
endforeach()
target_compile_definitions(rotkit_objects_shared PRIVATE ROT_BUILDING_SHARED)
target_compile_definitions(rotkit_objects_static PRIVATE ROT_STATIC)

# libm by name ("m"), never by its absolute path: the exported targets must
# work on the consumer's machine.
if(WIN32 OR APPLE)
  set(ROTKIT_HAVE_LIBM OFF)
else()
  check_library_exists(m cos "" ROTKIT_HAVE_LIBM)
endif()

add_library(rotkit SHARED $<TARGET_OBJECTS:rotkit_objects_shared>)
add_library(rotkit_static STATIC $<TARGET_OBJECTS:rotkit_objects_static>)
foreach(t rotkit rotkit_static)
  rotkit_c11(${t})
  target_include_directories(${t} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  if(ROTKIT_SANITIZER_FLAGS)
    target_link_options(${t} PUBLIC "$<BUILD_INTERFACE:${ROTKIT_SANITIZER_FLAGS}>")
  endif()
endforeach()
if(ROTKIT_HAVE_LIBM)
  # The shared library records libm itself (DT_NEEDED); the static one
  # passes it on to whatever links it.
  target_link_libraries(rotkit PRIVATE m)
  target_link_libraries(rotkit_static PUBLIC m)
endif()
target_compile_definitions(rotkit_static INTERFACE ROT_STATIC)

# SOVERSION: while the major version is 0 every minor release may break the
# ABI (0.1 -> 0.2 does), so the soname carries major.minor: librotkit.so.0.2.
# From 1.0 on it will be the major version alone.
if(PROJECT_VERSION_MAJOR EQUAL 0)
  set(ROTKIT_SOVERSION "${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}")
else()
  set(ROTKIT_SOVERSION "${PROJECT_VERSION_MAJOR}")
endif()
set_target_properties(rotkit PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${ROTKIT_SOVERSION}
  C_VISIBILITY_PRESET hidden EXPORT_NAME rotkit)
# librotkit.so and librotkit.a on Unix (and MinGW: librotkit.dll.a is the
# import library); with MSVC rotkit.lib would be both the import library and
# the static library, so the static one is rotkit_static.lib.
if(MSVC)
  set(ROTKIT_STATIC_NAME rotkit_static)
else()
  set(ROTKIT_STATIC_NAME rotkit)
endif()
set_target_properties(rotkit_static PROPERTIES OUTPUT_NAME ${ROTKIT_STATIC_NAME} EXPORT_NAME rotkit_static)
add_library(rotkit::rotkit ALIAS rotkit)
add_library(rotkit::rotkit_static ALIAS rotkit_static)

# ---- install: library, header, CMake package, pkg-config ----------------
if(ROTKIT_INSTALL)
  install(TARGETS rotkit rotkit_static EXPORT rotkitTargets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(FILES include/rotkit.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT rotkitTargets NAMESPACE rotkit:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rotkit)
  configure_package_config_file(cmake/rotkitConfig.cmake.in
    ${PROJECT_BINARY_DIR}/rotkitConfig.cmake
    INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rotkit)
  # 0.x: a minor release breaks the ABI, so only the same major.minor is
  # compatible (SameMinorVersion); from 1.0 on, SameMajorVersion.
  if(PROJECT_VERSION_MAJOR EQUAL 0)
    set(ROTKIT_COMPAT SameMinorVersion)
  else()
    set(ROTKIT_COMPAT SameMajorVersion)
  endif()
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/rotkitConfigVersion.cmake
    COMPATIBILITY ${ROTKIT_COMPAT})
  install(FILES ${PROJECT_BINARY_DIR}/rotkitConfig.cmake ${PROJECT_BINARY_DIR}/rotkitConfigVersion.cmake
    DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rotkit)
  # The .pc file locates the prefix relative to itself, so it stays right
  # when the install is relocated (cmake --install --prefix DIR).
  file(RELATIVE_PATH ROTKIT_PC_TO_PREFIX "${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig" "${CMAKE_INSTALL_PREFIX}")
  string(REGEX REPLACE "/$" "" ROTKIT_PC_TO_PREFIX "${ROTKIT_PC_TO_PREFIX}")
  configure_file(cmake/rotkit.pc.in ${PROJECT_BINARY_DIR}/rotkit.pc @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/rotkit.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endif()

if(ROTKIT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ROTKIT_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(ROTKIT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(ROTKIT_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(ROTKIT_TOP_LEVEL)
  rotkit_check_source_list()
endif()
rotkit_summary()
