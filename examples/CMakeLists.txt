# Example programs and the rotkit command.
#
#   rotkit_exutil  trajectory readers/writers, atomic output, SVG plots
#                  (examples/rotkit/*.c other than rotkit_cli.c), shared by
#                  the programs below; not installed.
#   rotkit_cli     the `rotkit` command (installed; executable name rotkit).
#   examples/*.c   one example program each: core_tour, stabilize (the
#                  Quick start demo), keyframes.
# Tests of all of these: tests/test_cli.cmake.
add_library(rotkit_exutil STATIC
  rotkit/trajio.c rotkit/outfile.c rotkit/svgplot.c)
target_include_directories(rotkit_exutil PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/rotkit)
rotkit_program(rotkit_exutil)
target_link_libraries(rotkit_exutil PUBLIC rotkit_static)

add_executable(rotkit_cli rotkit/rotkit_cli.c)
set_target_properties(rotkit_cli PROPERTIES OUTPUT_NAME rotkit)
rotkit_program(rotkit_cli)
target_link_libraries(rotkit_cli PRIVATE rotkit_exutil rotkit_static)
# Installed only when asked (ROTKIT_INSTALL_CLI: default ON at top level,
# OFF in a parent project).
if(ROTKIT_INSTALL_CLI)
  install(TARGETS rotkit_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

file(GLOB ROTKIT_EXAMPLE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
foreach(src ${ROTKIT_EXAMPLE_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  rotkit_program(${name})
  target_link_libraries(${name} PRIVATE rotkit_exutil rotkit_static)
  target_compile_definitions(${name} PRIVATE ROT_EXAMPLE_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
endforeach()

# Checks of trajio's number printing and timestamp conversions (ctest
# trajio_check).
add_executable(trajio_check rotkit/trajio_check.c)
rotkit_program(trajio_check)
target_link_libraries(trajio_check PRIVATE rotkit_exutil rotkit_static)
