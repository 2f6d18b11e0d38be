# SPDX-License-Identifier: MIT
# mc_add_image(NAME LINKER_SCRIPT ld SOURCES src... LIBS lib... [COLD_SECTION sec])
# A bare-metal Cortex-M executable NAME.elf linked with the shared start-up
# code and cm_sections.ld, plus NAME.bin, NAME.map and a size line.
# COLD_SECTION: an output section the linker script places in a second,
# non-adjacent flash region (stm32f446re.ld: .text_cold in sector 4). A
# single raw binary would fill the gap between the regions with zeros (on
# the STM32F4 the parameter sectors 2-3, which a drag-and-drop or
# `flash write_image` of that .bin would overwrite), so NAME.bin then holds
# the first region only, NAME_cold.bin the cold section (its address is in
# the .map) and NAME.hex the whole image with its addresses. The image id
# (tools/fw_image_id.py) is written into the ELF before any of them.
function(mc_add_image name)
    cmake_parse_arguments(I "" "LINKER_SCRIPT;COLD_SECTION" "SOURCES;LIBS" ${ARGN})
    add_executable(${name} ${I_SOURCES} ${PROJECT_SOURCE_DIR}/hal/cortex_m/cm_startup.c)
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/hal/cortex_m)
    target_link_libraries(${name} PRIVATE ${I_LIBS})
    target_compile_options(${name} PRIVATE ${MC_FW_WARNINGS})
    target_link_options(${name} PRIVATE
        -T${I_LINKER_SCRIPT} -L${PROJECT_SOURCE_DIR}/hal/cortex_m
        -Wl,-Map=$<TARGET_FILE_DIR:${name}>/${name}.map -Wl,--cref)
    set_target_properties(${name} PROPERTIES SUFFIX ".elf"
        LINK_DEPENDS "${I_LINKER_SCRIPT};${PROJECT_SOURCE_DIR}/hal/cortex_m/cm_sections.ld")
    if(I_COLD_SECTION)
        # First the image id into both regions (tools/fw_image_id.py: the
        # boot runs only if they agree), then the raw files from that ELF.
        add_custom_command(TARGET ${name} POST_BUILD
            COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/fw_image_id.py
                    $<TARGET_FILE:${name}>
            COMMAND ${CMAKE_OBJCOPY} -O binary --remove-section=${I_COLD_SECTION}
                    $<TARGET_FILE:${name}> $<TARGET_FILE_DIR:${name}>/${name}.bin
            COMMAND ${CMAKE_OBJCOPY} -O binary --only-section=${I_COLD_SECTION}
                    $<TARGET_FILE:${name}> $<TARGET_FILE_DIR:${name}>/${name}_cold.bin
            COMMAND ${CMAKE_OBJCOPY} -O ihex $<TARGET_FILE:${name}>
                    $<TARGET_FILE_DIR:${name}>/${name}.hex
            COMMAND ${MC_SIZE} $<TARGET_FILE:${name}>
            VERBATIM)
    else()
        add_custom_command(TARGET ${name} POST_BUILD
            COMMAND ${CMAKE_OBJCOPY} -O binary $<TARGET_FILE:${name}>
                    $<TARGET_FILE_DIR:${name}>/${name}.bin
            COMMAND ${MC_SIZE} $<TARGET_FILE:${name}>
            VERBATIM)
    endif()
endfunction()
