# SPDX-License-Identifier: MIT
# STM32F446RE (NUCLEO-F446RE) port, register level, and the firmware image.
include(${PROJECT_SOURCE_DIR}/cmake/mc_image.cmake)
# The port's sources, also compiled for the host against the peripheral
# model by tests/port (STM32F4_PORT_SOURCES, -DSTM32F4_PORT_MODEL).
set(STM32F4_PORT_SOURCES hal_stm32f4.c ad5761r.c bxcan.c uart_stm32f4.c
    flash_store.c flash_store_f446.c)
list(TRANSFORM STM32F4_PORT_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
set(STM32F4_PORT_SOURCES ${STM32F4_PORT_SOURCES} PARENT_SCOPE)
add_library(hal_port STATIC ${STM32F4_PORT_SOURCES} vectors_stm32f446.c)
# Cold: the parameter store runs on SAVE and at boot only (firmware/CMakeLists.txt).
# hal_stm32f4.c is mostly cold too (clock tree, pin and peripheral set-up,
# the boot report's text: 2.3 KB of its 4.3 KB at -O2); its tick-path
# functions are single register accesses and the TIM6 wrapper, where -Os
# changes little. -Os there saves 1.2 KB (it was needed while the whole
# image had to fit sectors 0-1; now the cold objects live in sector 4,
# stm32f446re.ld, and -Os keeps them small there).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/flash_store.c
                            ${CMAKE_CURRENT_SOURCE_DIR}/hal_stm32f4.c
                            PROPERTIES COMPILE_OPTIONS "-Os")
target_include_directories(hal_port PUBLIC . PRIVATE ${PROJECT_SOURCE_DIR}/hal/cortex_m)
# hal_boot_frame: the boot frame of the boot report (hal/ includes nothing
# from firmware/can: tests/arrows).
target_link_libraries(hal_port PUBLIC hal_api hal_boot_frame)
target_compile_options(hal_port PRIVATE ${MC_FW_WARNINGS})
target_compile_definitions(hal_port PRIVATE ${MC_FW_VERSION_DEFS})

mc_add_image(mc_stm32f4
    LINKER_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/stm32f446re.ld
    COLD_SECTION .text_cold
    SOURCES ${PROJECT_SOURCE_DIR}/firmware/app/mc_main.c
    LIBS mc_drive mc_app_can hal_port)
# The vector table lives in hal_port; keep it even though nothing calls it.
target_link_options(mc_stm32f4 PRIVATE -Wl,--undefined=stm32f446_irq_vectors)

# cmake --build --preset stm32f4 --target flash: program the board over its
# ST-LINK with OpenOCD (Debian package openocd, board/st_nucleo_f4.cfg).
find_program(MC_OPENOCD openocd)
if(MC_OPENOCD)
    # The two regions' raw files at their addresses (not the .elf): an
    # OpenOCD before 0.11 merges an ELF's segments of one bank and erases
    # the sectors between them, i.e. the parameters in sectors 2-3.
    # `flash write_image erase` of a .bin erases only the sectors it covers.
    set(MC_F4_PROGRAM
        -c "init" -c "reset halt"
        -c "flash write_image erase $<TARGET_FILE_DIR:mc_stm32f4>/mc_stm32f4.bin 0x08000000 bin"
        -c "flash write_image erase $<TARGET_FILE_DIR:mc_stm32f4>/mc_stm32f4_cold.bin 0x08010000 bin"
        -c "verify_image $<TARGET_FILE_DIR:mc_stm32f4>/mc_stm32f4.bin 0x08000000 bin"
        -c "verify_image $<TARGET_FILE_DIR:mc_stm32f4>/mc_stm32f4_cold.bin 0x08010000 bin"
        -c "reset run" -c "shutdown")
    add_custom_target(flash
        COMMAND ${MC_OPENOCD} -f board/st_nucleo_f4.cfg ${MC_F4_PROGRAM}
        DEPENDS mc_stm32f4
        COMMENT "Flashing mc_stm32f4.bin (sectors 0-1) and mc_stm32f4_cold.bin (sector 4) through the NUCLEO's ST-LINK with OpenOCD"
        VERBATIM)
else()
    add_custom_target(flash
        COMMAND ${CMAKE_COMMAND} -E echo
                "openocd not found: sudo apt-get install openocd, then reconfigure"
        COMMAND ${CMAKE_COMMAND} -E false
        VERBATIM)
endif()

# First flash of a board, or to start from defaults: erase the parameter
# sectors (2 and 3) too. `flash` leaves them alone so a re-flash keeps the
# saved parameters (docs/bringup.md; docs/mcu.md, parameter sectors).
if(MC_OPENOCD)
    add_custom_target(flash-erase-params
        COMMAND ${MC_OPENOCD} -f board/st_nucleo_f4.cfg
                -c "init" -c "reset halt" -c "flash erase_sector 0 2 3"
                -c "shutdown"
        COMMAND ${MC_OPENOCD} -f board/st_nucleo_f4.cfg ${MC_F4_PROGRAM}
        DEPENDS mc_stm32f4
        COMMENT "Erasing the parameter sectors 2-3 and flashing both regions"
        VERBATIM)
endif()
