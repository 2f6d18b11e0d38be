# SPDX-License-Identifier: MIT
# Hardware-in-the-loop on one machine: tools/mcdrive -> virtual_drive ->
# host_sim hil over the loopback CAN bus, compared with SIL (docs/can.md).
set(MC_HIL_RUN /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/hil_match.py
    $<TARGET_FILE_DIR:host_sim> ${PROJECT_SOURCE_DIR}/tools/mcdrive)
add_test(NAME hil_match_nominal COMMAND ${MC_HIL_RUN})
add_test(NAME hil_match_design_delta4 COMMAND ${MC_HIL_RUN} --delta 4)
add_test(NAME hil_match_payload_half COMMAND ${MC_HIL_RUN} --vary payload --delta 1/2)
set_tests_properties(hil_match_nominal hil_match_design_delta4 hil_match_payload_half
    PROPERTIES LABELS "hil;can" TIMEOUT 900 SKIP_RETURN_CODE 77)
# Lost encoder and DAC frames (1 in 100 ticks each): lockstep re-sends
# recover them, so the result must still match SIL.
add_test(NAME hil_match_lossy COMMAND ${MC_HIL_RUN} --inject-loss 100)
set_tests_properties(hil_match_lossy PROPERTIES LABELS "hil;can" TIMEOUT 900 SKIP_RETURN_CODE 77)
# One forged encoder frame in the future during the move (issue 16.5):
# counted and dropped by the drive, tracking as in SIL. The drive judges
# "future" against the wall time since its last frame (+1 tick), so a frame
# only a few ticks ahead is rightly adopted after a scheduling gap of a few
# ms on a loaded host (5 ahead was, beside two busy loops: latency max 40 ms);
# 200 ticks ahead no such gap explains. The boundary itself (4 ahead in
# 0.3 ms, 3 ahead in 1 ms) is asserted on a fake clock in test_hal_can_hil.
add_test(NAME hil_match_spoof_future COMMAND ${MC_HIL_RUN} --inject-spoof 0.5:200)
add_test(NAME hil_match_spoof_far COMMAND ${MC_HIL_RUN} --inject-spoof 0.3:100000)
set_tests_properties(hil_match_spoof_future hil_match_spoof_far PROPERTIES
    LABELS "hil;can" TIMEOUT 900 SKIP_RETURN_CODE 77)
