#pragma once
// The one line a predictor's registration file needs (src/registry/<name>.cpp):
//
//   const PredictorRegistration<CvConfig, CvPredictor> kCv("cv");
//
// Config must be a config struct (core/config.hpp: visit_config, defaults in member
// initializers) with a free `std::optional<std::string> validate(const Config&)`, and
// Predictor constructible from Config. Only registration files include this header:
// it pulls in the YAML loader.

#include <memory>
#include <stdexcept>
#include <string>

#include "cooperrisk/core/config.hpp"
#include "cooperrisk/prediction/registry.hpp"

namespace cooperrisk::prediction {

template <class Config, class PredictorType>
class PredictorRegistration {
 public:
  explicit PredictorRegistration(const char* name) {
    register_predictor(name, {&make, &reference_yaml});
  }

 private:
  static std::unique_ptr<Predictor> make(const config::Node& settings) {
    Config config;
    config::load_into(config, settings);
    if (auto problem = validate(config)) throw std::invalid_argument(*problem);
    return std::make_unique<PredictorType>(std::move(config));
  }
  static std::string reference_yaml() { return config::to_yaml(Config{}); }
};

}  // namespace cooperrisk::prediction
