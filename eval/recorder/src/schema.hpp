#pragma once
// The recording layout, derived from the field table (msg/visit.hpp): one table per
// message type, a child table per list of structs, columns per scalar field with
// nested structs and fixed arrays flattened into `<field>_<sub>` columns, lists of
// numbers as little-endian BLOBs. Private to cooperrisk_recorder.

#include <array>
#include <bit>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "cooperrisk/msg/visit.hpp"

namespace cooperrisk::eval::detail {

static_assert(std::endian::native == std::endian::little,
              "BLOB columns are written in host order, which must be little-endian");

/// C++ name of every struct of the field table ("GroundTruthObject").
template <class T>
inline constexpr std::string_view struct_name = {};
#define COOPERRISK_STRUCT_NAME(Type, FIELDS) \
  template <>                                \
  inline constexpr std::string_view struct_name<msg::Type> = #Type;
COOPERRISK_FOR_EACH_STRUCT(COOPERRISK_STRUCT_NAME)
#undef COOPERRISK_STRUCT_NAME

/// "GroundTruthObject" -> "ground_truth_object".
std::string snake_case(std::string_view camel);

template <class T>
struct IsVector : std::false_type {};
template <class T, class A>
struct IsVector<std::vector<T, A>> : std::true_type {
  using element = T;
};
template <class T>
struct IsArray : std::false_type {};
template <class T, std::size_t N>
struct IsArray<std::array<T, N>> : std::true_type {
  using element = T;
  static constexpr std::size_t size = N;
};

/// A field stored in one column: numbers, enums, bools and strings.
template <class T>
concept Scalar = std::is_arithmetic_v<T> || std::is_enum_v<T> || std::same_as<T, std::string>;
/// A list stored as one BLOB of packed values.
template <class T>
concept NumberList = IsVector<T>::value && std::is_arithmetic_v<typename IsVector<T>::element> &&
    !std::same_as<typename IsVector<T>::element, bool>;
/// A list stored in a child table.
template <class T>
concept StructList = IsVector<T>::value && msg::Reflected<typename IsVector<T>::element>;

enum class ColumnType : std::uint8_t { kInteger, kReal, kText, kBlob };
[[nodiscard]] std::string_view sql_name(ColumnType type);

template <class T>
constexpr ColumnType column_type() {
  if constexpr (std::is_floating_point_v<T>)
    return ColumnType::kReal;
  else if constexpr (std::same_as<T, std::string>)
    return ColumnType::kText;
  else
    return ColumnType::kInteger;  // integers, enums, bool; uint64 bit-cast to int64
}

struct Column {
  std::string name;
  ColumnType type = ColumnType::kInteger;
};

/// One table. Message tables have parent -1; their `id` is the messages.id of the
/// row. Child tables have `parent_id` (the parent row's id) and `idx` (list index).
struct TableSchema {
  std::string name;
  std::string row_type;         ///< C++ struct of a row, e.g. "GroundTruthObject"
  int parent = -1;              ///< index into Schema::tables, -1 for a message table
  std::string parent_field;     ///< the list's column-style path in the parent row
  std::vector<Column> columns;  ///< field columns, in field-table order
  std::vector<int> children;    ///< child tables, in field-table order of their lists
};

struct Schema {
  std::vector<TableSchema> tables;
  std::array<int, msg::kMessageTypeCount> message_table{};  ///< by MessageType

  /// The layout of this build (built once from the field table).
  static const Schema& get();
};

/// Columns every message table has before its field columns.
inline constexpr std::array<std::string_view, 4> kMessageColumns = {
    "id", "topic", "receive_time_ns", "source_time_ns"};
/// Columns every child table has before its field columns.
inline constexpr std::array<std::string_view, 3> kChildColumns = {"id", "parent_id", "idx"};

// Builds the columns and child tables of a row of type T into table `t`.
template <class T>
void add_fields(Schema& s, int t, const std::string& prefix);

template <class T>
int add_table(Schema& s, int parent, const std::string& parent_field, std::string name) {
  for (const auto& other : s.tables) {
    if (other.name == name) {  // the element type is listed twice: qualify by the parent
      name = s.tables[static_cast<std::size_t>(parent)].name + "_" + parent_field;
      break;
    }
  }
  s.tables.push_back({std::move(name), std::string(struct_name<T>), parent, parent_field, {}, {}});
  const int t = static_cast<int>(s.tables.size()) - 1;
  add_fields<T>(s, t, "");
  return t;
}

template <class F>
void add_field(Schema& s, int t, const std::string& name) {
  if constexpr (Scalar<F>) {
    s.tables[static_cast<std::size_t>(t)].columns.push_back({name, column_type<F>()});
  } else if constexpr (msg::Reflected<F>) {
    add_fields<F>(s, t, name + "_");
  } else if constexpr (IsArray<F>::value) {
    for (std::size_t i = 0; i < IsArray<F>::size; ++i)
      add_field<typename IsArray<F>::element>(s, t, name + "_" + std::to_string(i));
  } else if constexpr (NumberList<F>) {
    s.tables[static_cast<std::size_t>(t)].columns.push_back({name, ColumnType::kBlob});
  } else if constexpr (StructList<F>) {
    using E = typename IsVector<F>::element;
    const int child = add_table<E>(s, t, name, snake_case(struct_name<E>));
    s.tables[static_cast<std::size_t>(t)].children.push_back(child);
  } else {
    static_assert(sizeof(F) == 0, "a field kind the recorder cannot store: extend schema.hpp");
  }
}

template <class T>
void add_fields(Schema& s, int t, const std::string& prefix) {
  T row{};
  msg::visit_fields(row, [&]<class F>(const char* name, F&) { add_field<F>(s, t, prefix + name); });
}

}  // namespace cooperrisk::eval::detail
