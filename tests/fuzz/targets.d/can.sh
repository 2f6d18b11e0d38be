# SPDX-License-Identifier: MIT
# Sourced by tools/check.d/60-fuzz.sh: the CAN service and parameter record.
build can_frames tests/fuzz/fuzz_can_frames.c firmware/app/mc_app_can.c firmware/app/mc_drive.c \
    firmware/can/mc_can.c firmware/can/mc_params.c firmware/core/*.c hal/host/hal_host.c \
    hal/host/hal_assert_host.c hal/common/hal_can_nofilter.c hal/common/hal_can_rules.c \
    -DMC_HAVE_FLOAT=1 -DMC_HAVE_FIXED=1 -Ifirmware/app -Ifirmware/can -Ifirmware/core -Ihal/include -Ihal/host
