#include "cooperrisk/bus/dds_config.hpp"

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string_view>

namespace cooperrisk::bus {

DdsSecurityConfig checked_security_files(const DdsSecurityConfig& security) {
  DdsSecurityConfig files = security;
  const auto check = [](std::string_view key, std::string& path, std::string_view) {
    if (path.empty()) {
      throw std::runtime_error("DDS security: dds.security." + std::string(key) +
                               " is empty, but other security files are set (all six are "
                               "needed; deploy/security/make_pki.sh writes them)");
    }
    std::error_code error;
    const std::filesystem::path file = std::filesystem::absolute(path, error);
    if (error || !std::ifstream(file).good()) {
      throw std::runtime_error("DDS security: dds.security." + std::string(key) + " '" + path +
                               "' cannot be read");
    }
    path = file.string();
  };
  files.visit_config(check);
  return files;
}

}  // namespace cooperrisk::bus
