# SPDX-License-Identifier: MIT
# Fixed-point path: unit tests of the integer helpers and stages, and the
# fixed-vs-float equivalence over the paper's sweep (docs/fixed_point.md).
mc_add_cmocka_test(test_mcq_math SOURCES test_mcq_math.c LIBS mcq_core mc_core
                   LABELS fixed)
mc_add_cmocka_test(test_mcq_stages SOURCES test_mcq_stages.c LIBS mcq_core mc_core
                   LABELS fixed)
mc_add_cmocka_test(test_mcq_rsmc SOURCES test_mcq_rsmc.c LIBS mcq_core mc_core rsmc_ref
                   LABELS fixed)

foreach(vary design payload)
    add_test(NAME equiv_${vary} COMMAND host_sim equiv --vary ${vary})
    set_tests_properties(equiv_${vary} PROPERTIES LABELS "sil;fixed;equiv")
endforeach()

# The JSON of a run names the arithmetic that produced it.
# Exit status and message are checked, not a regex alone (tests/sil/expect_run.py).
set(MC_EXPECT_RUN /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/sil/expect_run.py)
foreach(arith float fixed)
    add_test(NAME json_arith_${arith}
             COMMAND ${MC_EXPECT_RUN} --status 0 --json arith=\"${arith}\" --json stable=true
                     --json duration_s=0.5
                     -- $<TARGET_FILE:host_sim> run --arith ${arith} --duration 0.5 --json)
    set_tests_properties(json_arith_${arith} PROPERTIES LABELS "sil;fixed")
endforeach()
add_test(NAME cli_arith_rejects_unknown
         COMMAND ${MC_EXPECT_RUN} --status 2 --stdout-empty
                 --stderr "host_sim: error: --arith: unknown value 'double' \\(one of: float, fixed\\)"
                 -- $<TARGET_FILE:host_sim> run --arith double)
set_tests_properties(cli_arith_rejects_unknown PROPERTIES LABELS "fixed;cli")

# The sine reference through both paths (not part of the paper's sweep).
add_test(NAME equiv_sine COMMAND host_sim equiv --trajectory sine)
set_tests_properties(equiv_sine PROPERTIES LABELS "sil;fixed;equiv")

# The one drive, once per arithmetic.
foreach(arith float fixed)
    string(TOUPPER ${arith} A)
    mc_add_cmocka_test(test_mc_drive_${arith} SOURCES test_mc_drive.c
                       LIBS mc_drive hal_port LABELS fixed)
    target_compile_definitions(test_mc_drive_${arith} PRIVATE TEST_ARITH=MC_ARITH_${A})
endforeach()

# Multi-segment moves (commanded from where the reference stands).
add_test(NAME equiv_multi COMMAND host_sim equiv --trajectory multi)
set_tests_properties(equiv_multi PROPERTIES LABELS "sil;fixed;equiv")
# PID baseline: closed-loop limits against float; the per-tick limit against
# the double evaluation, because the float PID's integrator integrates the
# float32 angle's rounding at a standstill (docs/fixed_point.md).
foreach(vary design payload)
    add_test(NAME equiv_pid_${vary}
             COMMAND host_sim equiv --controller pid --vary ${vary} --lockstep-ref double)
    set_tests_properties(equiv_pid_${vary} PROPERTIES LABELS "sil;fixed;equiv")
endforeach()
# Robust mode: per-tick limit against the double evaluation (the float
# path's ESO integrates its float32 angle's rounding at a standstill, as
# the float PID does); closed-loop limits against float. On sine and
# multi-segment moves the lockstep comparison is ill-conditioned even
# double against double (a 1e-7 change of J^(0) gives 14.6 LSB), so only
# the closed-loop limits are asserted there (docs/fixed_point.md).
foreach(vary design payload)
    add_test(NAME equiv_robust_${vary}
             COMMAND host_sim equiv --controller robust --vary ${vary} --lockstep-ref double)
    set_tests_properties(equiv_robust_${vary} PROPERTIES LABELS "sil;fixed;equiv;robust")
endforeach()
foreach(traj sine multi)
    add_test(NAME equiv_robust_${traj}
             COMMAND host_sim equiv --controller robust --trajectory ${traj} --no-lockstep-limit)
    set_tests_properties(equiv_robust_${traj} PROPERTIES LABELS "sil;fixed;equiv;robust")
endforeach()
