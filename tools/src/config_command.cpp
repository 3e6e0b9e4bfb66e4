// `cooperrisk config`: reference YAML generated from the config structs' defaults
// (so documentation cannot drift from the code) and a checker for config files.

#include <iostream>
#include <map>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "cooperrisk/bus/bus_factory.hpp"
#include "cooperrisk/core/config.hpp"
#include "cooperrisk/core/logging.hpp"
#include "cooperrisk/eval/run_config.hpp"
#include "cooperrisk/eval/sweep.hpp"

namespace cooperrisk::tools {
namespace {

struct Section {
  std::string (*defaults)();
  void (*check)(const std::string& path);
  std::string (*describe)();
};

template <class T>
Section section() {
  return {[] { return config::to_yaml(T{}); },
          [](const std::string& path) { (void)config::load_file<T>(path); },
          [] { return config::describe<T>(); }};
}

const std::map<std::string, Section>& sections() {
  static const std::map<std::string, Section> s = {
      {"bus", section<bus::BusConfig>()},
      {"dds", section<bus::DdsConfig>()},
      {"logging", section<logging::LogOptions>()},
      {"run", section<eval::RunConfig>()},
      {"sweep", section<eval::SweepConfig>()},
  };
  return s;
}

std::vector<std::string> section_names() {
  std::vector<std::string> names;
  for (const auto& [name, s] : sections()) names.push_back(name);
  return names;
}

}  // namespace

void add_config_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("config", "Reference configs and config checks");
  cmd->require_subcommand(1);
  auto which = std::make_shared<std::string>();
  auto markdown = std::make_shared<bool>(false);
  auto* defaults = cmd->add_subcommand("defaults", "Print the reference YAML of a config section");
  defaults->add_option("section", *which, "config section")->required()->check(CLI::IsMember(section_names()));
  defaults->add_flag("--markdown", *markdown, "a markdown table of the keys instead of YAML");
  defaults->callback([which, markdown] {
    const auto& s = sections().at(*which);
    std::cout << (*markdown ? s.describe() : s.defaults());
  });

  auto check_section = std::make_shared<std::string>();
  auto file = std::make_shared<std::string>();
  auto* check = cmd->add_subcommand("check", "Load a config file and report the first problem");
  check->add_option("section", *check_section, "config section")->required()->check(CLI::IsMember(section_names()));
  check->add_option("file", *file, "YAML file")->required();
  check->callback([check_section, file, &exit_code] {
    try {
      sections().at(*check_section).check(*file);
      std::cout << *file << ": ok\n";
    } catch (const config::ConfigError& e) {
      std::cerr << "cooperrisk: config error: " << e.what() << "\n";
      exit_code = 2;
    }
  });
}

}  // namespace cooperrisk::tools
