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
add_subdirectory(can)
add_subdirectory(hil)
