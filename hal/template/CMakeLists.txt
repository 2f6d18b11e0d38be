# SPDX-License-Identifier: MIT
# Template port: every HAL function stubbed. Built into a complete image so
# CI notices when hal.h changes, and so the Cortex-M0 budgets (preset
# cortex-m0) are measured on the real core + application.
include(${PROJECT_SOURCE_DIR}/cmake/mc_image.cmake)
add_library(hal_port STATIC hal_template.c)
target_include_directories(hal_port PRIVATE ${PROJECT_SOURCE_DIR}/hal/cortex_m)
target_link_libraries(hal_port PUBLIC hal_api)
target_compile_options(hal_port PRIVATE ${MC_FW_WARNINGS})

mc_add_image(mc_template
    LINKER_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/template.ld
    SOURCES ${PROJECT_SOURCE_DIR}/firmware/app/mc_main.c
    LIBS mc_drive mc_app_can hal_port)
