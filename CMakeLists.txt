# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.20)
project(rh8d_smc_drive VERSION 0.1.0 LANGUAGES C)

# Which implementation of hal/include/hal.h this build links.
set(MC_PORT "host" CACHE STRING "HAL port: host, stm32f4, qemu_mps2, qemu_microbit, template")
set_property(CACHE MC_PORT PROPERTY STRINGS host stm32f4 qemu_mps2 qemu_microbit template)
option(MC_SANITIZE "Build host code with AddressSanitizer and UBSan" OFF)

set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Strict warnings for everything we write; the firmware adds more below.
set(MC_WARNINGS -Wall -Wextra -Werror -Wconversion -Wdouble-promotion -Wshadow
    -Wstrict-prototypes -Wmissing-prototypes -Wcast-qual -Wundef)
# Firmware: also sign conversions, float equality, every enum case.
set(MC_FW_WARNINGS ${MC_WARNINGS} -Wsign-conversion -Wfloat-equal -Wswitch-enum)
# Firmware version for boot reports (hal/stm32f4 boot line and CAN boot frame).
set(MC_FW_VERSION_DEFS MC_FW_VERSION="${PROJECT_VERSION}"
    MC_FW_VERSION_MAJOR=${PROJECT_VERSION_MAJOR} MC_FW_VERSION_MINOR=${PROJECT_VERSION_MINOR}
    MC_FW_VERSION_PATCH=${PROJECT_VERSION_PATCH})

if(MC_SANITIZE)
    add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all
                        -fno-omit-frame-pointer)
    add_link_options(-fsanitize=address,undefined)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

add_subdirectory(firmware)
add_subdirectory(hal)
# The plant model: the simulator's and the PIL harness's, never the firmware's.
if(MC_PORT STREQUAL "host" OR MC_PORT STREQUAL "qemu_mps2" OR MC_PORT STREQUAL "qemu_microbit")
    add_subdirectory(host_sim/plant)
    add_subdirectory(host_sim/metrics) # the scoring, for SIL, HIL and PIL alike
endif()
if(MC_PORT STREQUAL "qemu_mps2" OR MC_PORT STREQUAL "qemu_microbit")
    add_subdirectory(tests/pil/target) # the PIL image
endif()

if(MC_PORT STREQUAL "host")
    add_subdirectory(host_sim)
    include(CTest)
    if(BUILD_TESTING)
        add_subdirectory(tests)
    endif()
endif()
