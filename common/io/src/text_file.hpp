// Internal: whole-file reading shared by the text readers (not installed, not public).
#pragma once
#include <string>

#include "cooperrisk/io/commonroad.hpp"

namespace cooperrisk::io::detail {

/// The bytes of file `path`. Errors are prefixed with `display_name` and name the path:
/// "<display_name>: cannot open file '<path>' (missing or not a regular file)".
[[nodiscard]] ReadResult<std::string> read_text_file(const std::string& path,
                                                     const std::string& display_name);

}  // namespace cooperrisk::io::detail
