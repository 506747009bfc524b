# libFuzzer harnesses (ROTKIT_FUZZ=ON, clang only). Each fuzz_*.c is linked
# with the library sources compiled with the fuzzer and sanitizer flags.
# Harnesses that need more sources name them in ROTKIT_FUZZ_EXTRA_<name>.
if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "ROTKIT_FUZZ needs clang (configure with CC=clang)")
endif()
include(${CMAKE_CURRENT_SOURCE_DIR}/extra.cmake OPTIONAL)
set(ROTKIT_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -g -O1)
file(GLOB ROTKIT_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.c)
foreach(src ${ROTKIT_FUZZ_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src} ${ROTKIT_SOURCES} ${ROTKIT_FUZZ_EXTRA_${name}})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/src
    ${PROJECT_SOURCE_DIR}/examples/rotkit)
  target_compile_options(${name} PRIVATE ${ROTKIT_FUZZ_FLAGS})
  target_link_options(${name} PRIVATE ${ROTKIT_FUZZ_FLAGS})
  # The library sources are compiled into the harness: same C11 and
  # floating-point settings (and ROTKIT_NO_SIMD) as the library objects.
  rotkit_c11(${name})
  target_compile_definitions(${name} PRIVATE ROT_STATIC)
  target_link_libraries(${name} PRIVATE rotkit_fp m)
endforeach()
