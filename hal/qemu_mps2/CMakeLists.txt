# SPDX-License-Identifier: MIT
# QEMU mps2-an385/an386 port: hal.h on the boards' SysTick and semihosting.
# The image that uses it (the PIL harness, tests/pil/target) plugs in the
# hardware model behind the encoder and DAC (hal_qemu_board_t).
add_library(hal_port STATIC hal_qemu_mps2.c semihost.c)
target_include_directories(hal_port PUBLIC . PRIVATE ${PROJECT_SOURCE_DIR}/hal/cortex_m)
target_link_libraries(hal_port PUBLIC hal_api hal_can_nofilter)
target_compile_options(hal_port PRIVATE ${MC_FW_WARNINGS})
