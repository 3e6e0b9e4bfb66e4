#pragma once
// Reads a recording written by RecordingWriter: its metadata and its messages in the
// order they were received.
//
// open() fails with one message naming the file for: a file that does not exist or
// cannot be read, a file that is not a SQLite database ("<path>: not a SQLite
// database"), a SQLite database without our metadata ("<path>: not a CooperRisk
// recording (no run_metadata table)"), a newer schema version, or a damaged one.
// A recording that was not closed (the recorder crashed) opens normally and holds every
// transaction committed before the crash; metadata().contains("closed_cleanly") is
// false for it. Columns a recording lacks (made before a field was added) read as the
// field's default and are listed in warnings().
//
// Threading: one thread at a time.

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "cooperrisk/eval/recording.hpp"

namespace cooperrisk::eval {

class RecordingReader {
 public:
  [[nodiscard]] static Result<std::unique_ptr<RecordingReader>> open(const std::string& path);
  ~RecordingReader();
  RecordingReader(const RecordingReader&) = delete;
  RecordingReader& operator=(const RecordingReader&) = delete;

  /// Every key-value pair of run_metadata.
  [[nodiscard]] const std::map<std::string, std::string>& metadata() const;
  [[nodiscard]] int schema_version() const;
  [[nodiscard]] const std::vector<std::string>& warnings() const;

  /// Number of messages per topic with their type, ordered by topic.
  [[nodiscard]] Result<std::vector<std::pair<RecordedTopic, std::uint64_t>>> topics();

  /// Calls `f` for every message in receive order (ties in recording order) until it
  /// returns false. Returns the number of messages delivered, or an error naming the
  /// file and table (a damaged recording, e.g. "database disk image is malformed").
  Result<std::uint64_t> for_each(const std::function<bool(const RecordedMessage&)>& f);
  /// All messages, in receive order.
  Result<std::vector<RecordedMessage>> read_all();

  struct Impl;

 private:
  explicit RecordingReader(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace cooperrisk::eval
