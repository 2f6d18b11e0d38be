# SPDX-License-Identifier: MIT
# tools/mcdrive as a person types it (tests/cli/test_mcdrive_cli.py): the
# README's commands one at a time, a streaming host that dies, the shell on a
# pty, bad input (exit status and the one-line message).
add_test(NAME mcdrive.cli
         COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider
                 ${CMAKE_CURRENT_SOURCE_DIR}/test_mcdrive_cli.py)
set_tests_properties(mcdrive.cli PROPERTIES LABELS "cli;can" TIMEOUT 1800
                     ENVIRONMENT "MC_BIN=$<TARGET_FILE_DIR:host_sim>")
