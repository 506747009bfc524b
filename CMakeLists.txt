cmake_minimum_required(VERSION 3.16)
project(rotkit VERSION 0.1.0 DESCRIPTION "Interpolation and smoothing of 3-D rotations" LANGUAGES C)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

option(ROTKIT_BUILD_TESTS "Build the Check test suites" ON)
option(ROTKIT_BUILD_EXAMPLES "Build the example programs and the rotkit command" ON)
option(ROTKIT_BUILD_BENCH "Build the benchmark program" ON)
option(ROTKIT_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ROTKIT_FUZZ "Build the libFuzzer harnesses (needs clang)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)

# Warnings and hardening for every target of the project (never -ffast-math:
# it breaks NaN handling and the accuracy this library promises).
add_library(rotkit_warnings INTERFACE)
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(rotkit_warnings INTERFACE
    -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wdouble-promotion
    -Wstrict-prototypes -Wmissing-prototypes -fno-math-errno)
endif()
if(ROTKIT_SANITIZE)
  target_compile_options(rotkit_warnings INTERFACE
    -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(rotkit_warnings INTERFACE -fsanitize=address,undefined)
endif()

file(GLOB ROTKIT_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.c)

# One set of objects, compiled position-independent, for both libraries.
add_library(rotkit_objects OBJECT ${ROTKIT_SOURCES})
set_target_properties(rotkit_objects PROPERTIES
  POSITION_INDEPENDENT_CODE ON C_VISIBILITY_PRESET hidden)
target_include_directories(rotkit_objects PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
target_link_libraries(rotkit_objects PRIVATE rotkit_warnings)

find_library(ROTKIT_LIBM m)
find_package(Threads)

add_library(rotkit SHARED $<TARGET_OBJECTS:rotkit_objects>)
add_library(rotkit_static STATIC $<TARGET_OBJECTS:rotkit_objects>)
foreach(t rotkit rotkit_static)
  target_include_directories(${t} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  if(ROTKIT_LIBM)
    target_link_libraries(${t} PUBLIC ${ROTKIT_LIBM})
  endif()
  if(ROTKIT_SANITIZE)
    target_link_options(${t} PUBLIC -fsanitize=address,undefined)
  endif()
endforeach()
set_target_properties(rotkit PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  C_VISIBILITY_PRESET hidden EXPORT_NAME rotkit)
set_target_properties(rotkit_static PROPERTIES OUTPUT_NAME rotkit EXPORT_NAME rotkit_static)
add_library(rotkit::rotkit ALIAS rotkit)
add_library(rotkit::rotkit_static ALIAS rotkit_static)

# ---- install: library, header, CMake package, pkg-config ----------------
install(TARGETS rotkit rotkit_static EXPORT rotkitTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES include/rotkit.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT rotkitTargets NAMESPACE rotkit:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rotkit)
configure_package_config_file(cmake/rotkitConfig.cmake.in
  ${PROJECT_BINARY_DIR}/rotkitConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rotkit)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/rotkitConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/rotkitConfig.cmake ${PROJECT_BINARY_DIR}/rotkitConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rotkit)
# The .pc file locates the prefix relative to itself, so it stays right
# when the install is relocated (cmake --install --prefix DIR).
file(RELATIVE_PATH ROTKIT_PC_TO_PREFIX "${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig" "${CMAKE_INSTALL_PREFIX}")
string(REGEX REPLACE "/$" "" ROTKIT_PC_TO_PREFIX "${ROTKIT_PC_TO_PREFIX}")
configure_file(cmake/rotkit.pc.in ${PROJECT_BINARY_DIR}/rotkit.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/rotkit.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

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
