# Component tests of the control core: analytic expectations, in float and double.
add_executable(core_tests
  arming_and_handoff_test.cpp
  attitude_command_filter_test.cpp
  attitude_kinematics_test.cpp
  barrier_gain_law_test.cpp
  composite_ndi_position_law_test.cpp
  controller_log_test.cpp
  extended_state_observer_test.cpp
  filtered_differentiator_test.cpp
  flight_controller_test.cpp
  garbage_input_test.cpp
  harmonic_disturbance_observer_test.cpp
  hdo_constant_mode_test.cpp
  higher_order_sliding_mode_observer_test.cpp
  minimum_jerk_path_test.cpp
  ndi_attitude_law_test.cpp
  observer_gap_and_gate_test.cpp
  ppc_position_law_test.cpp
  prescribed_performance_test.cpp
  reference_kind_test.cpp
  reference_trajectory_test.cpp
  rotor_mixer_test.cpp
  scalar_math_test.cpp
  thrust_vector_inversion_test.cpp
  yaw_wrap_test.cpp
)
target_link_libraries(core_tests PRIVATE fc_core GTest::gtest_main fc_warnings)
gtest_discover_tests(core_tests)

# --- Fixed-point scalar (issue 10): the Q31.32 type and its math facade, against exact
# 128-bit integers and long double (docs/fixed-point.md).
add_executable(fixed_point_tests
  fixed_point_arithmetic_test.cpp
  fixed_point_eigen_test.cpp
  fixed_point_math_test.cpp
)
target_link_libraries(fixed_point_tests PRIVATE fc_core GTest::gtest_main fc_warnings)
gtest_discover_tests(fixed_point_tests)
