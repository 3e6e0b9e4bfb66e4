#pragma once
// Binding a row of any field-table struct to an INSERT and reading it back from a
// SELECT, in the column order of schema.hpp. Two passes per row: the columns of the
// row itself, then its lists of structs, each into its child table with the row's id
// as parent_id. Private to cooperrisk_recorder.

#include <sqlite3.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "schema.hpp"

namespace cooperrisk::eval::detail {

/// Binds the field columns of one row, starting at parameter `next`.
class RowBinder {
 public:
  RowBinder(sqlite3_stmt* stmt, int first_parameter) : stmt_(stmt), next_(first_parameter) {}

  template <class F>
  void operator()(const char*, const F& field) {
    bind(field);
  }

  template <class F>
  void bind(const F& f) {
    if constexpr (std::same_as<F, std::string>) {
      sqlite3_bind_text64(stmt_, next_++, f.data(), f.size(), SQLITE_STATIC, SQLITE_UTF8);
    } else if constexpr (std::is_floating_point_v<F>) {
      sqlite3_bind_double(stmt_, next_++, static_cast<double>(f));
    } else if constexpr (std::is_enum_v<F>) {
      sqlite3_bind_int64(stmt_, next_++,
                         static_cast<std::int64_t>(static_cast<std::underlying_type_t<F>>(f)));
    } else if constexpr (std::is_arithmetic_v<F>) {
      // uint64 values above INT64_MAX wrap to negative numbers (two's complement).
      sqlite3_bind_int64(stmt_, next_++, static_cast<std::int64_t>(f));
    } else if constexpr (msg::Reflected<F>) {
      msg::visit_fields(f, *this);
    } else if constexpr (IsArray<F>::value) {
      for (const auto& e : f) bind(e);
    } else if constexpr (NumberList<F>) {
      const auto bytes = static_cast<sqlite3_uint64>(f.size() * sizeof(f[0]));
      if (f.empty()) {
        sqlite3_bind_zeroblob(stmt_, next_++, 0);  // a null pointer would bind NULL
      } else {
        sqlite3_bind_blob64(stmt_, next_++, f.data(), bytes, SQLITE_STATIC);
      }
    }  // StructList: written by insert_children
  }

 private:
  sqlite3_stmt* stmt_;
  int next_;
};

/// Reads the field columns of one row. `columns[k]` is the result column of the k-th
/// field column of the table's schema, or -1 when the recording lacks it (the field
/// keeps its default).
class RowReader {
 public:
  RowReader(sqlite3_stmt* stmt, const std::vector<int>& columns) : stmt_(stmt), columns_(columns) {}

  template <class F>
  void operator()(const char*, F& field) {
    read(field);
  }

  /// False when a BLOB's size is no multiple of its element size.
  [[nodiscard]] bool ok() const { return ok_; }

  template <class F>
  void read(F& f) {
    if constexpr (Scalar<F> || NumberList<F>) {
      const int col = columns_[k_++];
      if (col < 0 || sqlite3_column_type(stmt_, col) == SQLITE_NULL) return;
      if constexpr (std::same_as<F, std::string>) {
        const auto* text = sqlite3_column_text(stmt_, col);
        f.assign(reinterpret_cast<const char*>(text),
                 static_cast<std::size_t>(sqlite3_column_bytes(stmt_, col)));
      } else if constexpr (std::is_floating_point_v<F>) {
        f = static_cast<F>(sqlite3_column_double(stmt_, col));
      } else if constexpr (std::is_enum_v<F>) {
        f = static_cast<F>(
            static_cast<std::underlying_type_t<F>>(sqlite3_column_int64(stmt_, col)));
      } else if constexpr (std::same_as<F, bool>) {
        f = sqlite3_column_int64(stmt_, col) != 0;
      } else if constexpr (std::is_arithmetic_v<F>) {
        f = static_cast<F>(sqlite3_column_int64(stmt_, col));
      } else {
        const void* blob = sqlite3_column_blob(stmt_, col);
        const auto bytes = static_cast<std::size_t>(sqlite3_column_bytes(stmt_, col));
        if (bytes % sizeof(f[0]) != 0) {
          ok_ = false;
          return;
        }
        f.resize(bytes / sizeof(f[0]));
        if (bytes > 0) std::memcpy(f.data(), blob, bytes);
      }
    } else if constexpr (msg::Reflected<F>) {
      msg::visit_fields(f, *this);
    } else if constexpr (IsArray<F>::value) {
      for (auto& e : f) read(e);
    }  // StructList: read by read_children
  }

 private:
  sqlite3_stmt* stmt_;
  const std::vector<int>& columns_;
  std::size_t k_ = 0;
  bool ok_ = true;
};

/// Prepared INSERTs of every table, by table index; the writer owns them.
struct InsertContext {
  const Schema& schema;
  sqlite3* db = nullptr;
  std::vector<sqlite3_stmt*> insert;  ///< children: (parent_id, idx, fields...)
};

template <class T>
bool insert_children(InsertContext& c, int table, const T& row, std::int64_t row_id);

template <class T>
bool insert_child_row(InsertContext& c, int table, const T& row, std::int64_t parent_id,
                      std::int64_t index) {
  sqlite3_stmt* st = c.insert[static_cast<std::size_t>(table)];
  sqlite3_reset(st);
  sqlite3_bind_int64(st, 1, parent_id);
  sqlite3_bind_int64(st, 2, index);
  RowBinder binder(st, 3);
  msg::visit_fields(row, binder);
  if (sqlite3_step(st) != SQLITE_DONE) return false;
  return insert_children(c, table, row, sqlite3_last_insert_rowid(c.db));
}

// Finds the lists of structs of a row in field-table order (the order of
// TableSchema::children) and writes their elements.
class ChildInserter {
 public:
  ChildInserter(InsertContext& c, int table, std::int64_t row_id)
      : c_(c), table_(table), row_id_(row_id) {}
  template <class F>
  void operator()(const char*, const F& field) {
    visit(field);
  }
  template <class F>
  void visit(const F& f) {
    if (!ok_) return;
    if constexpr (msg::Reflected<F>) {
      msg::visit_fields(f, *this);
    } else if constexpr (IsArray<F>::value) {
      for (const auto& e : f) visit(e);
    } else if constexpr (StructList<F>) {
      const int child = c_.schema.tables[static_cast<std::size_t>(table_)].children[next_++];
      for (std::size_t i = 0; i < f.size() && ok_; ++i)
        ok_ = insert_child_row(c_, child, f[i], row_id_, static_cast<std::int64_t>(i));
    }
  }
  [[nodiscard]] bool ok() const { return ok_; }

 private:
  InsertContext& c_;
  int table_;
  std::int64_t row_id_;
  std::size_t next_ = 0;
  bool ok_ = true;
};

template <class T>
bool insert_children(InsertContext& c, int table, const T& row, std::int64_t row_id) {
  if (c.schema.tables[static_cast<std::size_t>(table)].children.empty()) return true;
  ChildInserter inserter(c, table, row_id);
  msg::visit_fields(row, inserter);
  return inserter.ok();
}

/// Prepared SELECTs of every table present in the recording, by table index:
/// message tables `SELECT fields... WHERE id = ?`, child tables
/// `SELECT id, fields... WHERE parent_id = ? ORDER BY idx`; null when absent.
struct SelectContext {
  const Schema& schema;
  std::vector<sqlite3_stmt*> select;
  std::vector<std::vector<int>> columns;  ///< per table, see RowReader
  std::string error;                      ///< set on the first failure
};

template <class T>
bool read_children(SelectContext& c, int table, T& row, std::int64_t row_id);

class ChildReader {
 public:
  ChildReader(SelectContext& c, int table, std::int64_t row_id)
      : c_(c), table_(table), row_id_(row_id) {}
  template <class F>
  void operator()(const char*, F& field) {
    visit(field);
  }
  template <class F>
  void visit(F& f) {
    if (!ok_) return;
    if constexpr (msg::Reflected<F>) {
      msg::visit_fields(f, *this);
    } else if constexpr (IsArray<F>::value) {
      for (auto& e : f) visit(e);
    } else if constexpr (StructList<F>) {
      const int child = c_.schema.tables[static_cast<std::size_t>(table_)].children[next_++];
      ok_ = read_list(child, f);
    }
  }
  [[nodiscard]] bool ok() const { return ok_; }

 private:
  template <class E>
  bool read_list(int child, std::vector<E>& list) {
    sqlite3_stmt* st = c_.select[static_cast<std::size_t>(child)];
    if (st == nullptr) return true;  // a recording without this list's table
    sqlite3_reset(st);
    sqlite3_bind_int64(st, 1, row_id_);
    std::vector<std::int64_t> ids;
    int rc = 0;
    while ((rc = sqlite3_step(st)) == SQLITE_ROW) {
      ids.push_back(sqlite3_column_int64(st, 0));
      RowReader reader(st, c_.columns[static_cast<std::size_t>(child)]);
      msg::visit_fields(list.emplace_back(), reader);
      if (!reader.ok()) {
        c_.error = "table " + c_.schema.tables[static_cast<std::size_t>(child)].name +
                   ": a BLOB column's size is no multiple of its element size";
        return false;
      }
    }
    sqlite3_reset(st);  // the grandchildren below may use other statements only
    if (rc != SQLITE_DONE) {
      c_.error = sqlite3_errmsg(sqlite3_db_handle(st));
      return false;
    }
    for (std::size_t i = 0; i < list.size(); ++i) {
      if (!read_children(c_, child, list[i], ids[i])) return false;
    }
    return true;
  }

  SelectContext& c_;
  int table_;
  std::int64_t row_id_;
  std::size_t next_ = 0;
  bool ok_ = true;
};

template <class T>
bool read_children(SelectContext& c, int table, T& row, std::int64_t row_id) {
  if (c.schema.tables[static_cast<std::size_t>(table)].children.empty()) return true;
  ChildReader reader(c, table, row_id);
  msg::visit_fields(row, reader);
  return reader.ok();
}

}  // namespace cooperrisk::eval::detail
