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
target_link_libraries(rotkit_bench PRIVATE rotkit_static rotkit_warnings)
