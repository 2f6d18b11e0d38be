# SPDX-License-Identifier: MIT
# Monte Carlo mechanics (always on): fields, feasibility, bands, percentiles,
# determinism per seed and --jobs, shards and merge, replay, bad usage.
add_test(NAME montecarlo.contract
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_montecarlo.py
                 $<TARGET_FILE:host_sim>)
set_tests_properties(montecarlo.contract PROPERTIES LABELS "cli;montecarlo")

# The robust mode's ideal-plant goals of issue 11 on 2,000 runs of a fixed
# seed. ON since the observer bandwidth scheduling (branch rob3): on seed
# 20261215 E% p50/p90/p99 0.147/0.561/1.41, final p99 1.68 counts, chatter
# p90 0.181 V, every band at or below PID (goals 0.25/0.6/1.5, 3, 0.2).
option(MC_ROBUST_GOALS "register montecarlo.robust_goals (issue 11 goals of the robust mode)" ON)
if(MC_ROBUST_GOALS)
    add_test(NAME montecarlo.robust_goals
             COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_montecarlo_goals.py
                     $<TARGET_FILE:host_sim>)
    set_tests_properties(montecarlo.robust_goals PROPERTIES LABELS "montecarlo;robust")
endif()

# The robust mode on the realistic plant (issue 11): bounded, E% at or below
# PID overall, a settled floor (the 99 % goal is not met), and the configured
# gear stiffness settling more runs than configured rigid (1,000 runs).
add_test(NAME montecarlo.realistic
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_montecarlo_realistic.py
                 $<TARGET_FILE:host_sim>)
set_tests_properties(montecarlo.realistic PROPERTIES LABELS "montecarlo;robust")
