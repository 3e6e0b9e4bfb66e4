#include "cooperrisk/prediction/registry.hpp"

#include <map>
#include <stdexcept>

namespace cooperrisk::prediction {
namespace {

// A function-local static: registrations in other translation units run during static
// initialisation in unspecified order, and this is constructed on first use.
std::map<std::string, PredictorEntry, std::less<>>& entries() {
  static std::map<std::string, PredictorEntry, std::less<>> table;
  return table;
}

const PredictorEntry& entry(std::string_view name) {
  const auto it = entries().find(name);
  if (it != entries().end()) return it->second;
  std::string known;
  for (const auto& [n, e] : entries()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown predictor \"" + std::string(name) + "\" (known: " + known +
                              ")");
}

}  // namespace

std::vector<std::string> predictor_names() {
  std::vector<std::string> names;
  for (const auto& [name, e] : entries()) names.push_back(name);
  return names;
}

std::unique_ptr<Predictor> make_predictor(std::string_view name, const config::Node& settings) {
  return entry(name).make(settings);
}

std::unique_ptr<Predictor> make_predictor_from_file(std::string_view name,
                                                    const std::string& settings_file,
                                                    std::string_view source_without_file) {
  const config::Node settings = settings_file.empty() ? config::parse_string("", "<defaults>")
                                                      : config::parse_file(settings_file);
  try {
    return make_predictor(name, settings);
  } catch (const std::invalid_argument& e) {
    const std::string source =
        settings_file.empty() ? std::string(source_without_file) : settings_file;
    throw std::invalid_argument(source + ": " + e.what());
  }
}

std::string default_settings_yaml(std::string_view name) {
  return entry(name).default_settings_yaml();
}

void register_predictor(std::string name, PredictorEntry entry) {
  if (!entries().emplace(name, std::move(entry)).second) {
    throw std::logic_error("predictor \"" + name + "\" registered twice");
  }
}

}  // namespace cooperrisk::prediction
