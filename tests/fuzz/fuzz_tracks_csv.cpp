// libFuzzer: the tracks CSV reader (common/io) and the grouping of its rows.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "cooperrisk/io/tracks_csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto tracks = cooperrisk::io::read_tracks_csv_string(text, "fuzz.csv");
  if (tracks.ok()) (void)cooperrisk::io::group_tracks(tracks.value->rows);
  return 0;
}
