# Closed-loop SIL tests: the firmware tick against the plant simulator.
add_executable(sil_paper_row sil_paper_row.c)
target_link_libraries(sil_paper_row PRIVATE sim)
target_compile_options(sil_paper_row PRIVATE ${MC_WARNINGS})

foreach(row RANGE 1 13)
    if(row LESS 10)
        set(tag "0${row}")
    else()
        set(tag "${row}")
    endif()
    add_test(NAME sweep.paper.design.row${tag} COMMAND sil_paper_row ${row} design)
    set_tests_properties(sweep.paper.design.row${tag} PROPERTIES LABELS "sil;sweep")
endforeach()

# CLI contract of host_sim: errors, files, JSON (tests/cli/test_cli.sh).
find_program(MC_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
add_test(NAME cli.host_sim
         COMMAND bash ${CMAKE_SOURCE_DIR}/tests/cli/test_cli.sh $<TARGET_FILE:host_sim>)
set_tests_properties(cli.host_sim PROPERTIES LABELS "cli")
