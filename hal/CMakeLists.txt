# SPDX-License-Identifier: MIT
# The HAL interface, and the one port MC_PORT selects.
add_library(hal_api INTERFACE)
target_include_directories(hal_api INTERFACE include)

# MC_ASSERT's failure for every host build (a target's is in hal/cortex_m).
add_library(hal_assert_host STATIC host/hal_assert_host.c)
target_include_directories(hal_assert_host PRIVATE ${PROJECT_SOURCE_DIR}/firmware/core)
target_compile_options(hal_assert_host PRIVATE ${MC_WARNINGS})

if(MC_PORT STREQUAL "host")
    add_library(hal_port STATIC host/hal_host.c)
    target_include_directories(hal_port PUBLIC host)
    target_link_libraries(hal_port PUBLIC hal_api hal_can_nofilter hal_assert_host)
    target_compile_options(hal_port PRIVATE ${MC_FW_WARNINGS})
elseif(MC_PORT STREQUAL "stm32f4")
    add_subdirectory(stm32f4)   # NUCLEO-F446RE, register level
elseif(MC_PORT STREQUAL "qemu_mps2")
    add_subdirectory(qemu_mps2) # PIL: QEMU mps2-an385/an386 + plant model
elseif(MC_PORT STREQUAL "qemu_microbit")
    add_subdirectory(qemu_microbit) # PIL: QEMU microbit (nRF51, Cortex-M0) + plant model
elseif(MC_PORT STREQUAL "template")
    add_subdirectory(template)  # stubs for the next MCU, built for CI
else()
    message(FATAL_ERROR "unknown MC_PORT '${MC_PORT}'")
endif()

# What every port shares (hal/common): the CAN acceptance rules of hal.h
# (hal_common, which hal_api brings along) and the MCU ports' CAN boot
# frame (hal_bringup.h; hal_boot_frame, linked by the ports that send it
# and by host tests). Pure code, built beside every port.
add_library(hal_common STATIC common/hal_can_rules.c)
target_include_directories(hal_common PRIVATE include)
target_compile_options(hal_common PRIVATE ${MC_FW_WARNINGS})
target_link_libraries(hal_api INTERFACE hal_common)
# Ports without an acceptance filter or a second receive queue link this.
add_library(hal_can_nofilter STATIC common/hal_can_nofilter.c)
target_link_libraries(hal_can_nofilter PUBLIC hal_api)
target_compile_options(hal_can_nofilter PRIVATE ${MC_FW_WARNINGS})
add_library(hal_boot_frame STATIC common/hal_boot_frame.c)
target_link_libraries(hal_boot_frame PUBLIC hal_api)
target_compile_options(hal_boot_frame PRIVATE ${MC_FW_WARNINGS})

# HIL-over-CAN port (hal/can_hil): portable, so it is built beside the
# selected port; the host virtual drive links it instead of hal_port.
# Its two frames are the port's own (hal_can_hil_frame.h): a pure codec the
# plant side links too, so hal/ includes nothing from firmware/can.
add_library(hal_can_hil_frame STATIC can_hil/hal_can_hil_frame.c)
target_include_directories(hal_can_hil_frame PUBLIC can_hil)
target_link_libraries(hal_can_hil_frame PUBLIC hal_api)
target_compile_options(hal_can_hil_frame PRIVATE ${MC_FW_WARNINGS})
add_library(hal_port_can_hil STATIC can_hil/hal_can_hil.c)
target_include_directories(hal_port_can_hil PUBLIC can_hil)
target_link_libraries(hal_port_can_hil PUBLIC hal_api hal_can_hil_frame hal_can_nofilter
                      hal_assert_host)
target_compile_options(hal_port_can_hil PRIVATE ${MC_FW_WARNINGS})
