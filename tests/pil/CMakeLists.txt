# SPDX-License-Identifier: MIT
# Processor-in-the-loop: the images of the pil-m4 / pil-m3 / pil-m0 cross
# presets run in QEMU (mps2-an386, mps2-an385, microbit) and are compared
# with host_sim on the same sweep rows (pil-m0: the fixed path on the
# Cortex-M0 instruction set, ARMv6-M). The
# images come from the cross build directories (tools/check.d/20-mcu.sh);
# without them, or without qemu-system-arm, the tests report SKIPPED.
set(MC_PIL_BUILD_ROOT "${PROJECT_SOURCE_DIR}/build" CACHE PATH
    "Directory holding the pil-m4/, pil-m3/ and pil-m0/ cross build trees")
find_program(MC_QEMU_ARM qemu-system-arm)
if(NOT MC_QEMU_ARM)
    set(MC_QEMU_ARM qemu-system-arm)
endif()

# Full-precision host reference for the reported differences.
add_executable(pil_host_ref pil_host_ref.c)
target_compile_options(pil_host_ref PRIVATE ${MC_WARNINGS})
target_link_libraries(pil_host_ref PRIVATE sim)

# name:machine:preset
foreach(spec m4:mps2-an386:pil-m4 m3:mps2-an385:pil-m3 m0:microbit:pil-m0)
    string(REPLACE ":" ";" img "${spec}")
    list(GET img 0 tag)
    list(GET img 1 machine)
    list(GET img 2 preset)
    # The issue's rows (vary design: the paper's Tables 1 and 2), plus the
    # extremes with the real inertia changed instead (vary payload).
    foreach(row design:1 design:1/20 design:20 payload:1/20 payload:20)
        string(REPLACE ":" ";" r "${row}")
        list(GET r 0 vary)
        list(GET r 1 delta)
        string(REPLACE "/" "_" dname "${delta}")
        if(vary STREQUAL "design")
            set(t pil_${tag}_delta_${dname})
        else()
            set(t pil_${tag}_payload_delta_${dname})
        endif()
        add_test(NAME ${t}
            COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/pil_run.py
                --qemu ${MC_QEMU_ARM} --machine ${machine}
                --image ${MC_PIL_BUILD_ROOT}/${preset}/bin/mc_pil.elf
                --host-sim $<TARGET_FILE:host_sim> --host-ref $<TARGET_FILE:pil_host_ref>
                --delta ${delta} --vary ${vary})
        set_tests_properties(${t} PROPERTIES LABELS "pil" SKIP_RETURN_CODE 77 TIMEOUT 300)
    endforeach()
    # The robust mode on the target ISA (pil-m3 and pil-m0 link the fixed path).
    foreach(row design:1 payload:1/20)
        string(REPLACE ":" ";" r "${row}")
        list(GET r 0 vary)
        list(GET r 1 delta)
        string(REPLACE "/" "_" dname "${delta}")
        set(t pil_${tag}_robust_${vary}_delta_${dname})
        add_test(NAME ${t}
            COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/pil_run.py
                --qemu ${MC_QEMU_ARM} --machine ${machine}
                --image ${MC_PIL_BUILD_ROOT}/${preset}/bin/mc_pil.elf
                --host-sim $<TARGET_FILE:host_sim> --controller robust
                --delta ${delta} --vary ${vary})
        set_tests_properties(${t} PROPERTIES LABELS "pil" SKIP_RETURN_CODE 77 TIMEOUT 300)
    endforeach()
endforeach()

# The fixed path's products on the target ISA (tests/pil/target/
# mcq_mul_check.c): pil-m0 runs the ARMv6-M assembly of mcq_mul_u32_u32,
# pil-m3 UMULL; each against independent forms, exit status 0 or 1.
foreach(spec m3:mps2-an385:pil-m3 m0:microbit:pil-m0)
    string(REPLACE ":" ";" img "${spec}")
    list(GET img 0 tag)
    list(GET img 1 machine)
    list(GET img 2 preset)
    set(t pil_${tag}_mul_check)
    add_test(NAME ${t}
        COMMAND sh -c "test -f \"$0\" || { echo \"SKIP: $0 not built\"; exit 77; }; command -v \"$1\" >/dev/null || { echo \"SKIP: $1 not found\"; exit 77; }; exec \"$1\" -M \"$2\" -nographic -monitor none -serial none -semihosting-config enable=on,target=native -kernel \"$0\""
            ${MC_PIL_BUILD_ROOT}/${preset}/bin/mcq_mul_check.elf ${MC_QEMU_ARM} ${machine})
    set_tests_properties(${t} PROPERTIES LABELS "pil" SKIP_RETURN_CODE 77 TIMEOUT 300)
endforeach()
