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
# frames): tool -> virtual drive -> host_sim hil --fault.
set(MC_FAULT_HIL /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/fault_hil.py
    $<TARGET_FILE_DIR:host_sim> ${PROJECT_SOURCE_DIR}/tools/mcdrive)
