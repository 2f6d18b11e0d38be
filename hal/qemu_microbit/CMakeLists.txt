# SPDX-License-Identifier: MIT
# QEMU microbit port (nRF51822, Cortex-M0): hal.h on the core's SysTick and
# semihosting (the mps2 port's semihost.c: the calls are those of ARMv6-M
# too). The image that uses it (the PIL harness, tests/pil/target) plugs in
# the hardware model behind the encoder and DAC (hal_qemu_board_t); only the
# board (clock, memory, histogram size) differs from mps2.
# The port's code is the mps2 one (it takes the clock from the board); the
# define tells the image (tests/pil/target) which board header to include.
add_library(hal_port STATIC ${PROJECT_SOURCE_DIR}/hal/qemu_mps2/hal_qemu_mps2.c
            ${PROJECT_SOURCE_DIR}/hal/qemu_mps2/semihost.c)
target_compile_definitions(hal_port PUBLIC HAL_QEMU_MICROBIT=1)
target_include_directories(hal_port PUBLIC . ${PROJECT_SOURCE_DIR}/hal/qemu_mps2
                           PRIVATE ${PROJECT_SOURCE_DIR}/hal/cortex_m)
target_link_libraries(hal_port PUBLIC hal_api hal_can_nofilter)
target_compile_options(hal_port PRIVATE ${MC_FW_WARNINGS})
