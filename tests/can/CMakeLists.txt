# CAN protocol, parameter record and the application's CAN service.
mc_add_cmocka_test(test_mc_can SOURCES test_mc_can.c LIBS mc_can LABELS can)
mc_add_cmocka_test(test_mc_app_can SOURCES test_mc_app_can.c LIBS mc_app_can hal_port LABELS can)

add_executable(mc_can_dump mc_can_dump.c)
target_link_libraries(mc_can_dump PRIVATE mc_can)
target_compile_options(mc_can_dump PRIVATE ${MC_WARNINGS})
