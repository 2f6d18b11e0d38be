# SPDX-License-Identifier: MIT
# Arrows one way: core (portable, no HAL) <- app (the drive, through hal.h)
# <- hal/<port> images. can/ is the CAN protocol and parameter record.

# The configuration schema (mc_config_schema.h) and its two records; the
# supervisor and the trajectory clock shared by both arithmetics (mc_supsm:
# integer only).
add_library(mc_schema STATIC core/mc_config.c core/mcq_config.c)
target_include_directories(mc_schema PUBLIC core)
target_compile_options(mc_schema PRIVATE ${MC_FW_WARNINGS})
find_library(MC_LIBM m)
if(MC_LIBM)
    target_link_libraries(mc_schema PUBLIC ${MC_LIBM})
endif()

# MC_ASSERT (core/mc_assert.h) fails to the port: hal/cortex_m on a
# target, hal/host/hal_assert_host.c (abort: the test fails) on the host.
if(MC_PORT STREQUAL "host")
    target_link_libraries(mc_schema PUBLIC hal_assert_host)
endif()

add_library(mc_supsm STATIC core/mc_supsm.c core/mc_sup.c core/mc_traj_clock.c)
target_include_directories(mc_supsm PUBLIC core)
target_compile_options(mc_supsm PRIVATE ${MC_FW_WARNINGS})

# Float32 kernels (mc_*) and their pipeline (mc_pipe).
add_library(mc_core STATIC
    core/mc_smc.c
    core/mc_rsmc.c
    core/mc_pid.c
    core/mc_vel.c
    core/mc_traj.c
    core/mc_out.c
    core/mc_supchk.c
    core/mc_pipe.c
)
target_include_directories(mc_core PUBLIC core)
target_link_libraries(mc_core PUBLIC mc_schema mc_supsm)
target_compile_options(mc_core PRIVATE ${MC_FW_WARNINGS})

# Fixed-point kernels (mcq_*): integer only, for MCUs without an FPU
# (docs/fixed_point.md), and their pipeline (mcq_pipe).
add_library(mcq_core STATIC
    core/mcq_math.c
    core/mcq_vel.c
    core/mcq_traj.c
    core/mcq_smc.c
    core/mcq_pid.c
    core/mcq_rsmc.c
    core/mcq_out.c
    core/mcq_supchk.c
    core/mcq_pipe.c
)
target_include_directories(mcq_core PUBLIC core)
target_link_libraries(mcq_core PUBLIC mc_schema mc_supsm)
target_compile_options(mcq_core PRIVATE ${MC_FW_WARNINGS})

# The drive application, once (app/mc_drive.c), over the arithmetic(s) of
# the build: an MCU image has the one MC_ARITH names; the host has both
# and picks one per drive at run time (host_sim --arith).
set(MC_ARITH "float" CACHE STRING "Controller arithmetic of the MCU image: float|fixed")
set_property(CACHE MC_ARITH PROPERTY STRINGS float fixed)
if(NOT (MC_ARITH STREQUAL "float" OR MC_ARITH STREQUAL "fixed"))
    message(FATAL_ERROR "MC_ARITH must be float or fixed, not '${MC_ARITH}'")
endif()
if(MC_PORT STREQUAL "host")
    set(MC_HAVE_FLOAT 1)
    set(MC_HAVE_FIXED 1)
elseif(MC_ARITH STREQUAL "fixed")
    set(MC_HAVE_FLOAT 0)
    set(MC_HAVE_FIXED 1)
else()
    set(MC_HAVE_FLOAT 1)
    set(MC_HAVE_FIXED 0)
endif()
add_library(mc_drive STATIC app/mc_drive.c)
target_include_directories(mc_drive PUBLIC app)
target_compile_definitions(mc_drive PUBLIC MC_HAVE_FLOAT=${MC_HAVE_FLOAT}
                           MC_HAVE_FIXED=${MC_HAVE_FIXED})
target_link_libraries(mc_drive PUBLIC hal_api mc_supsm mc_schema)
if(MC_HAVE_FLOAT)
    target_link_libraries(mc_drive PUBLIC mc_core)
endif()
if(MC_HAVE_FIXED)
    target_link_libraries(mc_drive PUBLIC mcq_core)
endif()
target_compile_options(mc_drive PRIVATE ${MC_FW_WARNINGS})

# CAN protocol (pure encode/decode, parameter record) and the CAN service
# of the drive (docs/can.md).
add_library(mc_can STATIC can/mc_can.c can/mc_params.c)
target_include_directories(mc_can PUBLIC can)
target_link_libraries(mc_can PUBLIC mc_schema mc_supsm hal_api)
target_compile_options(mc_can PRIVATE ${MC_FW_WARNINGS})

# Cold code on the MCU images: the configuration checks, the parameter
# record and its store run at boot, on a PARAM_SET or a SAVE, never per
# tick: -Os buys flash (stm32f4: these objects sit in sector 4, the cold
# region, docs/mcu.md; cortex-m0: 32 KiB budget) at no cost to the tick.
if(CMAKE_CROSSCOMPILING)
    set_source_files_properties(core/mc_config.c core/mcq_config.c can/mc_params.c
                                PROPERTIES COMPILE_OPTIONS "-Os")
endif()
add_library(mc_app_can STATIC app/mc_app_can.c)
target_link_libraries(mc_app_can PUBLIC mc_drive mc_can)
target_compile_options(mc_app_can PRIVATE ${MC_FW_WARNINGS})
