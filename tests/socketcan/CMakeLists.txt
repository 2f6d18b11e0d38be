# SPDX-License-Identifier: MIT
# SocketCAN on a real kernel CAN stack (label socketcan; tests/socketcan/vm.py):
# natively where this kernel has vcan, else in an emulated Linux (qemu, the
# Debian kernel, busybox) built here from Debian packages. socketcan.run
# runs every case once (one VM boot) and each socketcan.<case> reports its
# own result. MC_SOCKETCAN_STRICT=1 (tools/check.d/45-socketcan.sh): nothing
# skips; without it a missing package is a skip (exit 77) with the reason.
add_executable(test_socketcan_tp test_socketcan_tp.c)
target_link_libraries(test_socketcan_tp PRIVATE mc_transport hal_can_hil_frame)
target_compile_options(test_socketcan_tp PRIVATE ${MC_WARNINGS})

set(MC_SOCKETCAN_OUT ${CMAKE_BINARY_DIR}/socketcan)
add_test(NAME socketcan.run
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/vm.py run
                 --bindir $<TARGET_FILE_DIR:host_sim> --out ${MC_SOCKETCAN_OUT})
set_tests_properties(socketcan.run PROPERTIES LABELS "socketcan" TIMEOUT 1200
                     FIXTURES_SETUP socketcan SKIP_RETURN_CODE 77 RUN_SERIAL ON)
foreach(c IN ITEMS transport hil candump mcdrive identify)
    add_test(NAME socketcan.${c}
             COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/vm.py check ${c}
                     --out ${MC_SOCKETCAN_OUT})
    set_tests_properties(socketcan.${c} PROPERTIES LABELS "socketcan" TIMEOUT 60
                         FIXTURES_REQUIRED socketcan SKIP_RETURN_CODE 77)
endforeach()

# On-drive identification over the loopback bus (mcdrive identify against
# the virtual drive and the HIL plant), J from J/10 to 10 J.
add_test(NAME identify.drive_udp
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/identify_case.py
                 --bin $<TARGET_FILE_DIR:host_sim> --scales 0.1,0.3,1,3,10)
set_tests_properties(identify.drive_udp PROPERTIES LABELS "identify;can" TIMEOUT 600)
