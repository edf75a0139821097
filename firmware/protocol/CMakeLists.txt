# DroneCAN protocol layer: codecs for RawCommand and the vehicle state, the state
# receiver, and the constants (IDs, filters) both ends and both drivers share.
# Runs on the 1 kHz path of the flight image: no heap, no exceptions, no RTTI.
# Plant-side code (RawCommand decoding, vehicle-state packing, the CAN FD vehicle-state
# encoder) is in files of its own, so the flight image, which links only what it calls,
# carries no double-precision code.
add_library(fc_protocol STATIC
  mocap_pose.cpp
  mocap_pose_receiver.cpp
  raw_command.cpp
  raw_command_decode.cpp
  raw_imu.cpp
  raw_imu_receiver.cpp
  vehicle_state_fd.cpp
  vehicle_state_fd_receiver.cpp
  vehicle_state_message.cpp
  vehicle_state_pack.cpp
  vehicle_state_receiver.cpp
  vehicle_state_unpack.cpp
)
target_link_libraries(fc_protocol PUBLIC fc_interfaces PRIVATE fc_warnings)
target_compile_options(fc_protocol PRIVATE -fno-exceptions -fno-rtti)
