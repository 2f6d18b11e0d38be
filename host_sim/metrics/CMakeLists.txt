# SPDX-License-Identifier: MIT
# How a closed-loop run is scored (metrics.h): portable C with no host
# dependency, one library that SIL (host_sim), HIL (host_sim hil) and the
# PIL image (tests/pil/target, on the target ISA) link.
add_library(sim_metrics STATIC metrics.c)
target_include_directories(sim_metrics PUBLIC .)
target_compile_options(sim_metrics PRIVATE ${MC_WARNINGS})
target_link_libraries(sim_metrics PUBLIC m)
