# Extra sources of harnesses that test code outside the library.
set(ROTKIT_FUZZ_EXTRA_fuzz_trajio ${PROJECT_SOURCE_DIR}/examples/rotkit/trajio.c)
