# The SIL flight-controller process: FlightController behind SocketCAN (hal/linux).
add_executable(fc_node fc_node_main.cpp fc_node_options.cpp)
target_include_directories(fc_node PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(fc_node PRIVATE fc_core fc_protocol hal_linux fc_warnings)
# GetNodeInfo's vcs_commit: the commit this build tree was configured from (stale after new
# commits until the next configure; 0 without git).
execute_process(COMMAND git rev-parse --short=8 HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE FC_VCS_COMMIT_HEX OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(FC_VCS_COMMIT_HEX)
  target_compile_definitions(fc_node PRIVATE FC_VCS_COMMIT=0x${FC_VCS_COMMIT_HEX})
endif()
