# The SIMD-sensitive suites again under each forced dispatch target
# (src/simd/dispatch.h: ROTKIT_ISA=scalar|sse2|avx2, read at first use).
# The default run (no ROTKIT_ISA) is the best target; these pin the others.
# avx2 is registered only where the build machine's CPU has AVX2 and FMA
# (a forced target the CPU lacks would silently fall back to sse2).
set(ROTKIT_ISA_SUITES test_slerp test_contract_slerp test_accuracy test_curve test_dispatch test_mean test_contract_mean
    test_float32 test_curve_hermite test_pose_curve test_smooth)
set(ROTKIT_ISA_TARGETS scalar)
if(ROTKIT_SIMD AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  list(APPEND ROTKIT_ISA_TARGETS sse2)
  if(ROTKIT_HAVE_AVX2 AND EXISTS /proc/cpuinfo)
    file(STRINGS /proc/cpuinfo ROTKIT_CPU_FLAGS REGEX "^flags" LIMIT_COUNT 1)
    if(ROTKIT_CPU_FLAGS MATCHES " avx2( |$)" AND ROTKIT_CPU_FLAGS MATCHES " fma( |$)")
      list(APPEND ROTKIT_ISA_TARGETS avx2)
    endif()
  endif()
endif()
foreach(suite ${ROTKIT_ISA_SUITES})
  if(TARGET ${suite})
    foreach(isa ${ROTKIT_ISA_TARGETS})
      add_test(NAME ${suite}_isa_${isa} COMMAND ${suite})
      set_tests_properties(${suite}_isa_${isa} PROPERTIES
        ENVIRONMENT "CK_FORK=no;ROTKIT_ISA=${isa}" TIMEOUT 600 LABELS unit)
    endforeach()
  endif()
endforeach()
