// The registry: names, creation with settings, unknown names and bad settings.
#include <gtest/gtest.h>

#include "cooperrisk/core/config.hpp"
#include "cooperrisk/prediction/registry.hpp"

namespace cooperrisk::prediction {
namespace {

config::Node yaml(const char* text) { return config::parse_string(text, "settings"); }

TEST(PredictorRegistryTest, ListsTheBuiltInPredictorsSorted) {
  EXPECT_EQ(predictor_names(),
            (std::vector<std::string>{"cooperrisk", "cooperrisk_marginal", "cv", "lstm", "map"}));
}

TEST(PredictorRegistryTest, CreatesByNameWithDefaultsOrSettings) {
  EXPECT_EQ(make_predictor("cv", yaml(""))->name(), "cv");
  EXPECT_EQ(make_predictor("map", yaml("max_modes: 3\nscene: {enabled: false}"))->name(), "map");
}

TEST(PredictorRegistryTest, UnknownNameListsTheKnownOnes) {
  try {
    (void)make_predictor("qcnet", yaml(""));
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(
        e.what(),
        "unknown predictor \"qcnet\" (known: cooperrisk, cooperrisk_marginal, cv, lstm, map)");
  }
}

TEST(PredictorRegistryTest, InvalidSettingsNameTheKey) {
  EXPECT_THROW((void)make_predictor("map", yaml("max_mode: 3")), config::ConfigError);
  try {
    (void)make_predictor("map", yaml("max_modes: 0"));
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "map.max_modes = 0, expected >= 1");
  }
  EXPECT_THROW((void)make_predictor("cv", yaml("vehicle: {along_v_mps: -1}")),
               std::invalid_argument);
}

TEST(PredictorRegistryTest, DefaultSettingsRoundTrip) {
  const std::string text = default_settings_yaml("map");
  EXPECT_NE(text.find("max_modes: 6"), std::string::npos);
  EXPECT_EQ(make_predictor("map", config::parse_string(text, "reference"))->name(), "map");
  EXPECT_NE(default_settings_yaml("cv").find("min_speed_for_heading_mps"), std::string::npos);
}

}  // namespace
}  // namespace cooperrisk::prediction
