# SPDX-License-Identifier: MIT
# Abuse suite (CTest label `abuse`): floods, foreign traffic, bad datagrams,
# parameter extremes, damaged stores, CLI extremes (issue 16, docs/safety.md).
add_library(abuse_loop STATIC abuse_loop.c)
target_include_directories(abuse_loop PUBLIC .)
target_link_libraries(abuse_loop PUBLIC mc_app_can hal_port rh8d_plant m)
target_compile_options(abuse_loop PRIVATE ${MC_WARNINGS})

add_executable(explore_params explore_params.c)
target_link_libraries(explore_params PRIVATE abuse_loop)
add_executable(explore_random explore_random.c)
target_link_libraries(explore_random PRIVATE abuse_loop)

# The cases (docs/safety.md "Abuse cases"): CTest label `abuse`.
mc_add_cmocka_test(abuse.bus SOURCES test_abuse_bus.c LIBS abuse_loop LABELS abuse)
add_executable(test_abuse_params test_abuse_params.c)
target_link_libraries(test_abuse_params PRIVATE abuse_loop)
target_compile_options(test_abuse_params PRIVATE ${MC_WARNINGS})
add_test(NAME abuse.params_property COMMAND test_abuse_params 3000 16)
set_tests_properties(abuse.params_property PROPERTIES LABELS "abuse" TIMEOUT 600)
add_executable(test_abuse_files test_abuse_files.c)
target_link_libraries(test_abuse_files PRIVATE mc_transport mc_can)
target_include_directories(test_abuse_files PRIVATE ${PROJECT_SOURCE_DIR}/tests/can)
target_compile_options(test_abuse_files PRIVATE ${MC_WARNINGS})
add_test(NAME abuse.transport_and_store
         COMMAND test_abuse_files ${CMAKE_CURRENT_BINARY_DIR}/abuse_files_work)
set_tests_properties(abuse.transport_and_store PROPERTIES LABELS "abuse" TIMEOUT 120)
add_test(NAME abuse.cli_virtual_drive
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_abuse_cli.sh $<TARGET_FILE_DIR:virtual_drive>
                 ${CMAKE_CURRENT_BINARY_DIR}/abuse_cli_work)
set_tests_properties(abuse.cli_virtual_drive PROPERTIES LABELS "abuse" TIMEOUT 120)
