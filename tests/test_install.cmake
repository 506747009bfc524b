# The install rules: a scratch install, then a consumer built with
# find_package(rotkit) and with pkg-config. Not in the sanitizer build.
if(NOT ROTKIT_SANITIZE AND NOT ROTKIT_TSAN)
  add_test(NAME install_consumer COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_install.sh ${PROJECT_BINARY_DIR} ${PROJECT_VERSION})
endif()
