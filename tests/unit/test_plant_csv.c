/* SPDX-License-Identifier: MIT */
/* The plant command's CSV parser: what it accepts and how it rejects. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "plant_csv.h"

static long parse(const char *text, char *err, size_t errlen, double **t, double **u)
{
    FILE *f = tmpfile();
    assert_non_null(f);
    fputs(text, f);
    rewind(f);
    const long n = plant_csv_parse(f, t, u, err, errlen);
    fclose(f);
    return n;
}

static void test_accepts_valid(void **state)
{
    (void)state;
    char err[200] = "";
    double *t = NULL;
    double *u = NULL;
    const long n = parse("t_s,u_v\r\n0,1.5\n0.001,-2\n\n0.5,0\n", err, sizeof err, &t, &u);
    assert_int_equal(n, 3);
    assert_float_equal(t[1], 0.001, 0.0);
    assert_float_equal(u[1], -2.0, 0.0);
    free(t);
    free(u);
    /* An underflowing time (1e-320, subnormal) is a number, not "not finite". */
    assert_int_equal(parse("t_s,u_v\n0,1\n1e-320,1\n", err, sizeof err, &t, &u), 2);
    assert_true(t[1] > 0.0);
    free(t);
    free(u);
}

static void expect_reject(const char *text, const char *needle)
{
    char err[200] = "";
    double *t = NULL;
    double *u = NULL;
    assert_int_equal(parse(text, err, sizeof err, &t, &u), -1);
    if (strstr(err, needle) == NULL) {
        fail_msg("error '%s' does not mention '%s'", err, needle);
    }
}

static void test_rejects_malformed(void **state)
{
    (void)state;
    expect_reject("", "empty");
    expect_reject("time,volts\n0,1\n", "header");
    expect_reject("t_s,u_v\n", "no data");
    expect_reject("t_s,u_v\n0,1\n0,2\n", "does not increase");
    expect_reject("t_s,u_v\n0,1\n-1,2\n", "line 3");
    expect_reject("t_s,u_v\nabc,1\n", "finite time");
    expect_reject("t_s,u_v\n0,nan\n", "voltage");
    expect_reject("t_s,u_v\n0,1,2\n", "voltage");
    expect_reject("t_s,u_v\n0\n", "finite time");
    /* Issue 16.6: a time far beyond any run names the limit (it used to
     * integrate to inf and exit 0); 1e400 is beyond double itself. */
    expect_reject("t_s,u_v\n0,1\n1e308,1\n", "time 1e+308 s is outside [-1e+06, 1e+06] s");
    expect_reject("t_s,u_v\n0,1\n1e400,1\n", "is outside [-1e+06, 1e+06] s");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_accepts_valid),
        cmocka_unit_test(test_rejects_malformed),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
