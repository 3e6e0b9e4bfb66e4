#pragma once
// Writes a recording: a SQLite database in the layout of recording_schema_sql().
//
// Transactions: the writer keeps one transaction open and commits it
//  * when a v2x::Clock message with a new tick arrives (before writing it), so one
//    transaction holds one world tick: the clock, then everything received until the
//    next clock;
//  * when `commit_interval_ns` of wall time passed since the last commit (checked on
//    every write and by poll()), so a run without a clock still reaches the disk;
//  * on commit() and close().
// The journal is WAL with synchronous=NORMAL: a crash of the recording process (or a
// kill -9) loses only the open transaction; what was committed is read back
// by the next opener, which replays the WAL. close() checkpoints and switches the file
// back to a rollback journal, so a closed recording is one self-contained file.
//
// Threading: one thread at a time (the recorder calls it from its spinning thread).

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "cooperrisk/core/clock.hpp"
#include "cooperrisk/eval/recording.hpp"

namespace cooperrisk::eval {

struct RecordingWriterOptions {
  /// Longest wall time a received message may stay uncommitted [ns].
  std::int64_t commit_interval_ns = 250'000'000;
  /// Replace an existing file instead of failing.
  bool overwrite = false;
};

class RecordingWriter {
 public:
  /// Creates `path` with the schema and the run's metadata (committed before this
  /// returns). Fails naming the path when the file exists ("<path>: file exists", without `overwrite`), when
  /// it cannot be created, or on any SQLite error. `wall_clock` stamps the run's
  /// start and end and times the commit interval; it must outlive the writer.
  static Result<std::unique_ptr<RecordingWriter>> create(
      const std::string& path, const RunMetadata& metadata, const Clock& wall_clock,
      const RecordingWriterOptions& options = {});
  ~RecordingWriter();  ///< close()s
  RecordingWriter(const RecordingWriter&) = delete;
  RecordingWriter& operator=(const RecordingWriter&) = delete;

  /// Appends one message received on `topic`. False on a SQLite error (see error());
  /// the message is then lost but the recording stays usable.
  template <msg::Message T>
  bool write(std::string_view topic, const T& message, std::int64_t receive_time_ns,
             std::int64_t source_time_ns);
  /// Appends `m` (its id is ignored: the writer numbers messages itself).
  bool write(const RecordedMessage& m);

  /// Commits when the commit interval has passed; call it while idle. False on error.
  bool poll();
  /// Commits the open transaction now. False on error.
  bool commit();
  /// Commits, stores end_wall_time_ns, message_count and closed_cleanly=1 and
  /// closes the file. Idempotent. False on error.
  bool close();

  [[nodiscard]] std::uint64_t messages_written() const;
  [[nodiscard]] std::uint64_t commits() const;
  /// The last error, naming the path ("" when none).
  [[nodiscard]] const std::string& error() const;
  [[nodiscard]] const std::string& path() const;

  struct Impl;

 private:
  explicit RecordingWriter(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace cooperrisk::eval
