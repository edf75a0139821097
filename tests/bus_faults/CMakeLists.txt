# The fault model of sil/nodes/can_fault_bridge: seeded determinism, rates, what each
# fault does to a frame.
add_executable(bus_fault_model_tests bus_fault_model_test.cpp)
target_link_libraries(bus_fault_model_tests PRIVATE sil_bus_faults GTest::gtest_main fc_warnings)
gtest_discover_tests(bus_fault_model_tests)
