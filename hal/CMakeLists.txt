# The HAL interface, and the one port MC_PORT selects.
add_library(hal_api INTERFACE)
target_include_directories(hal_api INTERFACE include)

if(MC_PORT STREQUAL "host")
    add_library(hal_port STATIC host/hal_host.c)
    target_include_directories(hal_port PUBLIC host)
    target_link_libraries(hal_port PUBLIC hal_api)
    target_compile_options(hal_port PRIVATE ${MC_FW_WARNINGS})
else()
    message(FATAL_ERROR "unknown MC_PORT '${MC_PORT}'")
endif()
