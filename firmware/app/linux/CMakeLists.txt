# The SIL flight-controller process: FlightController behind SocketCAN (hal/linux).
add_executable(fc_node fc_node_main.cpp fc_node_options.cpp)
target_include_directories(fc_node PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(fc_node PRIVATE fc_core fc_protocol hal_linux fc_warnings)
