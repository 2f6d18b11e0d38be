# SPDX-License-Identifier: MIT
# The RH-8D plant and encoder model (double precision): a library of its
# own, linked by host_sim, the tests and the PIL harness (tests/pil/target).
add_library(rh8d_plant STATIC rh8d_plant.c encoder.c)
target_include_directories(rh8d_plant PUBLIC .)
target_compile_options(rh8d_plant PRIVATE ${MC_WARNINGS})
target_link_libraries(rh8d_plant PUBLIC m)
