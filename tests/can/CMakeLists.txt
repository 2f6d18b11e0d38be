# CAN protocol, parameter record and the application's CAN service.
mc_add_cmocka_test(test_mc_can SOURCES test_mc_can.c LIBS mc_can LABELS can)
mc_add_cmocka_test(test_mc_app_can SOURCES test_mc_app_can.c LIBS mc_app_can hal_port LABELS can)
