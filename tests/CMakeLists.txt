# SPDX-License-Identifier: MIT
# Host tests: cmocka unit tests, closed-loop SIL tests, CLI tests.
find_path(CMOCKA_INCLUDE_DIR cmocka.h REQUIRED)
find_library(CMOCKA_LIBRARY cmocka REQUIRED)

# mc_add_cmocka_test(NAME SOURCES... LIBS libs... [LABELS labels...])
function(mc_add_cmocka_test name)
    cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
    add_executable(${name} ${T_SOURCES})
    target_include_directories(${name} PRIVATE ${CMOCKA_INCLUDE_DIR})
    target_link_libraries(${name} PRIVATE ${T_LIBS} ${CMOCKA_LIBRARY} m)
    target_compile_options(${name} PRIVATE -Wall -Wextra -Werror -Wno-unused-parameter)
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES LABELS "unit;${T_LABELS}")
endfunction()

add_subdirectory(unit)
add_subdirectory(sil)

# Monte Carlo mechanics and goals (tests/montecarlo).
add_subdirectory(montecarlo)

# Identification of J, v, xi from logs (tests/identify/test_identify.py, pytest).
add_test(NAME identify.accuracy
         COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider
                 ${CMAKE_SOURCE_DIR}/tests/identify/test_identify.py)
set_tests_properties(identify.accuracy PROPERTIES LABELS "cli;identify"
                     ENVIRONMENT "HOST_SIM=$<TARGET_FILE:host_sim>")
add_subdirectory(pil)

add_subdirectory(can)
add_subdirectory(hil)
add_subdirectory(cli)
add_subdirectory(socketcan)

add_subdirectory(fixed)
add_subdirectory(eigen)
add_subdirectory(fault)
add_subdirectory(flash)
add_subdirectory(port)
add_subdirectory(bringup)

# Every source file carries its licence line (LICENSE: MIT).
add_test(NAME license.spdx
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/spdx_check.py ${PROJECT_SOURCE_DIR})
set_tests_properties(license.spdx PROPERTIES LABELS "license")
# The folders' arrows (tools/arrows.py): hal/ includes and links nothing from
# firmware/can, firmware/app, host_sim; firmware/core nothing outside itself.
add_test(NAME arch.arrows
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/arrows.py --self-test
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(arch.arrows PROPERTIES LABELS "arch")
add_subdirectory(abuse)
