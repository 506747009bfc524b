/* testutil_case.h -- one Check TCase per behaviour.
 *
 * Every test function goes into a TCase of its own, named after the
 * function without its "test_" prefix, so that one behaviour can be run
 * alone:
 *
 *     CK_RUN_CASE=from_rotvec_ref ./test_quat
 *
 * ADD_CASE(s, fn)             a TCase holding fn, Check's default timeout
 * ADD_CASE_T(s, fn, seconds)  the same with tcase_set_timeout(seconds)
 * ADD_LOOP_CASE_T(s, fn, lo, hi, seconds)
 *                             a TCase holding the loop test fn over [lo, hi)
 *
 * The TCase name is a string literal (Check keeps the pointer). */
#ifndef ROTKIT_TESTUTIL_CASE_H
#define ROTKIT_TESTUTIL_CASE_H

#include <check.h>
#include <string.h>

/* The name of the TCase of test function `fn`: its name without "test_". */
#define T_CASE_NAME(fn) \
    (strncmp(#fn, "test_", 5) == 0 ? &#fn[5] : #fn)

#define ADD_CASE(s, fn)                             \
    do {                                            \
        TCase *tc_ = tcase_create(T_CASE_NAME(fn)); \
        tcase_add_test(tc_, fn);                    \
        suite_add_tcase((s), tc_);                  \
    } while (0)

#define ADD_CASE_T(s, fn, seconds)                  \
    do {                                            \
        TCase *tc_ = tcase_create(T_CASE_NAME(fn)); \
        tcase_set_timeout(tc_, (seconds));          \
        tcase_add_test(tc_, fn);                    \
        suite_add_tcase((s), tc_);                  \
    } while (0)

#define ADD_LOOP_CASE_T(s, fn, lo, hi, seconds)     \
    do {                                            \
        TCase *tc_ = tcase_create(T_CASE_NAME(fn)); \
        tcase_set_timeout(tc_, (seconds));          \
        tcase_add_loop_test(tc_, fn, (lo), (hi));   \
        suite_add_tcase((s), tc_);                  \
    } while (0)

#endif
