# SPDX-License-Identifier: MIT
mc_add_cmocka_test(test_core SOURCES test_core.c LIBS mc_core)
mc_add_cmocka_test(test_plant SOURCES test_plant.c LIBS rh8d_plant)
mc_add_cmocka_test(test_app SOURCES test_app.c LIBS mc_drive hal_port)
mc_add_cmocka_test(test_plant_csv SOURCES test_plant_csv.c LIBS sim)
mc_add_cmocka_test(test_sim_harness SOURCES test_sim_harness.c LIBS sim)
mc_add_cmocka_test(test_sup SOURCES test_sup.c LIBS mc_core)
mc_add_cmocka_test(test_rsmc_pid SOURCES test_rsmc_pid.c LIBS mc_core)
mc_add_cmocka_test(test_app_sup SOURCES test_app_sup.c LIBS mc_drive hal_port)
# The configuration schema: records, ranges, conversion, CAN table, docs.
mc_add_cmocka_test(test_config_schema SOURCES test_config_schema.c LIBS mc_app_can hal_port
                   LABELS config)
add_executable(mc_param_doc mc_param_doc.c)
target_link_libraries(mc_param_doc PRIVATE mc_can)
target_compile_options(mc_param_doc PRIVATE ${MC_WARNINGS})
add_test(NAME config.docs_table
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_param_doc.py
                 $<TARGET_FILE:mc_param_doc> ${PROJECT_SOURCE_DIR}/docs/can.md)
set_tests_properties(config.docs_table PROPERTIES LABELS "config")
# The integer combination and move rules (the fixed-point images) against
# the float ones on random and boundary parameter sets (issue 16).
add_executable(test_combo_fixed test_combo_fixed.c)
target_link_libraries(test_combo_fixed PRIVATE mc_schema)
target_compile_options(test_combo_fixed PRIVATE ${MC_WARNINGS})
add_test(NAME config.combo_fixed_vs_float COMMAND test_combo_fixed 100000 16)
set_tests_properties(config.combo_fixed_vs_float PROPERTIES LABELS "config" TIMEOUT 600)
