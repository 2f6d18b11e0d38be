# SPDX-License-Identifier: MIT
# Closed-loop SIL tests: the firmware tick against the plant simulator.
add_executable(sil_paper_row sil_paper_row.c)
target_link_libraries(sil_paper_row PRIVATE sim)
target_compile_options(sil_paper_row PRIVATE ${MC_WARNINGS})

foreach(row RANGE 1 13)
    if(row LESS 10)
        set(tag "0${row}")
    else()
        set(tag "${row}")
    endif()
    add_test(NAME sweep.paper.design.row${tag} COMMAND sil_paper_row ${row} design)
    set_tests_properties(sweep.paper.design.row${tag} PROPERTIES LABELS "sil;sweep")
    # The same claims on the fixed-point path (docs/fixed_point.md).
    add_test(NAME sweep.paper.design.row${tag}.fixed COMMAND sil_paper_row ${row} design fixed)
    set_tests_properties(sweep.paper.design.row${tag}.fixed PROPERTIES LABELS "sil;sweep;fixed")
endforeach()

# CLI contract of host_sim: errors, files, JSON (tests/cli/test_cli.sh).
find_program(MC_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
add_test(NAME cli.host_sim
         COMMAND bash ${CMAKE_SOURCE_DIR}/tests/cli/test_cli.sh $<TARGET_FILE:host_sim>)
set_tests_properties(cli.host_sim PROPERTIES LABELS "cli")

# Robust mode's goals over the whole inertia range (both vary modes,
# noise-free and 1 count RMS), and on trajectories not in the tables.
add_executable(sil_robust_goals sil_robust_goals.c)
target_link_libraries(sil_robust_goals PRIVATE sim)
target_compile_options(sil_robust_goals PRIVATE ${MC_WARNINGS})
foreach(vary design payload)
    foreach(noise 0 1)
        add_test(NAME robust.goals.${vary}.noise${noise} COMMAND sil_robust_goals ${vary} ${noise})
        set_tests_properties(robust.goals.${vary}.noise${noise} PROPERTIES LABELS "sil;robust")
    endforeach()
    foreach(traj sine multi)
        add_test(NAME robust.goals.${vary}.${traj} COMMAND sil_robust_goals ${vary} 1 ${traj})
        set_tests_properties(robust.goals.${vary}.${traj} PROPERTIES LABELS "sil;robust")
    endforeach()
    # The same goals on the fixed-point path (docs/fixed_point.md).
    foreach(traj move sine multi)
        add_test(NAME robust.goals.${vary}.${traj}.fixed
                 COMMAND sil_robust_goals ${vary} 1 ${traj} fixed)
        set_tests_properties(robust.goals.${vary}.${traj}.fixed PROPERTIES
                             LABELS "sil;robust;fixed")
    endforeach()
endforeach()

# Robust mode off the model (friction, viscous, gain, inertia at their range
# ends, alone and combined) on moves the sweep does not have (0.05-3 rad,
# 0.3-3 s, multi, sine), 1 count RMS, coarse / paper / fine encoders.
add_executable(sil_robust_range sil_robust_range.c)
target_link_libraries(sil_robust_range PRIVATE sim)
target_compile_options(sil_robust_range PRIVATE ${MC_WARNINGS})
foreach(cpr 16384 90000 360000)
    add_test(NAME robust.range.cpr${cpr} COMMAND sil_robust_range ${cpr})
    set_tests_properties(robust.range.cpr${cpr} PROPERTIES LABELS "sil;robust;range")
endforeach()
add_test(NAME robust.range.cpr90000.fixed COMMAND sil_robust_range 90000 fixed)
set_tests_properties(robust.range.cpr90000.fixed PROPERTIES LABELS "sil;robust;range;fixed")

# PID baseline: stable and accurate where it was designed (J_a = J, and
# heavier loads where its integrator copes); its collapse for light loads
# is shown by the sweep, not hidden.
# Exit status and the figures, not a regex on the text (tests/sil/expect_run.py).
set(MC_EXPECT_RUN /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/expect_run.py)
add_test(NAME pid.nominal COMMAND ${MC_EXPECT_RUN} --status 0 --json controller=\"pid\"
         --json stable=true --json-max max_error_pct=1.0 --json-max final_error_counts=5
         -- $<TARGET_FILE:host_sim> run --controller pid --json)
set_tests_properties(pid.nominal PROPERTIES LABELS "sil;pid")

# Every drive parameter, set as over CAN (host_sim run --param), changes the
# closed loop as the law predicts, on both arithmetics (param_effect.py).
execute_process(COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/param_effect.py - --list
                OUTPUT_VARIABLE MC_PARAM_CASES OUTPUT_STRIP_TRAILING_WHITESPACE
                RESULT_VARIABLE MC_PARAM_RC)
if(NOT MC_PARAM_RC EQUAL 0)
    message(FATAL_ERROR "tests/sil/param_effect.py --list failed")
endif()
string(REPLACE "\n" ";" MC_PARAM_CASES "${MC_PARAM_CASES}")
foreach(row IN LISTS MC_PARAM_CASES)
    string(REPLACE " " ";" parts "${row}")
    list(GET parts 0 pname)
    list(GET parts 1 parith)
    add_test(NAME param.${pname}.${parith}
             COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/param_effect.py
                     $<TARGET_FILE:host_sim> ${pname} ${parith})
    set_tests_properties(param.${pname}.${parith} PROPERTIES LABELS "sil;cli;param" TIMEOUT 120)
endforeach()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${CMAKE_CURRENT_SOURCE_DIR}/param_effect.py)

# Option parsing as a user meets it: exit status and the whole message.
set(MC_HS $<TARGET_FILE:host_sim>)
set(MC_E "host_sim: error: ")
add_test(NAME cli.param.unknown COMMAND ${MC_EXPECT_RUN} --status 2 --stdout-empty
         --stderr "${MC_E}--param: unknown parameter 'kp' \\(j_a, lambda, rho, gamma, u_limit, vel_tau\\)"
         -- ${MC_HS} run --param kp=3)
add_test(NAME cli.param.range COMMAND ${MC_EXPECT_RUN} --status 2 --stdout-empty
         --stderr "${MC_E}--param gamma=0: outside 0.006 .. 8"
         -- ${MC_HS} run --param gamma=0)
add_test(NAME cli.param.service COMMAND ${MC_EXPECT_RUN} --status 2 --stdout-empty
         --stderr "${MC_E}--param cmd_timeout: a CAN-service parameter; host_sim run sets only j_a, lambda, rho, gamma, u_limit, vel_tau"
         -- ${MC_HS} run --param cmd_timeout=100)
add_test(NAME cli.param.syntax COMMAND ${MC_EXPECT_RUN} --status 2 --stdout-empty
         --stderr "${MC_E}--param needs NAME=VALUE \\(NAME: j_a, lambda, rho, gamma, u_limit, vel_tau\\)"
         -- ${MC_HS} run --param gamma)
# A fraction is a/b (not b/a); the JSON echoes what was run.
add_test(NAME cli.delta.fraction COMMAND ${MC_EXPECT_RUN} --status 0 --json delta=0.05
         --json stable=true -- ${MC_HS} run --delta 1/20 --duration 0.5 --json)
add_test(NAME cli.amplitude.bound COMMAND ${MC_EXPECT_RUN} --status 2 --stdout-empty
         --stderr "${MC_E}--amplitude must be non-zero and at most 100 rad"
         -- ${MC_HS} run --amplitude 100.5)
# The bound itself is accepted, and the move completes (slow: the paper
# law's u_eq = k_eq w, k_eq < 0, caps the trackable speed near 4 rad/s).
add_test(NAME cli.amplitude.max COMMAND ${MC_EXPECT_RUN} --status 0 --json stable=true
         --json faults=[] --json-max final_error_counts=5 --json-min max_abs_theta_rad=99.9
         -- ${MC_HS} run --amplitude -100 --move-time 60 --duration 62 --json)
add_test(NAME cli.seed.negative COMMAND ${MC_EXPECT_RUN} --status 2 --stdout-empty
         --stderr "${MC_E}--noise-seed: '-4' is not a non-negative integer"
         -- ${MC_HS} run --noise-seed -4)
set_tests_properties(cli.param.unknown cli.param.range cli.param.service cli.param.syntax
                     cli.delta.fraction cli.amplitude.bound cli.amplitude.max cli.seed.negative
                     PROPERTIES LABELS "cli")

# Honest scoring (against the commanded trajectory; a fault is a fault, a
# limit cycle is not settled) and the harness's measurement-to-output delay.
add_test(NAME sil.honest_scoring
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_honest_scoring.py
                 $<TARGET_FILE:host_sim>)
set_tests_properties(sil.honest_scoring PROPERTIES LABELS "sil;cli;plant")

# The commanded trajectory is the host's whatever the drive does (host_sim
# takes it from the drive only while both stand in the same state).
add_test(NAME sil.cmd_reference
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_cmd_reference.py
                 $<TARGET_FILE:host_sim>)
set_tests_properties(sil.cmd_reference PROPERTIES LABELS "sil;fault")

# The plain run's own loop (issue 14.3) gives what the general loop gives.
add_test(NAME sil.plain_loop
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_plain_loop.py
                 $<TARGET_FILE:host_sim>)
set_tests_properties(sil.plain_loop PROPERTIES LABELS "sil")
