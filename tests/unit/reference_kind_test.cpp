#include "firmware/guidance/reference_kind.hpp"

#include <gtest/gtest.h>

namespace fc {
namespace {

TEST(ReferenceKind, EveryNameParsesBackToItsKind) {
  const ReferenceKind kinds[] = {ReferenceKind::kPaperHelix, ReferenceKind::kHelix, ReferenceKind::kLemniscate,
                                 ReferenceKind::kHover, ReferenceKind::kWaypoints};
  const char* const names[] = {"paper-helix", "helix", "lemniscate", "hover", "waypoints"};
  for (std::size_t i = 0; i < kReferenceKindCount; ++i) {
    EXPECT_EQ(reference_kind_name(kinds[i]), names[i]);
    ReferenceKind parsed = ReferenceKind::kHover;
    if (kinds[i] == ReferenceKind::kHover) parsed = ReferenceKind::kHelix;
    ASSERT_TRUE(parse_reference_kind(names[i], parsed)) << names[i];
    EXPECT_EQ(parsed, kinds[i]);
  }
}

TEST(ReferenceKind, UnknownNamesAreRefusedAndLeaveTheKindAlone) {
  for (const char* bad : {"", "Helix", "helix ", "paper_helix", "unknown", "waypoint", "lemniscates"}) {
    ReferenceKind kind = ReferenceKind::kLemniscate;
    EXPECT_FALSE(parse_reference_kind(bad, kind)) << '"' << bad << '"';
    EXPECT_EQ(kind, ReferenceKind::kLemniscate);
  }
  EXPECT_EQ(reference_kind_name(static_cast<ReferenceKind>(200)), "unknown");
}

}  // namespace
}  // namespace fc
