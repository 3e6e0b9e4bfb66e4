#include "cooperrisk/eval/recording_reader.hpp"

#include <sqlite3.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <memory>
#include <optional>
#include <set>

#include "row_codec.hpp"
#include "sqlite_util.hpp"

namespace cooperrisk::eval {

using detail::prepare;
using detail::quoted;

struct RecordingReader::Impl {
  std::string path;
  sqlite3* db = nullptr;
  std::map<std::string, std::string> metadata;
  int schema_version = 0;
  std::vector<std::string> warnings;
  detail::SelectContext ctx{detail::Schema::get(), {}, {}, {}};
  std::map<std::string, msg::MessageType> wire_types;  // "v2x::RiskMap" -> kRiskMap

  ~Impl() {
    for (auto* st : ctx.select) sqlite3_finalize(st);
    if (db != nullptr) sqlite3_close_v2(db);
  }

  RecordingError error(const std::string& what) const { return RecordingError{path + ": " + what}; }
  RecordingError sqlite_error(const std::string& what) const {
    const int code = sqlite3_errcode(db);
    if (code == SQLITE_NOTADB) return error("not a SQLite database");
    if (code == SQLITE_CORRUPT)
      return error("damaged recording (" + what + "): " + sqlite3_errmsg(db));
    return error(what + ": " + sqlite3_errmsg(db));
  }

  // Columns of `table` in the file, or empty when the table does not exist.
  Result<std::set<std::string>> columns_of(const std::string& table) {
    std::unique_ptr<sqlite3_stmt, detail::StmtDeleter> st(
        prepare(db, "SELECT name FROM pragma_table_info(?)"));
    if (!st) return sqlite_error("reading the schema");
    sqlite3_bind_text(st.get(), 1, table.c_str(), -1, SQLITE_TRANSIENT);
    std::set<std::string> names;
    int rc = 0;
    while ((rc = sqlite3_step(st.get())) == SQLITE_ROW)
      names.insert(reinterpret_cast<const char*>(sqlite3_column_text(st.get(), 0)));
    if (rc != SQLITE_DONE) return sqlite_error("reading the schema");
    return names;
  }

  std::optional<RecordingError> load_metadata() {
    auto tables = columns_of("run_metadata");
    if (!tables) return RecordingError{tables.error()};
    if (tables->empty()) return error("not a CooperRisk recording (no run_metadata table)");
    std::unique_ptr<sqlite3_stmt, detail::StmtDeleter> st(
        prepare(db, "SELECT key, value FROM run_metadata"));
    if (!st) return sqlite_error("reading run_metadata");
    int rc = 0;
    while ((rc = sqlite3_step(st.get())) == SQLITE_ROW) {
      const auto* k = sqlite3_column_text(st.get(), 0);
      const auto* v = sqlite3_column_text(st.get(), 1);
      if (k != nullptr)
        metadata[reinterpret_cast<const char*>(k)] =
            v != nullptr ? reinterpret_cast<const char*>(v) : "";
    }
    if (rc != SQLITE_DONE) return sqlite_error("reading run_metadata");
    const auto version = metadata.find("schema_version");
    if (version == metadata.end())
      return error("not a CooperRisk recording (run_metadata has no schema_version)");
    try {
      schema_version = std::stoi(version->second);
    } catch (const std::exception&) {
      return error("run_metadata.schema_version '" + version->second + "' is not a number");
    }
    if (schema_version > kRecordingSchemaVersion) {
      return error("recording schema version " + std::to_string(schema_version) +
                   " is newer than this build reads (" + std::to_string(kRecordingSchemaVersion) +
                   "): use a newer cooperrisk");
    }
    if (schema_version < 1) return error("invalid schema version " + version->second);
    auto messages = columns_of("messages");
    if (!messages) return RecordingError{messages.error()};
    for (const char* c : {"id", "topic", "type", "receive_time_ns", "source_time_ns"}) {
      if (!messages->contains(c))
        return error(std::string("not a CooperRisk recording (no messages.") + c + " column)");
    }
    return std::nullopt;
  }

  // Prepares the SELECT of every table present; columns the file lacks are listed in
  // warnings and read as defaults.
  std::optional<RecordingError> prepare_selects() {
    const auto& schema = ctx.schema;
    for (const auto& t : schema.tables) {
      auto present = columns_of(t.name);
      if (!present) return RecordingError{present.error()};
      ctx.columns.emplace_back();
      if (present->empty()) {
        ctx.select.push_back(nullptr);
        continue;
      }
      const bool child = t.parent >= 0;
      std::string select = child ? "SELECT id" : "SELECT 0";
      int next = 1;
      for (const auto& c : t.columns) {
        if (present->contains(c.name)) {
          select += ", " + quoted(c.name);
          ctx.columns.back().push_back(next++);
        } else {
          ctx.columns.back().push_back(-1);
          warnings.push_back("table " + t.name + " has no column " + c.name +
                             " (recorded by an older build?): read as the default");
        }
      }
      select += " FROM " + quoted(t.name) +
                (child ? " WHERE parent_id = ? ORDER BY idx" : " WHERE id = ?");
      auto* st = prepare(db, select);
      if (st == nullptr) return sqlite_error("preparing the select of " + t.name);
      ctx.select.push_back(st);
    }
    msg::for_each_message_type([this]<class T>() {
      wire_types[std::string(msg::MessageTraits<T>::wire_name)] = msg::MessageTraits<T>::type;
    });
    return std::nullopt;
  }

  template <class T>
  bool read_message(std::int64_t id, T& out) {
    const int table =
        ctx.schema.message_table[static_cast<std::size_t>(msg::MessageTraits<T>::type)];
    sqlite3_stmt* st = ctx.select[static_cast<std::size_t>(table)];
    const std::string& name = ctx.schema.tables[static_cast<std::size_t>(table)].name;
    if (st == nullptr) {
      ctx.error = "messages lists id " + std::to_string(id) + " but there is no table " + name;
      return false;
    }
    sqlite3_reset(st);
    sqlite3_bind_int64(st, 1, id);
    const int rc = sqlite3_step(st);
    if (rc != SQLITE_ROW) {
      ctx.error = rc == SQLITE_DONE ? "messages lists id " + std::to_string(id) + " but table " +
                                          name + " has no such row"
                                    : std::string(sqlite3_errmsg(db));
      sqlite3_reset(st);
      return false;
    }
    detail::RowReader reader(st, ctx.columns[static_cast<std::size_t>(table)]);
    msg::visit_fields(out, reader);
    sqlite3_reset(st);
    if (!reader.ok()) {
      ctx.error = "table " + name + " row " + std::to_string(id) +
                  ": a BLOB column's size is no multiple of its element size";
      return false;
    }
    return detail::read_children(ctx, table, out, id);
  }

  bool read_any(std::int64_t id, msg::MessageType type, AnyMessage& out) {
    bool ok = false;
    msg::for_each_message_type([&]<class T>() {
      if (msg::MessageTraits<T>::type != type) return;
      T message{};
      ok = read_message(id, message);
      out = std::move(message);
    });
    return ok;
  }
};

namespace {

// True when the file starts with the SQLite header; an empty file is an empty
// database to SQLite, and becomes "no run_metadata table" below.
std::optional<std::string> check_header(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::string("cannot open: ") + std::strerror(errno);
  std::array<char, 16> header{};
  in.read(header.data(), header.size());
  const auto got = in.gcount();
  if (got == 0) return std::nullopt;
  if (got < 16 || std::memcmp(header.data(), "SQLite format 3", 16) != 0)
    return std::string("not a SQLite database");
  return std::nullopt;
}

}  // namespace

Result<std::unique_ptr<RecordingReader>> RecordingReader::open(const std::string& path) {
  if (auto problem = check_header(path)) return RecordingError{path + ": " + *problem};
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  // Read-write when allowed: the first opener after a crash replays the WAL into the
  // database. Nothing else is ever written.
  int rc = sqlite3_open_v2(path.c_str(), &impl->db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_NOMUTEX,
                           nullptr);
  if (rc != SQLITE_OK) {
    sqlite3_close_v2(impl->db);
    impl->db = nullptr;
    rc = sqlite3_open_v2(path.c_str(), &impl->db, SQLITE_OPEN_READONLY | SQLITE_OPEN_NOMUTEX,
                         nullptr);
  }
  if (rc != SQLITE_OK) return impl->sqlite_error("cannot open");
  sqlite3_extended_result_codes(impl->db, 0);
  if (auto e = impl->load_metadata()) return *e;
  if (auto e = impl->prepare_selects()) return *e;
  return std::unique_ptr<RecordingReader>(new RecordingReader(std::move(impl)));
}

RecordingReader::RecordingReader(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
RecordingReader::~RecordingReader() = default;

const std::map<std::string, std::string>& RecordingReader::metadata() const {
  return impl_->metadata;
}
int RecordingReader::schema_version() const { return impl_->schema_version; }
const std::vector<std::string>& RecordingReader::warnings() const { return impl_->warnings; }

Result<std::vector<std::pair<RecordedTopic, std::uint64_t>>> RecordingReader::topics() {
  std::unique_ptr<sqlite3_stmt, detail::StmtDeleter> st(prepare(
      impl_->db,
      "SELECT topic, type, count(*) FROM messages GROUP BY topic, type ORDER BY topic, type"));
  if (!st) return impl_->sqlite_error("counting messages");
  std::vector<std::pair<RecordedTopic, std::uint64_t>> out;
  int rc = 0;
  while ((rc = sqlite3_step(st.get())) == SQLITE_ROW) {
    const auto* topic = reinterpret_cast<const char*>(sqlite3_column_text(st.get(), 0));
    const auto* type = reinterpret_cast<const char*>(sqlite3_column_text(st.get(), 1));
    const auto it = impl_->wire_types.find(type != nullptr ? type : "");
    if (it == impl_->wire_types.end()) continue;  // a type this build does not know
    out.push_back({{topic != nullptr ? topic : "", it->second},
                   static_cast<std::uint64_t>(sqlite3_column_int64(st.get(), 2))});
  }
  if (rc != SQLITE_DONE) return impl_->sqlite_error("counting messages");
  return out;
}

Result<std::uint64_t> RecordingReader::for_each(
    const std::function<bool(const RecordedMessage&)>& f) {
  Impl& r = *impl_;
  std::unique_ptr<sqlite3_stmt, detail::StmtDeleter> st(
      prepare(r.db,
              "SELECT id, topic, type, receive_time_ns, source_time_ns FROM messages "
              "ORDER BY receive_time_ns, id"));
  if (!st) return r.sqlite_error("reading messages");
  std::uint64_t delivered = 0;
  std::set<std::string> unknown;
  int rc = 0;
  RecordedMessage m;
  while ((rc = sqlite3_step(st.get())) == SQLITE_ROW) {
    const auto* type = reinterpret_cast<const char*>(sqlite3_column_text(st.get(), 2));
    const auto it = r.wire_types.find(type != nullptr ? type : "");
    if (it == r.wire_types.end()) {
      if (unknown.insert(type != nullptr ? type : "").second)
        r.warnings.push_back(std::string("messages of unknown type '") + (type ? type : "") +
                             "' skipped");
      continue;
    }
    m.id = sqlite3_column_int64(st.get(), 0);
    const auto* topic = reinterpret_cast<const char*>(sqlite3_column_text(st.get(), 1));
    m.topic = topic != nullptr ? topic : "";
    m.receive_time_ns = sqlite3_column_int64(st.get(), 3);
    m.source_time_ns = sqlite3_column_int64(st.get(), 4);
    if (!r.read_any(m.id, it->second, m.message)) {
      if (sqlite3_errcode(r.db) == SQLITE_CORRUPT)
        return r.sqlite_error("reading message " + std::to_string(m.id));
      return r.error("message " + std::to_string(m.id) + ": " + r.ctx.error);
    }
    ++delivered;
    if (!f(m)) return delivered;
  }
  if (rc != SQLITE_DONE) return r.sqlite_error("reading messages");
  return delivered;
}

Result<std::vector<RecordedMessage>> RecordingReader::read_all() {
  std::vector<RecordedMessage> all;
  auto n = for_each([&all](const RecordedMessage& m) {
    all.push_back(m);
    return true;
  });
  if (!n) return RecordingError{n.error()};
  return all;
}

}  // namespace cooperrisk::eval
