# SPDX-License-Identifier: MIT
# Bring-up tools (docs/bringup.md) against the virtual drive.
add_test(NAME bringup.dac_test
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_dac_test.py
            $<TARGET_FILE_DIR:host_sim> ${PROJECT_SOURCE_DIR}/tools/mcdrive)
set_tests_properties(bringup.dac_test PROPERTIES LABELS "cli;can" TIMEOUT 900)
