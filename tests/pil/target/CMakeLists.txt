# SPDX-License-Identifier: MIT
# The PIL image (a test harness, not a port): the firmware's drive and
# control core on the target ISA over the qemu_mps2 port, with the RH-8D
# plant library (host_sim/plant) as the board's hardware.
include(${PROJECT_SOURCE_DIR}/cmake/mc_image.cmake)
# The board: mps2 (pil-m4, pil-m3) or microbit (pil-m0, 16 KiB RAM).
if(MC_PORT STREQUAL "qemu_microbit")
    set(MC_PIL_LD ${PROJECT_SOURCE_DIR}/hal/qemu_microbit/microbit.ld)
else()
    set(MC_PIL_LD ${PROJECT_SOURCE_DIR}/hal/qemu_mps2/mps2.ld)
endif()
mc_add_image(mc_pil
    LINKER_SCRIPT ${MC_PIL_LD}
    SOURCES pil_main.c
    LIBS mc_drive hal_port rh8d_plant sim_metrics)
# pil_main.c includes its board's header by HAL_QEMU_MICROBIT (hal_port sets it).
# The 32x32->64 product (and the 64-bit products on it) on the target ISA
# against independent forms (tests/pil: pil_<tag>_mul_check).
if(MC_ARITH STREQUAL "fixed")
    mc_add_image(mcq_mul_check
        LINKER_SCRIPT ${MC_PIL_LD}
        SOURCES mcq_mul_check.c
        LIBS hal_port mcq_core)
endif()
