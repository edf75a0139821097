# Component tests of the control core: analytic expectations, in float and double.
add_executable(core_tests
  arming_and_handoff_test.cpp
  attitude_command_filter_test.cpp
  attitude_kinematics_test.cpp
  barrier_gain_law_test.cpp
  composite_ndi_position_law_test.cpp
  control_branches_test.cpp
  controller_log_test.cpp
  extended_state_observer_test.cpp
  filtered_differentiator_test.cpp
  flight_controller_test.cpp
  flight_controller_jump_gate_test.cpp
  flight_controller_configure_test.cpp
  flight_controller_observer_feed_test.cpp
  garbage_input_test.cpp
  guidance_branches_test.cpp
  harmonic_disturbance_observer_test.cpp
  hdo_constant_mode_test.cpp
  hdo_feedforward_lead_test.cpp
  higher_order_sliding_mode_observer_test.cpp
  minimum_jerk_path_test.cpp
  ndi_attitude_law_test.cpp
  observer_branches_test.cpp
  observer_gap_and_gate_test.cpp
  position_observer_branches_test.cpp
  ppc_barrier_branches_test.cpp
  ppc_position_law_test.cpp
  prescribed_performance_branches_test.cpp
  prescribed_performance_test.cpp
  reference_kind_test.cpp
  reference_trajectory_test.cpp
  rotor_mixer_test.cpp
  float_trigonometry_test.cpp
  scalar_math_test.cpp
  thrust_vector_inversion_test.cpp
  velocity_averaging_test.cpp
  yaw_wrap_test.cpp
)
target_link_libraries(core_tests PRIVATE fc_core GTest::gtest_main fc_warnings)
# GoogleTest and Eigen parsed once for the 30 units, not once per unit (docs/reliability.md
# section 7: precompiling them costs about 7 s of CPU, each unit then compiles 0.6-2 s
# faster). Not for protocol_tests: with GoogleTest precompiled, GCC 12 at -O3 reports a false
# -Warray-bounds inside libstdc++ in mocap_pose_test.cpp, an error with -Werror (without the
# precompiled header GCC does not report it). Not with ccache as the launcher (the worktrees'
# ccache.env): without sloppiness pch_defines,time_macros ccache does not cache a unit that
# uses a precompiled header, so all 29 would compile on every build of every worktree.
if(NOT CMAKE_CXX_COMPILER_LAUNCHER MATCHES "ccache")
  target_precompile_headers(core_tests PRIVATE <gtest/gtest.h> <Eigen/Core> <Eigen/Geometry>)
endif()
gtest_discover_tests(core_tests)

# --- Onboard estimation (docs/estimation.md): the plant's raw sensors and the estimator,
# judged against the plant's truth on seeded runs (links the plant: the truth it needs).
add_executable(estimation_tests
  inertial_navigation_filter_test.cpp
  inertial_sensor_models_test.cpp
  estimator_flight_test.cpp
  estimator_state_source_test.cpp
)
target_link_libraries(estimation_tests PRIVATE fc_core fc_protocol sil_plant sil_experiment GTest::gtest_main fc_warnings)
gtest_discover_tests(estimation_tests)

# Flight mode machine (issue 9: modes, pre-arm checks, failsafes, trajectory admission) and
# the long-flight reference phase.
add_executable(flight_mode_tests
  arming_status_schedule_test.cpp
  board_health_test.cpp
  braking_and_descent_test.cpp
  esc_health_test.cpp
  flight_application_split_test.cpp
  flight_command_link_test.cpp
  flight_mode_admission_test.cpp
  flight_mode_arming_test.cpp
  flight_mode_brake_test.cpp
  flight_mode_command_bus_test.cpp
  flight_mode_config_test.cpp
  flight_mode_failsafe_test.cpp
  flight_mode_pose_loss_test.cpp
  flight_mode_time_conversion_test.cpp
  flight_mode_transition_test.cpp
  flight_status_code_test.cpp
  reference_long_flight_test.cpp
  trajectory_admission_branches_test.cpp
  watchdog_reset_latch_test.cpp
  can_arrival_test.cpp
  fault_record_state_test.cpp
)
target_link_libraries(flight_mode_tests PRIVATE fc_core GTest::gtest_main fc_warnings)
target_include_directories(flight_mode_tests PRIVATE ${PROJECT_SOURCE_DIR})
gtest_discover_tests(flight_mode_tests)

# --- Fixed-point scalar (issue 10): the Q31.32 type and its math facade, against exact
# 128-bit integers and long double (docs/fixed-point.md).
add_executable(fixed_point_tests
  fixed_point_arithmetic_test.cpp
  fixed_point_eigen_test.cpp
  fixed_point_math_test.cpp
)
target_link_libraries(fixed_point_tests PRIVATE fc_core GTest::gtest_main fc_warnings)
gtest_discover_tests(fixed_point_tests)

# --- Fuzzing and coverage (issue 12): regression tests of the fuzz targets' findings
# (tests/fuzz, docs/reliability.md).
add_executable(fuzz_findings_tests fuzz_findings_test.cpp)
target_link_libraries(fuzz_findings_tests PRIVATE fc_core sil_candump sil_experiment GTest::gtest_main fc_warnings)
gtest_discover_tests(fuzz_findings_tests)

# --- Parameters (issue 9): the registry over the flight configuration, the DroneCAN
# parameter services, and the two-copy flash store against a model of the STM32F4's flash
# interface from RM0090 (docs/parameters.md).
add_executable(parameter_tests
  parameter_file_storage_test.cpp
  parameter_registry_test.cpp
  parameter_service_test.cpp
  parameter_store_test.cpp
)
target_link_libraries(parameter_tests PRIVATE fc_core GTest::gtest_main fc_warnings)
target_include_directories(parameter_tests PRIVATE ${PROJECT_SOURCE_DIR})
gtest_discover_tests(parameter_tests)
# fc_node's parameters off the bus and the ground tool's side of the services
# (tests/sil/test_parameters.sh flies them over vcan); its commanded program with the ESCs;
# its lockstep clock and both programs' reaction to a restarted plant; its command line's
# configuration defaults.
add_executable(fc_node_parameter_tests fc_node_parameters_test.cpp commanded_program_esc_test.cpp
  lockstep_sample_clock_test.cpp fc_node_options_test.cpp
  ${PROJECT_SOURCE_DIR}/firmware/app/linux/fc_node_options.cpp
  ${PROJECT_SOURCE_DIR}/sil/nodes/ground_station_params.cpp)
target_link_libraries(fc_node_parameter_tests PRIVATE fc_core fc_protocol hal_linux GTest::gtest_main fc_warnings)
target_include_directories(fc_node_parameter_tests PRIVATE ${PROJECT_SOURCE_DIR})
gtest_discover_tests(fc_node_parameter_tests)
# docs/parameters.md holds the table this program generates from the registry, verbatim.
add_executable(parameter_table_markdown parameter_table_markdown_main.cpp)
target_link_libraries(parameter_table_markdown PRIVATE fc_interfaces fc_warnings)
target_include_directories(parameter_table_markdown PRIVATE ${PROJECT_SOURCE_DIR})
add_test(NAME parameter_table_doc
         COMMAND parameter_table_markdown --check ${PROJECT_SOURCE_DIR}/docs/parameters.md)
# It replaces the global allocation functions: not in the AddressSanitizer build (as no_heap_test).
if(NOT CMAKE_CXX_FLAGS MATCHES "sanitize=address")
  add_executable(parameter_no_heap_test parameter_no_heap_test.cpp)
  target_link_libraries(parameter_no_heap_test PRIVATE fc_core GTest::gtest_main fc_warnings)
  target_include_directories(parameter_no_heap_test PRIVATE ${PROJECT_SOURCE_DIR})
  gtest_discover_tests(parameter_no_heap_test)
  add_executable(esc_status_no_heap_test esc_status_no_heap_test.cpp)
  target_link_libraries(esc_status_no_heap_test PRIVATE fc_core GTest::gtest_main fc_warnings)
  target_include_directories(esc_status_no_heap_test PRIVATE ${PROJECT_SOURCE_DIR})
  gtest_discover_tests(esc_status_no_heap_test)
endif()

# --- ICM-42688-P SPI driver (issue 8): boot, self-test and per-sample checks against a
# register-level model of the part (docs/imu-driver.md).
add_executable(imu_driver_tests icm42688p_driver_test.cpp)
target_link_libraries(imu_driver_tests PRIVATE fc_core GTest::gtest_main fc_warnings)
target_include_directories(imu_driver_tests PRIVATE ${PROJECT_SOURCE_DIR})
gtest_discover_tests(imu_driver_tests)
# It replaces the global allocation functions: not in the AddressSanitizer build (as no_heap_test).
if(NOT CMAKE_CXX_FLAGS MATCHES "sanitize=address")
  add_executable(imu_driver_no_heap_test icm42688p_no_heap_test.cpp)
  target_link_libraries(imu_driver_no_heap_test PRIVATE fc_core GTest::gtest_main fc_warnings)
  target_include_directories(imu_driver_no_heap_test PRIVATE ${PROJECT_SOURCE_DIR})
  gtest_discover_tests(imu_driver_no_heap_test)
endif()
