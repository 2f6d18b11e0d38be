# Portable control core: C99, no hardware, OS or simulator header, float32.
add_library(mc_core STATIC
    core/mc_config.c
    core/mc_smc.c
    core/mc_rsmc.c
    core/mc_pid.c
    core/mc_vel.c
    core/mc_traj.c
    core/mc_out.c
    core/mc_sup.c
)
target_include_directories(mc_core PUBLIC core)
target_compile_options(mc_core PRIVATE ${MC_FW_WARNINGS})
find_library(MC_LIBM m)
if(MC_LIBM)
    target_link_libraries(mc_core PUBLIC ${MC_LIBM})
endif()

# The application: the 1 ms tick, talking to the hardware through hal.h.
add_library(mc_app STATIC app/mc_app.c)
target_include_directories(mc_app PUBLIC app)
target_link_libraries(mc_app PUBLIC mc_core hal_api)
target_compile_options(mc_app PRIVATE ${MC_FW_WARNINGS})

# CAN protocol (pure encode/decode, parameter record) and the CAN service
# of the application (docs/can.md).
add_library(mc_can STATIC can/mc_can.c can/mc_params.c)
target_include_directories(mc_can PUBLIC can)
target_link_libraries(mc_can PUBLIC mc_core hal_api)
target_compile_options(mc_can PRIVATE ${MC_FW_WARNINGS})

add_library(mc_app_can STATIC app/mc_app_can.c)
target_link_libraries(mc_app_can PUBLIC mc_app mc_can)
target_compile_options(mc_app_can PRIVATE ${MC_FW_WARNINGS})
