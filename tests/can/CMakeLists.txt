# SPDX-License-Identifier: MIT
# CAN protocol, parameter record and the application's CAN service.
mc_add_cmocka_test(test_mc_can SOURCES test_mc_can.c LIBS mc_can hal_boot_frame LABELS can)
mc_add_cmocka_test(test_mc_app_can SOURCES test_mc_app_can.c LIBS mc_app_can hal_port LABELS can)
mc_add_cmocka_test(test_hal_can_hil SOURCES test_hal_can_hil.c LIBS hal_port_can_hil mc_can LABELS can)

add_executable(mc_can_dump mc_can_dump.c)
target_link_libraries(mc_can_dump PRIVATE mc_can hal_can_hil_frame hal_boot_frame)
target_compile_options(mc_can_dump PRIVATE ${MC_WARNINGS})

# Transports: the loopback bus always; SocketCAN on vcan0 skips (exit 77)
# where the kernel has no AF_CAN or vcan0 is down (tools/vcan_up.sh).
add_executable(test_mc_tp test_mc_tp.c)
target_link_libraries(test_mc_tp PRIVATE mc_transport hal_can_hil_frame)
target_compile_options(test_mc_tp PRIVATE ${MC_WARNINGS})
add_test(NAME transport_udp COMMAND test_mc_tp udp:auto)
add_test(NAME transport_socketcan_vcan0 COMMAND test_mc_tp vcan0)
set_tests_properties(transport_udp transport_socketcan_vcan0 PROPERTIES
    LABELS "can" TIMEOUT 30 SKIP_RETURN_CODE 77)

# DBC file against the C tables and encoders.
add_test(NAME dbc_consistency
    COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_dbc.py)
set_tests_properties(dbc_consistency PROPERTIES LABELS "can" TIMEOUT 60
    ENVIRONMENT "MC_CAN_DUMP=$<TARGET_FILE:mc_can_dump>")
