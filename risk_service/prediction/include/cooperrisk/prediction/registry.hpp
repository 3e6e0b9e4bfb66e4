#pragma once
// Predictors by name (target cooperrisk_prediction_registry: app-layer glue that loads a
// predictor's settings from YAML into its config struct; the predictors never see YAML).
//
//   auto p = cooperrisk::prediction::make_predictor("map", settings_node);  // null = defaults
//   PredictionResult r = p->predict(input);
//
// Registration: every predictor has one file in src/registry/ holding a static
// PredictorRegistration (see registration.hpp). The registry library is linked with
// WHOLE_ARCHIVE, so those objects are never dropped by the linker even though nothing
// references them; link `cooperrisk_prediction_registry` (never its _objects archive).
// Threading: registration happens during static initialisation; afterwards every
// function here is safe to call from any thread.

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "cooperrisk/core/config_node.hpp"
#include "cooperrisk/prediction/predictor.hpp"

namespace cooperrisk::prediction {

/// Every registered predictor name, sorted ("cv", "map", ...).
[[nodiscard]] std::vector<std::string> predictor_names();

/// A new predictor `name` with `settings` (the YAML subtree of its settings; a null node
/// = all defaults) loaded over its config struct's defaults with config::load_into and
/// validated. Throws std::invalid_argument for an unknown name (the message lists the
/// known names) or a config that fails validation (naming the key), and
/// config::ConfigError for unknown keys or wrong types in `settings`.
[[nodiscard]] std::unique_ptr<Predictor> make_predictor(std::string_view name,
                                                        const config::Node& settings);

/// make_predictor() with the settings read from the YAML file `settings_file` (empty = all
/// defaults): what every command-line tool does. std::invalid_argument messages start
/// with the file, or with `source_without_file` when there is none (e.g. "--predictor");
/// YAML problems throw config::ConfigError naming the file, line and key.
[[nodiscard]] std::unique_ptr<Predictor> make_predictor_from_file(
    std::string_view name, const std::string& settings_file, std::string_view source_without_file);

/// The reference YAML of predictor `name`'s settings (its config struct's defaults with
/// help comments), for --print-default-config and the README. Throws like make_predictor.
[[nodiscard]] std::string default_settings_yaml(std::string_view name);

/// What a registration provides: a factory and the reference YAML of its settings.
struct PredictorEntry {
  std::function<std::unique_ptr<Predictor>(const config::Node& settings)> make;
  std::function<std::string()> default_settings_yaml;
};

/// Adds a predictor; called by PredictorRegistration's constructor. A duplicate name is a
/// programming error: std::logic_error (raised during static initialisation, so any
/// binary with two registrations of one name aborts at start-up).
void register_predictor(std::string name, PredictorEntry entry);

}  // namespace cooperrisk::prediction
