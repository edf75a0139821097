# The campaign: its draw, statistics and shard files against their definitions (gtest), and
# a small campaign end to end (determinism, shard/merge equality, schema, rate bars).
add_executable(campaign_tests
  campaign_draw_test.cpp
  campaign_statistics_test.cpp
  sweep_test.cpp
)
target_link_libraries(campaign_tests PRIVATE sil_campaign GTest::gtest_main fc_warnings)
gtest_discover_tests(campaign_tests)

add_test(NAME campaign_small
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_campaign.sh $<TARGET_FILE:campaign> ${CMAKE_BINARY_DIR}/campaign_test)
# About 6 s in the release build; the sanitizer build is some 20 times slower.
set_tests_properties(campaign_small PROPERTIES TIMEOUT 900)
