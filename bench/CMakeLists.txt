# One benchmark program, bench/bench_main.c, plus one bench_<module>.c per
# module; each module file defines void bench_<module>(bench_ctx *). The list
# of modules is derived from the file names and passed to the main file.
file(GLOB ROTKIT_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.c)
list(REMOVE_ITEM ROTKIT_BENCH_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bench_main.c)
set(mods "")
foreach(src ${ROTKIT_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  string(REPLACE "bench_" "" mod ${name})
  string(APPEND mods "X(${mod})")
endforeach()
add_executable(rotkit_bench bench_main.c ${ROTKIT_BENCH_SOURCES})
target_include_directories(rotkit_bench PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(rotkit_bench PRIVATE "BENCH_MODULES=${mods}"
  ROT_EXAMPLE_DATA="${PROJECT_SOURCE_DIR}/examples/data")
rotkit_program(rotkit_bench)
target_link_libraries(rotkit_bench PRIVATE rotkit_static)

# Optional side-by-side rows (bench_curve.c): Eigen 3's Quaterniond::slerp
# through a small C++ file exposing extern "C" loops, and cglm's
# glm_quat_slerp (header-only C, float). Each is used only when found; the
# build does not need either.
option(ROTKIT_BENCH_COMPARE "Compare against Eigen 3 / cglm in the benchmark when installed" ON)
if(ROTKIT_BENCH_COMPARE)
  find_package(Eigen3 3.3 QUIET NO_MODULE)
  include(CheckLanguage)
  check_language(CXX)
  if(TARGET Eigen3::Eigen AND CMAKE_CXX_COMPILER)
    enable_language(CXX)
    # Its own object library: the project's C warning flags do not apply to
    # C++, and Eigen's headers are not ours to keep warning-free.
    add_library(rotkit_bench_eigen OBJECT eigen_slerp.cpp eigen_many.cpp)
    target_link_libraries(rotkit_bench_eigen PRIVATE Eigen3::Eigen)
    set_target_properties(rotkit_bench_eigen PROPERTIES CXX_STANDARD 14)
    target_sources(rotkit_bench PRIVATE $<TARGET_OBJECTS:rotkit_bench_eigen>)
    target_compile_definitions(rotkit_bench PRIVATE ROTKIT_BENCH_EIGEN=1)
    set_target_properties(rotkit_bench PROPERTIES LINKER_LANGUAGE CXX)
    message(STATUS "rotkit_bench: Eigen ${Eigen3_VERSION} side-by-side rows enabled")
  endif()
  find_path(ROTKIT_CGLM_INCLUDE cglm/cglm.h)
  if(ROTKIT_CGLM_INCLUDE)
    target_include_directories(rotkit_bench SYSTEM PRIVATE ${ROTKIT_CGLM_INCLUDE})
    target_compile_definitions(rotkit_bench PRIVATE ROTKIT_BENCH_CGLM=1)
    message(STATUS "rotkit_bench: cglm side-by-side rows enabled")
  endif()
endif()
