// fc_node's controller configuration by default: the STM32F405 image's (flight()) for a
// commanded flight, the paper's for the paper's experiment, --config over either.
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

}  // namespace
}  // namespace fc::app::linux_node
