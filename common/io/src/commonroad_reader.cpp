// CommonRoad XML parsing with tinyxml2. Every helper returns false after storing a
// message in Reader::error_, so the first problem found is the one reported.
#include <tinyxml2.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>

#include "cooperrisk/io/commonroad.hpp"

namespace cooperrisk::io {
namespace {

using tinyxml2::XMLElement;

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r\n");
  return s.substr(first, last - first + 1);
}

// A finite double, the whole (trimmed) text; NaN and infinities are rejected.
std::optional<double> parse_double(std::string_view text) {
  text = trim(text);
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || ec != std::errc{} || ptr != text.data() + text.size() || !std::isfinite(v)) {
    return std::nullopt;
  }
  return v;
}

template <typename Int>
std::optional<Int> parse_int(std::string_view text) {
  text = trim(text);
  Int v{};
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || ec != std::errc{} || ptr != text.data() + text.size()) return std::nullopt;
  return v;
}

class Reader {
 public:
  explicit Reader(std::string_view source) : source_(source) {}

  [[nodiscard]] const std::string& error() const { return error_; }

  bool read_root(const XMLElement& root, CommonRoadScenario& out) {
    if (std::string_view(root.Name()) != "commonRoad") {
      return fail("", "not a CommonRoad file (root element is <" + std::string(root.Name()) + ">)");
    }
    const char* bid = root.Attribute("benchmarkID");
    if (bid == nullptr) return fail("<commonRoad>", "missing attribute benchmarkID");
    out.benchmark_id = bid;
    const char* dt = root.Attribute("timeStepSize");
    if (dt == nullptr) return fail("<commonRoad>", "missing attribute timeStepSize");
    const auto dt_value = parse_double(dt);
    if (!dt_value || *dt_value <= 0.0) {
      return fail("<commonRoad>",
                  "attribute timeStepSize is not a positive number ('" + std::string(dt) + "')");
    }
    out.time_step_s = *dt_value;
    for (const XMLElement* e = root.FirstChildElement(); e != nullptr;
         e = e->NextSiblingElement()) {
      const std::string_view name = e->Name();
      if (name == "lanelet") {
        if (!read_lanelet(*e, out.lanelets.emplace_back())) return false;
      } else if (name == "dynamicObstacle") {
        if (!read_obstacle(*e, out.obstacles.emplace_back())) return false;
      }
    }
    return true;
  }

 private:
  bool fail(const std::string& where, const std::string& what) {
    error_ = std::string(source_) + ": " + (where.empty() ? "" : where + ": ") + what;
    return false;
  }

  // `<kind>` with the id attribute, or "<kind> at line N" if it has none.
  bool read_id(const XMLElement& e, const std::string& kind, CommonRoadId& id, std::string& where) {
    const char* text = e.Attribute("id");
    where = kind + " at line " + std::to_string(e.GetLineNum());
    if (text == nullptr) return fail(where, "missing attribute id");
    const auto v = parse_int<CommonRoadId>(text);
    if (!v) return fail(where, "attribute id is not an integer ('" + std::string(text) + "')");
    id = *v;
    where = kind + " " + std::to_string(id);
    return true;
  }

  // The number in child `name` of `parent`; `path` is how the child is named in messages.
  bool read_number(const XMLElement& parent, const char* name, const std::string& where,
                   const std::string& path, double& out) {
    const XMLElement* c = parent.FirstChildElement(name);
    if (c == nullptr) return fail(where, "missing <" + path + ">");
    const char* text = c->GetText();
    const auto v = parse_double(text == nullptr ? "" : text);
    if (!v) {
      return fail(where,
                  "<" + path + "> is not a number ('" + std::string(text ? text : "") + "')");
    }
    out = *v;
    return true;
  }

  // <name><exact>v</exact></name> or <name><intervalStart>a</..><intervalEnd>b</..></name>
  // (read as (a + b) / 2).
  bool read_value(const XMLElement& state, const char* name, const std::string& where,
                  double& out) {
    const XMLElement* e = state.FirstChildElement(name);
    const std::string n(name);
    if (e == nullptr) return fail(where, "missing <" + n + ">");
    if (e->FirstChildElement("exact") != nullptr) {
      return read_number(*e, "exact", where, n + ">/<exact", out);
    }
    if (e->FirstChildElement("intervalStart") == nullptr) {
      return fail(where, "<" + n + "> has neither <exact> nor <intervalStart>/<intervalEnd>");
    }
    double lo = 0.0;
    double hi = 0.0;
    if (!read_number(*e, "intervalStart", where, n + ">/<intervalStart", lo) ||
        !read_number(*e, "intervalEnd", where, n + ">/<intervalEnd", hi)) {
      return false;
    }
    out = 0.5 * (lo + hi);
    return true;
  }

  bool read_bound(const XMLElement& lanelet, const char* name, const std::string& where,
                  std::vector<map::Point2>& out) {
    const XMLElement* bound = lanelet.FirstChildElement(name);
    if (bound == nullptr) return fail(where, std::string("missing <") + name + ">");
    int index = 0;
    for (const XMLElement* p = bound->FirstChildElement("point"); p != nullptr;
         p = p->NextSiblingElement("point")) {
      ++index;
      const std::string pw = where + ": " + name + " point " + std::to_string(index);
      map::Point2 pt;
      if (!read_number(*p, "x", pw, "x", pt.x_m) || !read_number(*p, "y", pw, "y", pt.y_m)) {
        return false;
      }
      out.push_back(pt);
    }
    if (out.size() < 2) {
      return fail(where, std::string("<") + name + "> has " + std::to_string(out.size()) +
                             " point(s), expected at least 2");
    }
    return true;
  }

  bool read_refs(const XMLElement& lanelet, const char* name, const std::string& where,
                 std::vector<CommonRoadId>& out) {
    for (const XMLElement* r = lanelet.FirstChildElement(name); r != nullptr;
         r = r->NextSiblingElement(name)) {
      CommonRoadId id = 0;
      if (!read_ref(*r, name, where, id)) return false;
      out.push_back(id);
    }
    return true;
  }

  bool read_ref(const XMLElement& r, const char* name, const std::string& where,
                CommonRoadId& out) {
    const char* text = r.Attribute("ref");
    if (text == nullptr) return fail(where, std::string("<") + name + "> missing attribute ref");
    const auto v = parse_int<CommonRoadId>(text);
    if (!v) {
      return fail(where,
                  std::string("<") + name + "> attribute ref is not an integer ('" + text + "')");
    }
    out = *v;
    return true;
  }

  bool read_adjacent(const XMLElement& lanelet, const char* name, const std::string& where,
                     std::optional<AdjacentLanelet>& out) {
    const XMLElement* a = lanelet.FirstChildElement(name);
    if (a == nullptr) return true;
    AdjacentLanelet adj;
    if (!read_ref(*a, name, where, adj.id)) return false;
    const char* dir = a->Attribute("drivingDir");
    const std::string_view d = dir == nullptr ? "" : dir;
    if (d != "same" && d != "opposite") {
      return fail(where, std::string("<") + name + "> attribute drivingDir is '" + std::string(d) +
                             "', expected 'same' or 'opposite'");
    }
    adj.same_direction = d == "same";
    out = adj;
    return true;
  }

  bool read_lanelet(const XMLElement& e, CommonRoadLanelet& out) {
    std::string where;
    if (!read_id(e, "lanelet", out.id, where)) return false;
    if (!read_bound(e, "leftBound", where, out.left_bound) ||
        !read_bound(e, "rightBound", where, out.right_bound) ||
        !read_refs(e, "predecessor", where, out.predecessors) ||
        !read_refs(e, "successor", where, out.successors) ||
        !read_adjacent(e, "adjacentLeft", where, out.adjacent_left) ||
        !read_adjacent(e, "adjacentRight", where, out.adjacent_right)) {
      return false;
    }
    if (const XMLElement* t = e.FirstChildElement("laneletType"); t != nullptr && t->GetText()) {
      out.lanelet_type = std::string(trim(t->GetText()));
    }
    return true;
  }

  bool read_state(const XMLElement& s, const std::string& where, TrajectoryState& out) {
    const XMLElement* pos = s.FirstChildElement("position");
    const XMLElement* pt = pos == nullptr ? nullptr : pos->FirstChildElement("point");
    if (pt == nullptr) return fail(where, "missing <position>/<point>");
    if (!read_number(*pt, "x", where, "position>/<point>/<x", out.x_m) ||
        !read_number(*pt, "y", where, "position>/<point>/<y", out.y_m) ||
        !read_value(s, "orientation", where, out.orientation_rad) ||
        !read_value(s, "velocity", where, out.velocity_mps)) {
      return false;
    }
    double t = 0.0;
    if (!read_value(s, "time", where, t)) return false;
    if (t != std::floor(t) || std::abs(t) > 1e9) {
      return fail(where, "<time> is not an integer time step (" + std::to_string(t) + ")");
    }
    out.time_step = static_cast<int>(t);
    return true;
  }

  bool read_obstacle(const XMLElement& e, CommonRoadObstacle& out) {
    std::string where;
    if (!read_id(e, "dynamicObstacle", out.id, where)) return false;
    // 2020a writes <type>; older files wrote <obstacleType>.
    const XMLElement* type = e.FirstChildElement("type");
    if (type == nullptr) type = e.FirstChildElement("obstacleType");
    if (type == nullptr || type->GetText() == nullptr || trim(type->GetText()).empty()) {
      return fail(where, "missing <type>");
    }
    out.type = std::string(trim(type->GetText()));
    const XMLElement* shape = e.FirstChildElement("shape");
    const XMLElement* rect = shape == nullptr ? nullptr : shape->FirstChildElement("rectangle");
    if (rect == nullptr) return fail(where, "missing <shape>/<rectangle>");
    if (!read_number(*rect, "length", where, "shape>/<rectangle>/<length", out.length_m) ||
        !read_number(*rect, "width", where, "shape>/<rectangle>/<width", out.width_m)) {
      return false;
    }
    if (out.length_m <= 0.0 || out.width_m <= 0.0) {
      return fail(where, "<shape>/<rectangle> length and width must be > 0");
    }
    const XMLElement* init = e.FirstChildElement("initialState");
    if (init == nullptr) return fail(where, "missing <initialState>");
    if (!read_state(*init, where + ": initialState", out.states.emplace_back())) return false;
    if (const XMLElement* traj = e.FirstChildElement("trajectory"); traj != nullptr) {
      int index = 0;
      for (const XMLElement* s = traj->FirstChildElement("state"); s != nullptr;
           s = s->NextSiblingElement("state")) {
        ++index;
        const std::string sw = where + ": trajectory state " + std::to_string(index);
        if (!read_state(*s, sw, out.states.emplace_back())) return false;
      }
    }
    std::stable_sort(out.states.begin(), out.states.end(),
                     [](const TrajectoryState& a, const TrajectoryState& b) {
                       return a.time_step < b.time_step;
                     });
    return true;
  }

  std::string_view source_;
  std::string error_;
};

}  // namespace

ReadResult<CommonRoadScenario> read_commonroad_string(std::string_view xml,
                                                      std::string_view source_name) {
  ReadResult<CommonRoadScenario> result;
  const std::string source(source_name);
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.data(), xml.size()) != tinyxml2::XML_SUCCESS) {
    result.error = source + ": XML syntax error at line " + std::to_string(doc.ErrorLineNum()) +
                   ": " + doc.ErrorName();
    return result;
  }
  const XMLElement* root = doc.RootElement();
  if (root == nullptr) {
    result.error = source + ": not a CommonRoad file (no root element)";
    return result;
  }
  Reader reader(source);
  CommonRoadScenario scenario;
  if (!reader.read_root(*root, scenario)) {
    result.error = reader.error();
    return result;
  }
  result.value = std::move(scenario);
  return result;
}

ReadResult<CommonRoadScenario> read_commonroad_file(const std::string& path) {
  const std::string name = std::filesystem::path(path).filename().string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    return {std::nullopt,
            name + ": cannot open file '" + path + "' (missing or not a regular file)"};
  }
  std::ifstream in(path, std::ios::binary);
  std::ostringstream content;
  if (in.is_open()) content << in.rdbuf();
  if (!in.is_open() || in.bad()) {
    return {std::nullopt, name + ": cannot read file '" + path + "'"};
  }
  return read_commonroad_string(content.str(), name);
}

}  // namespace cooperrisk::io
