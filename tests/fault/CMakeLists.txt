# SPDX-License-Identifier: MIT
# Fault-injection matrix (tests/fault/fault_matrix.py, docs/safety.md): one
# test per case and arithmetic, label "fault".
execute_process(COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/fault_matrix.py - --list
                OUTPUT_VARIABLE MC_FAULT_CASES OUTPUT_STRIP_TRAILING_WHITESPACE
                RESULT_VARIABLE MC_FAULT_RC)
if(NOT MC_FAULT_RC EQUAL 0)
    message(FATAL_ERROR "tests/fault/fault_matrix.py --list failed")
endif()
string(REPLACE "\n" ";" MC_FAULT_CASES "${MC_FAULT_CASES}")
foreach(row IN LISTS MC_FAULT_CASES)
    string(REPLACE " " ";" parts "${row}")
    list(GET parts 0 case)
    list(GET parts 1 arith)
    add_test(NAME fault.${case}.${arith}
             COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/fault_matrix.py
                     $<TARGET_FILE:host_sim> ${case} ${arith})
    set_tests_properties(fault.${case}.${arith} PROPERTIES LABELS "fault;cli" TIMEOUT 120)
endforeach()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${CMAKE_CURRENT_SOURCE_DIR}/fault_matrix.py)

# Fault kinds at the HIL CAN transport (lost, late, duplicated, reordered
# encoder frames, 0.8 s on, i.e. during the move): tool -> virtual drive ->
# host_sim hil --fault, lockstep. Expected: continued tracking, the HIL
# result equal to SIL (tests/hil/hil_match.py: same stable, |dE%| <= 0.1 pp)
# and every injection counted on the bus.
set(MC_FAULT_HIL /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/hil/hil_match.py
    $<TARGET_FILE_DIR:host_sim> ${PROJECT_SOURCE_DIR}/tools/mcdrive)
foreach(spec IN ITEMS can_lost@0.8:100 can_late@0.8:500 can_dup@0.8:500 can_reorder@0.8:500)
    string(REGEX REPLACE "@.*" "" kind "${spec}")
    add_test(NAME fault.${kind}.hil COMMAND ${MC_FAULT_HIL} --fault ${spec})
    set_tests_properties(fault.${kind}.hil PROPERTIES LABELS "fault;hil;can" TIMEOUT 900
                         SKIP_RETURN_CODE 77)
endforeach()
