mc_add_cmocka_test(test_core SOURCES test_core.c LIBS mc_core)
mc_add_cmocka_test(test_plant SOURCES test_plant.c LIBS rh8d_plant)
mc_add_cmocka_test(test_app SOURCES test_app.c LIBS mc_app hal_port)
mc_add_cmocka_test(test_plant_csv SOURCES test_plant_csv.c LIBS sim)
