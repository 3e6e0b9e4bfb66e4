#include "cooperrisk/eval/recording_writer.hpp"

#include <sqlite3.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <system_error>

#include "row_codec.hpp"
#include "sqlite_util.hpp"

namespace cooperrisk::eval {

using detail::exec;
using detail::prepare;
using detail::quoted;

struct RecordingWriter::Impl {
  std::string path;
  const Clock* clock = nullptr;
  RecordingWriterOptions options;
  sqlite3* db = nullptr;
  const detail::Schema& schema = detail::Schema::get();
  detail::InsertContext ctx{detail::Schema::get(), nullptr, {}};
  sqlite3_stmt* insert_message = nullptr;
  sqlite3_stmt* set_metadata = nullptr;
  bool in_transaction = false;
  std::int64_t last_commit_ns = 0;
  std::int64_t next_id = 1;
  std::uint64_t written = 0;
  std::uint64_t commits = 0;
  bool have_tick = false;
  std::uint64_t last_tick = 0;
  std::string error;

  ~Impl() { release(); }

  void release() {
    for (auto* st : ctx.insert) sqlite3_finalize(st);
    ctx.insert.clear();
    sqlite3_finalize(insert_message);
    sqlite3_finalize(set_metadata);
    insert_message = set_metadata = nullptr;
    if (db != nullptr) sqlite3_close_v2(db);
    db = nullptr;
  }

  bool fail(const std::string& what) {
    error = path + ": " + what + (db != nullptr ? std::string(": ") + sqlite3_errmsg(db) : "");
    return false;
  }

  bool begin() {
    if (in_transaction) return true;
    if (auto e = exec(db, "BEGIN"); !e.empty()) return fail("BEGIN failed");
    in_transaction = true;
    return true;
  }

  bool commit() {
    if (!in_transaction) {
      last_commit_ns = clock->now_ns();
      return true;
    }
    if (auto e = exec(db, "COMMIT"); !e.empty()) return fail("COMMIT failed");
    in_transaction = false;
    ++commits;
    last_commit_ns = clock->now_ns();
    return true;
  }

  bool put_metadata(const std::string& key, const std::string& value) {
    sqlite3_reset(set_metadata);
    sqlite3_bind_text(set_metadata, 1, key.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(set_metadata, 2, value.c_str(), -1, SQLITE_TRANSIENT);
    if (sqlite3_step(set_metadata) != SQLITE_DONE) return fail("writing run_metadata." + key);
    return true;
  }

  bool prepare_inserts() {
    insert_message = prepare(db,
                             "INSERT INTO messages (id, topic, type, receive_time_ns, "
                             "source_time_ns) VALUES (?, ?, ?, ?, ?)");
    set_metadata = prepare(db, "INSERT OR REPLACE INTO run_metadata (key, value) VALUES (?, ?)");
    if (insert_message == nullptr || set_metadata == nullptr) return fail("preparing statements");
    ctx.db = db;
    for (const auto& t : schema.tables) {
      std::string columns =
          t.parent < 0 ? "id, topic, receive_time_ns, source_time_ns" : "parent_id, idx";
      std::string values = t.parent < 0 ? "?, ?, ?, ?" : "?, ?";
      for (const auto& c : t.columns) {
        columns += ", " + quoted(c.name);
        values += ", ?";
      }
      auto* st = prepare(
          db, "INSERT INTO " + quoted(t.name) + " (" + columns + ") VALUES (" + values + ")");
      if (st == nullptr) return fail("preparing the insert into " + t.name);
      ctx.insert.push_back(st);
    }
    return true;
  }

  template <class T>
  bool write(std::string_view topic, const T& message, std::int64_t receive_ns,
             std::int64_t source_ns) {
    if (db == nullptr) {
      error = path + ": write after close";
      return false;
    }
    if constexpr (std::same_as<T, msg::Clock>) {
      // A new tick starts a new transaction: everything of the previous tick is in.
      if (have_tick && message.tick != last_tick && !commit()) return false;
      have_tick = true;
      last_tick = message.tick;
    }
    if (clock->now_ns() - last_commit_ns >= options.commit_interval_ns && !commit()) return false;
    if (!begin()) return false;
    // One savepoint per message: a failure inside a message (e.g. disk full in a
    // child table) does not leave half of it in the tick's transaction.
    if (auto e = exec(db, "SAVEPOINT message"); !e.empty()) return fail("SAVEPOINT failed");
    const bool ok = insert_row(topic, message, receive_ns, source_ns);
    exec(db, ok ? "RELEASE message" : "ROLLBACK TO message; RELEASE message");
    if (!ok) return false;
    ++next_id;
    ++written;
    return true;
  }

  template <class T>
  bool insert_row(std::string_view topic, const T& message, std::int64_t receive_ns,
                  std::int64_t source_ns) {
    const std::string_view wire = msg::MessageTraits<T>::wire_name;
    sqlite3_reset(insert_message);
    sqlite3_bind_int64(insert_message, 1, next_id);
    sqlite3_bind_text64(insert_message, 2, topic.data(), topic.size(), SQLITE_STATIC, SQLITE_UTF8);
    sqlite3_bind_text64(insert_message, 3, wire.data(), wire.size(), SQLITE_STATIC, SQLITE_UTF8);
    sqlite3_bind_int64(insert_message, 4, receive_ns);
    sqlite3_bind_int64(insert_message, 5, source_ns);
    if (sqlite3_step(insert_message) != SQLITE_DONE) return fail("inserting into messages");
    const int table = schema.message_table[static_cast<std::size_t>(msg::MessageTraits<T>::type)];
    sqlite3_stmt* st = ctx.insert[static_cast<std::size_t>(table)];
    sqlite3_reset(st);
    sqlite3_bind_int64(st, 1, next_id);
    sqlite3_bind_text64(st, 2, topic.data(), topic.size(), SQLITE_STATIC, SQLITE_UTF8);
    sqlite3_bind_int64(st, 3, receive_ns);
    sqlite3_bind_int64(st, 4, source_ns);
    detail::RowBinder binder(st, 5);
    msg::visit_fields(message, binder);
    const std::string& name = schema.tables[static_cast<std::size_t>(table)].name;
    if (sqlite3_step(st) != SQLITE_DONE) return fail("inserting into " + name);
    if (!detail::insert_children(ctx, table, message, next_id))
      return fail("inserting the lists of a " + name + " row");
    return true;
  }
};

namespace {

std::string utc_iso8601(std::int64_t ns) {
  const std::time_t s = static_cast<std::time_t>(ns / 1'000'000'000);
  std::tm tm{};
  gmtime_r(&s, &tm);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900,
                tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec,
                static_cast<int>((ns / 1'000'000) % 1000));
  return buf;
}

}  // namespace

Result<std::unique_ptr<RecordingWriter>> RecordingWriter::create(
    const std::string& path, const RunMetadata& metadata, const Clock& wall_clock,
    const RecordingWriterOptions& options) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec)) {
    if (!options.overwrite)
      return RecordingError{path + ": file exists"};
    for (const char* suffix : {"", "-wal", "-shm", "-journal"}) {
      std::filesystem::remove(path + suffix, ec);
      if (ec) return RecordingError{path + suffix + ": cannot remove: " + ec.message()};
    }
  }
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->clock = &wall_clock;
  impl->options = options;
  const int rc =
      sqlite3_open_v2(path.c_str(), &impl->db,
                      SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX, nullptr);
  if (rc != SQLITE_OK) {
    impl->fail("cannot create");
    return RecordingError{impl->error};
  }
  // WAL: a commit is one append to the -wal file, and a crash never leaves a hot
  // rollback journal that only a writable opener could roll back.
  if (auto e = exec(impl->db, "PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL;"); !e.empty()) {
    impl->fail("cannot set the journal mode");
    return RecordingError{impl->error};
  }
  if (auto e = exec(impl->db, "BEGIN; " + recording_schema_sql()); !e.empty()) {
    impl->error = path + ": cannot create the schema: " + e;
    return RecordingError{impl->error};
  }
  impl->in_transaction = true;
  if (!impl->prepare_inserts()) return RecordingError{impl->error};
  const std::int64_t start = wall_clock.now_ns();
  bool ok = impl->put_metadata("schema_version", std::to_string(kRecordingSchemaVersion)) &&
            impl->put_metadata("tool_version", metadata.tool_version) &&
            impl->put_metadata("bus_kind", metadata.bus_kind) &&
            impl->put_metadata("scenario", metadata.scenario) &&
            impl->put_metadata("command_line", metadata.command_line) &&
            impl->put_metadata("start_wall_time_ns", std::to_string(start)) &&
            impl->put_metadata("start_wall_time_utc", utc_iso8601(start));
  for (const auto& [key, value] : metadata.extra) ok = ok && impl->put_metadata(key, value);
  if (!ok || !impl->commit()) return RecordingError{impl->error};
  return std::unique_ptr<RecordingWriter>(new RecordingWriter(std::move(impl)));
}

RecordingWriter::RecordingWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

RecordingWriter::~RecordingWriter() { close(); }

template <msg::Message T>
bool RecordingWriter::write(std::string_view topic, const T& message, std::int64_t receive_time_ns,
                            std::int64_t source_time_ns) {
  return impl_->write(topic, message, receive_time_ns, source_time_ns);
}

bool RecordingWriter::write(const RecordedMessage& m) {
  return std::visit(
      [&](const auto& message) {
        return impl_->write(m.topic, message, m.receive_time_ns, m.source_time_ns);
      },
      m.message);
}

bool RecordingWriter::poll() {
  if (impl_->db == nullptr || !impl_->in_transaction) return true;
  if (impl_->clock->now_ns() - impl_->last_commit_ns < impl_->options.commit_interval_ns)
    return true;
  return impl_->commit();
}

bool RecordingWriter::commit() { return impl_->db == nullptr || impl_->commit(); }

bool RecordingWriter::close() {
  Impl& w = *impl_;
  if (w.db == nullptr) return w.error.empty();
  const bool ok = w.begin() &&
                  w.put_metadata("end_wall_time_ns", std::to_string(w.clock->now_ns())) &&
                  w.put_metadata("message_count", std::to_string(w.written)) &&
                  w.put_metadata("closed_cleanly", "1") && w.commit();
  // Back to a rollback journal: the closed file is complete without -wal and -shm.
  const bool single_file = ok && exec(w.db, "PRAGMA journal_mode=DELETE").empty();
  if (ok && !single_file) w.fail("cannot leave WAL mode");
  w.release();
  return ok && single_file;
}

std::uint64_t RecordingWriter::messages_written() const { return impl_->written; }
std::uint64_t RecordingWriter::commits() const { return impl_->commits; }
const std::string& RecordingWriter::error() const { return impl_->error; }
const std::string& RecordingWriter::path() const { return impl_->path; }

#define COOPERRISK_INSTANTIATE_WRITE(Type)                                            \
  template bool RecordingWriter::write<msg::Type>(std::string_view, const msg::Type&, \
                                                  std::int64_t, std::int64_t);
COOPERRISK_INSTANTIATE_WRITE(AgentInfo)
COOPERRISK_INSTANTIATE_WRITE(DetectionFrame)
COOPERRISK_INSTANTIATE_WRITE(FusedObjects)
COOPERRISK_INSTANTIATE_WRITE(PredictionSet)
COOPERRISK_INSTANTIATE_WRITE(RiskMap)
COOPERRISK_INSTANTIATE_WRITE(Plan)
COOPERRISK_INSTANTIATE_WRITE(Status)
COOPERRISK_INSTANTIATE_WRITE(Clock)
COOPERRISK_INSTANTIATE_WRITE(GroundTruth)
#undef COOPERRISK_INSTANTIATE_WRITE
static_assert(msg::kMessageTypeCount == 9, "instantiate write<T> for the new message type");

}  // namespace cooperrisk::eval
