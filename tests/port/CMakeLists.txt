# SPDX-License-Identifier: MIT
# Register-level tests of the STM32F446 port (hal/stm32f4) on the host:
# the target sources, unchanged, built with -DSTM32F4_PORT_MODEL against
# the peripheral model (port_model.c). CTest label `port`.
set(STM32F4_DIR ${PROJECT_SOURCE_DIR}/hal/stm32f4)
add_library(stm32f4_port_model STATIC
    ${STM32F4_DIR}/hal_stm32f4.c ${STM32F4_DIR}/ad5761r.c ${STM32F4_DIR}/bxcan.c
    ${STM32F4_DIR}/uart_stm32f4.c ${STM32F4_DIR}/flash_store.c ${STM32F4_DIR}/flash_store_f446.c)
target_include_directories(stm32f4_port_model PUBLIC ${STM32F4_DIR}
    ${PROJECT_SOURCE_DIR}/hal/cortex_m ${PROJECT_SOURCE_DIR}/hal/include)
target_compile_definitions(stm32f4_port_model PUBLIC STM32F4_PORT_MODEL ${MC_FW_VERSION_DEFS})
target_link_libraries(stm32f4_port_model PUBLIC hal_api hal_boot_frame)
target_compile_options(stm32f4_port_model PRIVATE ${MC_FW_WARNINGS})
mc_add_cmocka_test(test_port SOURCES test_port.c port_model.c
    LIBS stm32f4_port_model mc_can LABELS port)
