# Replay every fuzz harness over its seed corpus and its regression inputs
# (inputs that once found a bug) as ordinary tests, under whatever
# sanitizers this build uses. Harnesses that need extra sources name them in
# ROTKIT_FUZZ_EXTRA_<name> (set in tests/fuzz/extra.cmake).
include(${CMAKE_CURRENT_SOURCE_DIR}/fuzz/extra.cmake OPTIONAL)
file(GLOB ROTKIT_FUZZ_HARNESSES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_*.c)
foreach(src ${ROTKIT_FUZZ_HARNESSES})
  get_filename_component(name ${src} NAME_WE)
  file(GLOB inputs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${name}/*
                                     ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/regress/${name}/*)
  if(NOT inputs)
    continue()
  endif()
  add_executable(replay_${name} ${src} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/replay_main.c ${ROTKIT_FUZZ_EXTRA_${name}})
  target_include_directories(replay_${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/examples/rotkit)
  rotkit_program(replay_${name})
  target_link_libraries(replay_${name} PRIVATE rotkit_static)
  add_test(NAME replay_${name} COMMAND replay_${name} ${inputs})
endforeach()
