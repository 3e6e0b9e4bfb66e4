#include "text_file.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

namespace cooperrisk::io::detail {

ReadResult<std::string> read_text_file(const std::string& path, const std::string& display_name) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    return {std::nullopt,
            display_name + ": cannot open file '" + path + "' (missing or not a regular file)"};
  }
  std::ifstream in(path, std::ios::binary);
  std::ostringstream content;
  if (in.is_open()) content << in.rdbuf();
  if (!in.is_open() || in.bad()) {
    return {std::nullopt, display_name + ": cannot read file '" + path + "'"};
  }
  return {std::move(content).str(), {}};
}

}  // namespace cooperrisk::io::detail
