#pragma once
// Small RAII helpers over the SQLite C API. Private to cooperrisk_recorder.

#include <sqlite3.h>

#include <string>

namespace cooperrisk::eval::detail {

struct StmtDeleter {
  void operator()(sqlite3_stmt* s) const { sqlite3_finalize(s); }
};

/// Runs `sql` (one or more statements without results); "" on success, else the error.
inline std::string exec(sqlite3* db, const std::string& sql) {
  char* message = nullptr;
  if (sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &message) == SQLITE_OK) return {};
  std::string error = message != nullptr ? message : sqlite3_errmsg(db);
  sqlite3_free(message);
  return error;
}

/// Prepares `sql`; null on error (sqlite3_errmsg(db) says why).
inline sqlite3_stmt* prepare(sqlite3* db, const std::string& sql) {
  sqlite3_stmt* st = nullptr;
  if (sqlite3_prepare_v3(db, sql.c_str(), static_cast<int>(sql.size()), SQLITE_PREPARE_PERSISTENT,
                         &st, nullptr) != SQLITE_OK) {
    sqlite3_finalize(st);
    return nullptr;
  }
  return st;
}

inline std::string quoted(const std::string& name) { return "\"" + name + "\""; }

}  // namespace cooperrisk::eval::detail
