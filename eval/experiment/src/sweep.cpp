#include "cooperrisk/eval/sweep.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <stdexcept>

#include "cooperrisk/core/config.hpp"
#include "cooperrisk/core/enum_name.hpp"

namespace cooperrisk::eval {
namespace {

std::string level_text(double level) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", level);
  return b;
}

// A CSV field: numbers as they are, null as empty, text quoted when it needs to be.
std::string csv_field(const nlohmann::json& v) {
  if (v.is_null()) return "";
  if (v.is_number_float()) {
    char b[32];
    std::snprintf(b, sizeof b, "%.6g", v.get<double>());
    return b;
  }
  if (v.is_number()) return v.dump();
  std::string s = v.is_string() ? v.get<std::string>() : v.dump();
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string quoted = "\"";
  for (const char c : s) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

nlohmann::json key_of(const SweepOutcome& o, const char* key) {
  return o.row.is_object() ? o.row.value(key, nlohmann::json()) : nlohmann::json();
}

std::string status_of(const SweepOutcome& o) { return o.error.empty() ? "ok" : o.error; }

void check_levels(const std::vector<double>& levels, const char* key) {
  for (const double l : levels) {
    if (!(l >= 0.0) || !std::isfinite(l))
      throw std::invalid_argument(std::string("figure4.") + key +
                                  ": levels must be finite and >= 0, got " + level_text(l));
  }
}

}  // namespace

SweepConfig load_sweep_config(const std::filesystem::path& file, RunConfig& base) {
  SweepConfig s = config::load_file<SweepConfig>(file);
  base = RunConfig{};
  if (!s.base.empty()) {
    std::filesystem::path b(s.base);
    if (b.is_relative()) b = std::filesystem::absolute(file).parent_path() / b;
    s.base = b.lexically_normal().string();
    base = load_run_config(s.base);
  }
  return s;
}

std::vector<SweepRun> expand_sweep(const SweepConfig& sweep, const RunConfig& base) {
  std::vector<SweepRun> runs;
  const auto checked = [&](RunConfig c, const std::string& where) {
    try {
      validate(c);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(where + ": " + e.what());
    }
    return c;
  };
  if (!sweep.table1.perception.empty() && sweep.table1.predictors.empty())
    throw std::invalid_argument("table1.predictors: expected at least one predictor");
  for (const PerceptionMode mode : sweep.table1.perception) {
    for (const std::string& predictor : sweep.table1.predictors) {
      RunConfig c = base;
      c.perception = mode;
      c.predictor = predictor;
      c.planning = true;
      SweepRun r;
      r.id = "table1_" + std::string(enum_name(mode)) + "_" + predictor;
      r.study = "table1";
      r.config = checked(c, "table1 (" + predictor + ")");
      r.config.name = r.id;
      runs.push_back(std::move(r));
    }
  }
  const Figure4Config& f = sweep.figure4;
  check_levels(f.position_noise_m, "position_noise_m");
  check_levels(f.heading_noise_deg, "heading_noise_deg");
  check_levels(f.delay_s, "delay_s");
  const bool any_level =
      !f.position_noise_m.empty() || !f.heading_noise_deg.empty() || !f.delay_s.empty();
  if (any_level && f.predictors.empty())
    throw std::invalid_argument("figure4.predictors: expected at least one predictor");
  struct Axis {
    const char* name;
    const std::vector<double>* levels;
  };
  const Axis axes[] = {{"position_noise_m", &f.position_noise_m},
                       {"heading_noise_deg", &f.heading_noise_deg},
                       {"delay_s", &f.delay_s}};
  for (const std::string& predictor : f.predictors) {
    std::map<std::string, std::size_t> by_link;  // identical runs are shared
    for (const Axis& axis : axes) {
      for (const double level : *axis.levels) {
        RunConfig c = base;
        c.predictor = predictor;
        c.perception = PerceptionMode::kV2x;
        c.planning = f.planning;
        c.closed_loop = c.closed_loop && f.planning;
        c.link.position_noise_m = 0.0;
        c.link.heading_noise_deg = 0.0;
        c.link.latency_fixed_s = 0.0;
        const std::string axis_name = axis.name;
        if (axis_name == "position_noise_m") c.link.position_noise_m = level;
        if (axis_name == "heading_noise_deg") c.link.heading_noise_deg = level;
        if (axis_name == "delay_s") c.link.latency_fixed_s = level;
        const std::string link_key = level_text(c.link.position_noise_m) + "/" +
                                     level_text(c.link.heading_noise_deg) + "/" +
                                     level_text(c.link.latency_fixed_s);
        if (const auto seen = by_link.find(link_key); seen != by_link.end()) {
          runs[seen->second].points.push_back({axis_name, level});
          continue;
        }
        SweepRun r;
        r.id = "figure4_" + axis_name + "_" + level_text(level) + "_" + predictor;
        r.study = "figure4";
        r.config = checked(c, "figure4 (" + predictor + ")");
        r.config.name = r.id;
        r.points.push_back({axis_name, level});
        by_link[link_key] = runs.size();
        runs.push_back(std::move(r));
      }
    }
  }
  return runs;
}

std::string table1_csv(const std::vector<SweepOutcome>& outcomes) {
  static constexpr const char* kKeys[] = {"ap50", "min_ade", "min_fde",       "epa",
                                          "tor",  "cr",      "cr_risk_blind", "frames"};
  std::ostringstream o;
  o << "perception,predictor";
  for (const char* k : kKeys) o << "," << k;
  o << ",status\n";
  for (const SweepOutcome& out : outcomes) {
    if (out.run == nullptr || out.run->study != "table1") continue;
    o << std::string(enum_name(out.run->config.perception)) << ","
      << csv_field(out.run->config.predictor);
    for (const char* k : kKeys) o << "," << csv_field(key_of(out, k));
    o << "," << csv_field(status_of(out)) << "\n";
  }
  return o.str();
}

std::string table1_markdown(const std::vector<SweepOutcome>& outcomes) {
  const auto number = [](const nlohmann::json& v, double scale, int digits) {
    if (!v.is_number()) return std::string("-");
    char b[32];
    std::snprintf(b, sizeof b, "%.*f", digits, scale * v.get<double>());
    return std::string(b);
  };
  std::ostringstream o;
  o << "| Perception | Predictor | AP@0.5 (%) | minADE (m) | minFDE (m) | EPA | TOR | CR | "
       "CR risk-blind |\n"
       "|---|---|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const SweepOutcome& out : outcomes) {
    if (out.run == nullptr || out.run->study != "table1") continue;
    o << "| " << std::string(enum_name(out.run->config.perception)) << " | "
      << out.run->config.predictor;
    if (!out.error.empty()) {
      o << " | failed: " << out.error << " | | | | | | |\n";
      continue;
    }
    o << " | " << number(key_of(out, "ap50"), 100.0, 1) << " | "
      << number(key_of(out, "min_ade"), 1.0, 2) << " | " << number(key_of(out, "min_fde"), 1.0, 2)
      << " | " << number(key_of(out, "epa"), 1.0, 3) << " | " << number(key_of(out, "tor"), 1.0, 3)
      << " | " << number(key_of(out, "cr"), 1.0, 3) << " | "
      << number(key_of(out, "cr_risk_blind"), 1.0, 3) << " |\n";
  }
  return o.str();
}

std::string figure4_csv(const std::vector<SweepOutcome>& outcomes) {
  struct Line {
    std::string axis, predictor;
    double level;
    const SweepOutcome* outcome;
  };
  std::vector<Line> lines;
  for (const SweepOutcome& out : outcomes) {
    if (out.run == nullptr || out.run->study != "figure4") continue;
    for (const SweepRun::Point& p : out.run->points)
      lines.push_back({p.axis, out.run->config.predictor, p.level, &out});
  }
  const auto axis_rank = [](const std::string& a) {
    return a == "position_noise_m" ? 0 : a == "heading_noise_deg" ? 1 : 2;
  };
  std::stable_sort(lines.begin(), lines.end(), [&](const Line& a, const Line& b) {
    if (a.axis != b.axis) return axis_rank(a.axis) < axis_rank(b.axis);
    if (a.predictor != b.predictor) return a.predictor < b.predictor;
    return a.level < b.level;
  });
  std::ostringstream o;
  o << "axis,level,predictor,epa,min_ade,min_fde,ap50,tor,status\n";
  for (const Line& l : lines) {
    o << l.axis << "," << level_text(l.level) << "," << csv_field(l.predictor);
    for (const char* k : {"epa", "min_ade", "min_fde", "ap50", "tor"})
      o << "," << csv_field(key_of(*l.outcome, k));
    o << "," << csv_field(status_of(*l.outcome)) << "\n";
  }
  return o.str();
}

}  // namespace cooperrisk::eval
