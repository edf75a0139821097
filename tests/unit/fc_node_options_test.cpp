// fc_node's controller configuration by default: the STM32F405 image's (flight()) for a
// commanded flight, the paper's for the paper's experiment, --config over either; and the
// board faults --boot-faults stands in for.
#include <gtest/gtest.h>

#include <initializer_list>
#include <string>
#include <vector>

#include "firmware/app/linux/fc_node_options.hpp"

namespace fc::app::linux_node {
namespace {

bool parse(std::initializer_list<const char*> args, FcNodeOptions& o) {
  std::vector<std::string> storage{"fc_node"};
  for (const char* a : args) storage.emplace_back(a);
  std::vector<char*> argv;
  for (std::string& s : storage) argv.push_back(s.data());
  return parse_fc_node_options(static_cast<int>(argv.size()), argv.data(), o);
}

TEST(FcNodeOptions, CommandedFlightFliesTheImagesFlightConfigurationByDefault) {
  FcNodeOptions o;
  ASSERT_TRUE(parse({}, o));
  EXPECT_EQ(o.program, FlightProgram::kCommanded);
  EXPECT_TRUE(o.flight_config);
}

TEST(FcNodeOptions, ThePapersExperimentFliesThePapersConfigurationByDefault) {
  FcNodeOptions o;
  ASSERT_TRUE(parse({"--flight", "paper-experiment"}, o));
  EXPECT_FALSE(o.flight_config);
}

TEST(FcNodeOptions, ConfigOverridesTheDefaultInEitherOrder) {
  FcNodeOptions a;
  ASSERT_TRUE(parse({"--config", "paper", "--flight", "commanded"}, a));
  EXPECT_FALSE(a.flight_config);
  FcNodeOptions b;
  ASSERT_TRUE(parse({"--config", "flight", "--flight", "paper-experiment"}, b));
  EXPECT_TRUE(b.flight_config);
  FcNodeOptions c;
  ASSERT_TRUE(parse({"--flight", "paper-experiment", "--config", "flight"}, c));
  EXPECT_TRUE(c.flight_config);
}

TEST(FcNodeOptions, AnUnknownConfigurationIsRefused) {
  FcNodeOptions o;
  EXPECT_FALSE(parse({"--config", "flight-decoupled"}, o));
}

TEST(FcNodeOptions, BootFaultsStandInForAFaultedBoardOnCommandedFlightsOnly) {
  FcNodeOptions none;
  ASSERT_TRUE(parse({}, none));
  EXPECT_FALSE(none.boot_fault_record || none.boot_watchdog_reset);  // Linux has neither
  FcNodeOptions record;
  ASSERT_TRUE(parse({"--boot-faults", "fault-record"}, record));
  EXPECT_TRUE(record.boot_fault_record && !record.boot_watchdog_reset);
  FcNodeOptions watchdog;
  ASSERT_TRUE(parse({"--boot-faults", "watchdog-reset"}, watchdog));
  EXPECT_TRUE(!watchdog.boot_fault_record && watchdog.boot_watchdog_reset);
  FcNodeOptions both;
  ASSERT_TRUE(parse({"--boot-faults", "both"}, both));
  EXPECT_TRUE(both.boot_fault_record && both.boot_watchdog_reset);
  FcNodeOptions o;
  EXPECT_FALSE(parse({"--boot-faults", "brown-out"}, o));
  EXPECT_FALSE(parse({"--flight", "paper-experiment", "--boot-faults", "both"}, o));  // it arms itself
  EXPECT_TRUE(parse({"--flight", "paper-experiment", "--boot-faults", "none"}, o));
}

TEST(FcNodeOptions, TheScheduleIsTicksByDefaultAndTheImagesOnRequest) {
  FcNodeOptions o;
  ASSERT_TRUE(parse({}, o));
  EXPECT_FALSE(o.position_loop_deferred);
  FcNodeOptions deferred;
  ASSERT_TRUE(parse({"--schedule", "position-deferred"}, deferred));
  EXPECT_TRUE(deferred.position_loop_deferred);
  FcNodeOptions paper;
  ASSERT_TRUE(parse({"--flight", "paper-experiment", "--schedule", "position-deferred"}, paper));
  EXPECT_TRUE(paper.position_loop_deferred);
  FcNodeOptions bad;
  EXPECT_FALSE(parse({"--schedule", "attitude-first"}, bad));
}

}  // namespace
}  // namespace fc::app::linux_node
