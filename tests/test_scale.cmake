# The 10^7-element scale test is too heavy under the sanitizers' shadow
# memory: there it runs at 10^6 only.
if(ROTKIT_SANITIZE AND TEST test_scale)
  set_tests_properties(test_scale PROPERTIES ENVIRONMENT "CK_FORK=no;ROTKIT_SCALE_MAX=6")
endif()
