# Closed-loop tests: the firmware's FlightController against the independent plant.
add_executable(helix_flight_tests
  helix_bounds_test.cpp
  plant_step_test.cpp
  run_metrics_window_test.cpp
)
target_link_libraries(helix_flight_tests PRIVATE sil_experiment GTest::gtest_main fc_warnings)
gtest_discover_tests(helix_flight_tests)

# Its own executable: it replaces the global allocation functions. AddressSanitizer
# owns malloc itself, so the sanitizer build leaves this test to the release build.
if(NOT CMAKE_CXX_FLAGS MATCHES "sanitize=address")
  add_executable(no_heap_test no_heap_test.cpp)
  target_link_libraries(no_heap_test PRIVATE fc_core sil_plant GTest::gtest fc_warnings)
  gtest_discover_tests(no_heap_test)
endif()

# Flight mode machine (issue 9) flying the controller against the plant.
add_executable(flight_mode_closed_loop_tests flight_mode_closed_loop_test.cpp)
target_link_libraries(flight_mode_closed_loop_tests PRIVATE sil_experiment GTest::gtest_main fc_warnings)
gtest_discover_tests(flight_mode_closed_loop_tests)

# --- Fixed-point scalar (issue 10): the core in Q31.32 flying the helix in process.
add_executable(fixed_point_flight_tests fixed_point_flight_test.cpp)
target_link_libraries(fixed_point_flight_tests PRIVATE sil_experiment GTest::gtest_main fc_warnings)
gtest_discover_tests(fixed_point_flight_tests)
add_executable(fixed_point_range_probe_test fixed_point_range_probe_test.cpp)
target_link_libraries(fixed_point_range_probe_test PRIVATE fc_core sil_plant GTest::gtest_main fc_warnings)
gtest_discover_tests(fixed_point_range_probe_test)
# The fixed tick's calls per operation (a measurement tool run by hand, not a ctest:
# docs/fixed-point.md "Where the tick's instructions go").
add_executable(fixed_point_op_profile fixed_point_op_profile.cpp)
target_link_libraries(fixed_point_op_profile PRIVATE fc_core sil_plant fc_warnings)

# The pose-loss failsafe on the onboard estimator, flown in process over a ground plane
# (docs/flight-modes.md section 3b).
add_executable(pose_loss_failsafe_tests pose_loss_failsafe_test.cpp)
target_link_libraries(pose_loss_failsafe_tests PRIVATE sil_experiment GTest::gtest_main fc_warnings)
gtest_discover_tests(pose_loss_failsafe_tests)
