# SPDX-License-Identifier: MIT
# The host_sim program (the plant library is host_sim/plant/CMakeLists.txt).
# Closed-loop harness, shared by host_sim and the tests.
# Double-precision reference of the robust controller (equiv, tests/fixed).
add_library(rsmc_ref STATIC src/rsmc_ref.c)
target_include_directories(rsmc_ref PUBLIC src)
target_compile_options(rsmc_ref PRIVATE ${MC_WARNINGS})
target_link_libraries(rsmc_ref PUBLIC mcq_core m)

add_library(sim STATIC src/sim.c src/sim_opts.c src/sim_config.c src/sim_drive.c src/sim_dref.c src/sim_json.c src/plant_model.c src/outpath.c src/options.c src/sweep.c src/cli.c src/plant_csv.c src/equiv.c src/fault.c)
target_include_directories(sim PUBLIC src)
target_compile_options(sim PRIVATE ${MC_WARNINGS})
# The plain loop's per-tick code (sim.c) without GCC's SLP vectoriser: it
# packs the plant's and the scoring's scalar stores into pairs with more
# instructions than it saves (tools/bench_sim.sh: 551 -> 548 instructions
# per simulated ms); the same scalar operations either way, so the same bits.
if(CMAKE_C_COMPILER_ID STREQUAL "GNU")
    set_source_files_properties(src/sim.c PROPERTIES COMPILE_OPTIONS "-fno-tree-slp-vectorize")
endif()
target_compile_definitions(sim PUBLIC _POSIX_C_SOURCE=200809L)
target_link_libraries(sim PUBLIC rsmc_ref mc_drive hal_port rh8d_plant sim_metrics mc_can)

add_executable(host_sim src/main.c src/cmd_run.c src/cmd_sweep.c src/cmd_plant.c src/cmd_bench.c src/montecarlo.c)
target_compile_options(host_sim PRIVATE ${MC_WARNINGS})
target_link_libraries(host_sim PRIVATE sim)

# CAN on the host (docs/can.md): transports (SocketCAN, UDP loopback bus),
# the file parameter store, the HIL plant (host_sim hil) and the virtual
# drive (the firmware on the HIL-over-CAN HAL port).
add_library(mc_transport STATIC can/mc_tp.c can/store_file.c)
target_include_directories(mc_transport PUBLIC can)
target_compile_options(mc_transport PRIVATE ${MC_WARNINGS})
target_compile_definitions(mc_transport PUBLIC _GNU_SOURCE)
target_link_libraries(mc_transport PUBLIC hal_api mc_can)

add_library(hil STATIC can/hil.c)
target_compile_options(hil PRIVATE ${MC_WARNINGS})
target_link_libraries(hil PUBLIC sim mc_transport hal_can_hil_frame)
target_link_libraries(host_sim PRIVATE hil)

add_executable(virtual_drive can/virtual_drive.c)
target_compile_options(virtual_drive PRIVATE ${MC_WARNINGS})
target_link_libraries(virtual_drive PRIVATE mc_app_can hal_port_can_hil mc_transport)
