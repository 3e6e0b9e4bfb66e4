#include "schema.hpp"

#include <cctype>

#include "cooperrisk/eval/recording.hpp"

namespace cooperrisk::eval {
namespace detail {

std::string snake_case(std::string_view camel) {
  std::string out;
  for (std::size_t i = 0; i < camel.size(); ++i) {
    const char c = camel[i];
    const bool upper = std::isupper(static_cast<unsigned char>(c)) != 0;
    // A new word starts at an upper-case letter after a lower-case letter or digit,
    // or before a lower-case letter inside a run of capitals ("SE3Pose" -> se3_pose).
    if (upper && i > 0) {
      const bool after_lower = std::islower(static_cast<unsigned char>(camel[i - 1])) != 0 ||
                               std::isdigit(static_cast<unsigned char>(camel[i - 1])) != 0;
      const bool before_lower = i + 1 < camel.size() &&
                                std::islower(static_cast<unsigned char>(camel[i + 1])) != 0 &&
                                std::isupper(static_cast<unsigned char>(camel[i - 1])) != 0;
      if (after_lower || before_lower) out += '_';
    }
    out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return out;
}

std::string_view sql_name(ColumnType type) {
  switch (type) {
    case ColumnType::kInteger:
      return "INTEGER";
    case ColumnType::kReal:
      return "REAL";
    case ColumnType::kText:
      return "TEXT";
    case ColumnType::kBlob:
      return "BLOB";
  }
  return "BLOB";
}

const Schema& Schema::get() {
  static const Schema schema = [] {
    Schema s;
    msg::for_each_message_type([&s]<class T>() {
      s.tables.push_back({snake_case(struct_name<T>), std::string(struct_name<T>), -1, "", {}, {}});
      const int t = static_cast<int>(s.tables.size()) - 1;
      s.message_table[static_cast<std::size_t>(msg::MessageTraits<T>::type)] = t;
      add_fields<T>(s, t, "");
    });
    // Names the layout itself uses must not collide with a field's column.
    for (const auto& table : s.tables) {
      for (const auto& column : table.columns) {
        const auto& reserved =
            table.parent < 0
                ? std::vector<std::string_view>(kMessageColumns.begin(), kMessageColumns.end())
                : std::vector<std::string_view>(kChildColumns.begin(), kChildColumns.end());
        for (const auto r : reserved) {
          if (column.name == r)
            throw std::logic_error("recorder schema: field column " + table.name + "." +
                                   column.name + " collides with a layout column");
        }
      }
    }
    return s;
  }();
  return schema;
}

}  // namespace detail

namespace {
std::string quoted(std::string_view name) { return "\"" + std::string(name) + "\""; }
}  // namespace

std::string recording_schema_sql() {
  const auto& schema = detail::Schema::get();
  std::string sql =
      "CREATE TABLE run_metadata (key TEXT PRIMARY KEY, value TEXT NOT NULL);\n"
      "CREATE TABLE messages (id INTEGER PRIMARY KEY, topic TEXT NOT NULL, type TEXT NOT NULL,\n"
      "  receive_time_ns INTEGER NOT NULL, source_time_ns INTEGER NOT NULL);\n"
      "CREATE INDEX messages_by_time ON messages (receive_time_ns, id);\n";
  for (const auto& t : schema.tables) {
    sql += "CREATE TABLE " + quoted(t.name) + " (\n";
    if (t.parent < 0) {
      sql +=
          "  id INTEGER PRIMARY KEY REFERENCES messages (id),\n"
          "  topic TEXT NOT NULL,\n  receive_time_ns INTEGER NOT NULL,\n"
          "  source_time_ns INTEGER NOT NULL";
    } else {
      sql += "  id INTEGER PRIMARY KEY,\n  parent_id INTEGER NOT NULL REFERENCES " +
             quoted(schema.tables[static_cast<std::size_t>(t.parent)].name) +
             " (id),\n  idx INTEGER NOT NULL";
    }
    for (const auto& c : t.columns)
      sql += ",\n  " + quoted(c.name) + " " + std::string(detail::sql_name(c.type));
    sql += ");\n";
    if (t.parent >= 0) {
      sql += "CREATE INDEX " + quoted(t.name + "_by_parent") + " ON " + quoted(t.name) +
             " (parent_id, idx);\n";
    }
  }
  return sql;
}

std::vector<RecordedTopic> default_recorded_topics() {
  std::vector<RecordedTopic> topics;
  msg::for_each_message_type([&topics]<class T>() {
    topics.push_back(
        {std::string(msg::MessageTraits<T>::default_topic), msg::MessageTraits<T>::type});
  });
  topics.push_back({"v2x/ego_detections", msg::MessageType::kDetectionFrame});
  topics.push_back({"v2x/fused_detections", msg::MessageType::kDetectionFrame});
  return topics;
}

bool parse_message_type(std::string_view name, msg::MessageType& type) {
  bool found = false;
  msg::for_each_message_type([&]<class T>() {
    const auto wire = msg::MessageTraits<T>::wire_name;  // "v2x::Type"
    const auto bare = wire.substr(wire.rfind(':') + 1);
    if (!found && (name == wire || name == bare || name == detail::snake_case(bare))) {
      type = msg::MessageTraits<T>::type;
      found = true;
    }
  });
  return found;
}

}  // namespace cooperrisk::eval
