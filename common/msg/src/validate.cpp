#include "cooperrisk/msg/validate.hpp"

#include <algorithm>
#include <cmath>
#include <string_view>
#include <type_traits>
#include <vector>

#include "cooperrisk/msg/visit.hpp"

namespace cooperrisk::msg {
namespace {

// Index of the first element failing `bad(x)`, or size(). Scans in blocks with a
// branch-free reduction the compiler vectorizes, and looks for the exact index only
// in a failing block: a clean 1.26 MB risk map is checked at memory speed.
template <class T, class Bad>
std::size_t first_bad(const std::vector<T>& values, Bad bad) {
  constexpr std::size_t kBlock = 256;  // a constant trip count: vectorized at -O2
  const std::size_t n = values.size();
  const T* data = values.data();
  const auto exact = [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      if (bad(data[i])) return i;
    }
    return n;
  };
  std::size_t begin = 0;
  for (; begin + kBlock <= n; begin += kBlock) {
    unsigned any = 0;
    for (std::size_t i = 0; i < kBlock; ++i) any |= bad(data[begin + i]) ? 1U : 0U;
    if (any != 0) return exact(begin, begin + kBlock);
  }
  return exact(begin, n);
}

// x - x is 0 for finite x and NaN for NaN and infinities; unlike std::isfinite it
// vectorizes. A lambda, not a function: passed by pointer it would not inline.
constexpr auto not_finite = [](auto x) { return !(x - x == decltype(x)(0)); };

// Walks a message with visit_fields. The path of the field being checked is kept as
// a stack of names and only turned into a string when a check fails, so validating
// a clean 1 MB risk map costs one pass over its cells and no allocation.
class Checker {
 public:
  explicit Checker(const ValidationLimits& limits) : limits_(limits) {}

  [[nodiscard]] bool failed() const { return error_.has_value(); }
  [[nodiscard]] std::optional<std::string> take_error() { return std::move(error_); }

  template <class T>
  void check_root(const char* type_name, const T& value) {
    path_.push_back({type_name, -1});
    check_struct(value);
    path_.pop_back();
  }

  template <class T>
  void operator()(const char* name, const T& value) {
    if (failed()) return;
    path_.push_back({name, -1});
    check_value(value);
    path_.pop_back();
  }

  // Records a failure at the current path plus an optional sub-field.
  void fail(std::string_view what, const char* field = nullptr, long index = -1) {
    if (failed()) return;
    std::string where;
    for (const auto& [name, idx] : path_) {
      if (!where.empty()) where += '.';
      where += name;
      if (idx >= 0) where += "[" + std::to_string(idx) + "]";
    }
    if (field != nullptr) where += std::string(".") + field;
    if (index >= 0) where += "[" + std::to_string(index) + "]";
    error_ = where + ": " + std::string(what);
  }

  const ValidationLimits& limits() const { return limits_; }

 private:
  template <class T>
  void check_struct(const T& value) {
    visit_fields(value, *this);
    if (!failed()) check_rules(*this, value);
  }

  void check_value(double v) {
    if (!std::isfinite(v)) fail(std::isnan(v) ? "NaN where a finite number is expected"
                                              : "infinite where a finite number is expected");
  }
  void check_value(float v) { check_value(static_cast<double>(v)); }
  void check_value(const std::string& s) {
    if (s.size() > limits_.max_string_length) {
      fail("string of " + std::to_string(s.size()) + " bytes exceeds the limit of " +
           std::to_string(limits_.max_string_length));
    }
  }
  template <class E>
    requires std::is_enum_v<E>
  void check_value(E e) {
    // Enums arrive from the wire as integers; a value past the last enumerator is
    // malformed. Each enum's count is its last enumerator + 1.
    if (static_cast<unsigned>(e) >= enum_count(e)) {
      fail("enumerator " + std::to_string(static_cast<unsigned>(e)) + " is out of range");
    }
  }
  template <class I>
    requires(std::is_integral_v<I>)
  void check_value(I) {}
  template <class T, std::size_t N>
  void check_value(const std::array<T, N>& a) {
    for (std::size_t i = 0; i < N && !failed(); ++i) element(a[i], static_cast<long>(i));
  }
  template <class T>
  void check_value(const std::vector<T>& list) {
    // Risk-map cells are bounded by max_risk_cells in the RiskMap rules.
    const bool is_cells = std::is_arithmetic_v<T> && !std::is_same_v<T, double>;
    if (!is_cells && list.size() > limits_.max_sequence_length) {
      fail("list of " + std::to_string(list.size()) + " elements exceeds the limit of " +
           std::to_string(limits_.max_sequence_length));
      return;
    }
    if constexpr (std::is_floating_point_v<T>) {
      const std::size_t i = first_bad(list, not_finite);
      if (i < list.size()) {
        path_.back().second = static_cast<long>(i);
        check_value(list[i]);
      }
    } else if constexpr (!std::is_arithmetic_v<T>) {
      for (std::size_t i = 0; i < list.size() && !failed(); ++i) {
        element(list[i], static_cast<long>(i));
      }
    }
  }
  template <class T>
    requires Reflected<T>
  void check_value(const T& s) { check_struct(s); }

  template <class T>
  void element(const T& value, long index) {
    path_.back().second = index;
    check_value(value);
    if (!failed()) path_.back().second = -1;
  }

  static unsigned enum_count(ObjectClass) { return kObjectClassCount; }
  static unsigned enum_count(AgentKind) { return 2; }
  static unsigned enum_count(CellEncoding) { return 2; }
  static unsigned enum_count(PlanStatus) { return 3; }
  static unsigned enum_count(Health) { return 4; }

  ValidationLimits limits_;
  std::vector<std::pair<const char*, long>> path_;
  std::optional<std::string> error_;
};

// Type-specific rules, run after the generic checks of a struct passed.
template <class T>
void check_rules(Checker&, const T&) {}

void require_key(Checker& c, const std::string& key, const char* field) {
  if (key.empty()) c.fail("key must not be empty", field);
}

void check_rules(Checker& c, const AgentInfo& m) {
  require_key(c, m.agent_id, "agent_id");
  if (m.sensor_range_m < 0) c.fail("must be >= 0", "sensor_range_m");
}
void check_rules(Checker& c, const Box3& b) {
  if (b.length_m < 0 || b.width_m < 0 || b.height_m < 0) c.fail("box sizes must be >= 0");
}
void check_rules(Checker& c, const Detection& d) {
  if (d.score < 0.0F || d.score > 1.0F) c.fail("must be in [0, 1]", "score");
}
void check_rules(Checker& c, const DetectionFrame& m) { require_key(c, m.agent_id, "agent_id"); }
void check_rules(Checker& c, const TrackedObject& o) {
  if (o.score < 0.0F || o.score > 1.0F) c.fail("must be in [0, 1]", "score");
}
void check_rules(Checker& c, const FusedObjects& m) { require_key(c, m.ego_id, "ego_id"); }
void check_rules(Checker& c, const PredictedStep& s) {
  if (s.sigma_x_m < 0 || s.sigma_y_m < 0) c.fail("sigmas must be >= 0");
  if (!(std::abs(s.rho) < 1.0)) c.fail("must be in (-1, 1)", "rho");
}
void check_rules(Checker& c, const PredictedMode& m) {
  if (m.weight < 0 || m.weight > 1) c.fail("must be in [0, 1]", "weight");
}
void check_rules(Checker& c, const PredictionSet& m) { require_key(c, m.ego_id, "ego_id"); }
void check_rules(Checker& c, const Plan& m) { require_key(c, m.ego_id, "ego_id"); }
void check_rules(Checker& c, const Status& m) { require_key(c, m.node_name, "node_name"); }

void check_rules(Checker& c, const RiskMap& m) {
  require_key(c, m.ego_id, "ego_id");
  if (c.failed()) return;
  if (!(m.cell_size_m > 0)) return c.fail("must be > 0", "cell_size_m");
  const std::uint64_t declared = m.declared_cells();
  if (declared > c.limits().max_risk_cells) {
    return c.fail("declares " + std::to_string(declared) + " cells (steps x rows x cols), over the limit of " +
                  std::to_string(c.limits().max_risk_cells));
  }
  const bool is_float = m.encoding == CellEncoding::kFloat32;
  const std::uint64_t used = is_float ? m.cells_f32.size() : m.cells_u16.size();
  const std::uint64_t unused = is_float ? m.cells_u16.size() : m.cells_f32.size();
  if (used != declared) {
    return c.fail("holds " + std::to_string(used) + " cells but its geometry declares " +
                      std::to_string(declared),
                  is_float ? "cells_f32" : "cells_u16");
  }
  if (unused != 0) {
    return c.fail("must be empty for this encoding", is_float ? "cells_u16" : "cells_f32");
  }
  if (!is_float && !(m.scale > 0)) return c.fail("must be > 0 for uint16 cells", "scale");
  const std::size_t negative = first_bad(m.cells_f32, [](float x) { return x < 0.0F; });
  if (negative < m.cells_f32.size()) {
    return c.fail("risk must be >= 0", "cells_f32", static_cast<long>(negative));
  }
}

}  // namespace

template <Message T>
std::optional<std::string> validate(const T& message, const ValidationLimits& limits) {
  Checker checker(limits);
  checker.check_root(wire_name(MessageTraits<T>::type).substr(5).data(), message);
  return checker.take_error();
}

std::string_view wire_name(MessageType type) {
  static constexpr std::array<std::string_view, kMessageTypeCount> names = {
      MessageTraits<AgentInfo>::wire_name,     MessageTraits<DetectionFrame>::wire_name,
      MessageTraits<FusedObjects>::wire_name,  MessageTraits<PredictionSet>::wire_name,
      MessageTraits<RiskMap>::wire_name,       MessageTraits<Plan>::wire_name,
      MessageTraits<Status>::wire_name,        MessageTraits<Clock>::wire_name,
      MessageTraits<GroundTruth>::wire_name};
  return names.at(static_cast<std::size_t>(type));
}

#define COOPERRISK_INSTANTIATE(T) \
  template std::optional<std::string> validate<T>(const T&, const ValidationLimits&);
COOPERRISK_INSTANTIATE(AgentInfo)
COOPERRISK_INSTANTIATE(DetectionFrame)
COOPERRISK_INSTANTIATE(FusedObjects)
COOPERRISK_INSTANTIATE(PredictionSet)
COOPERRISK_INSTANTIATE(RiskMap)
COOPERRISK_INSTANTIATE(Plan)
COOPERRISK_INSTANTIATE(Status)
COOPERRISK_INSTANTIATE(Clock)
COOPERRISK_INSTANTIATE(GroundTruth)
#undef COOPERRISK_INSTANTIATE

}  // namespace cooperrisk::msg
