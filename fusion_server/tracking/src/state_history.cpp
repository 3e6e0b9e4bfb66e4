#include "cooperrisk/fusion/state_history.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace cooperrisk::fusion {
namespace {

constexpr double kNsPerS = 1e9;

std::int64_t to_ns(double seconds) { return std::llround(seconds * kNsPerS); }

// Limits keep stamp arithmetic (now - K * period) far from int64 overflow.
constexpr double kMaxSeconds = 1e6;

bool finite_in(double x, double lo, double hi) { return std::isfinite(x) && x >= lo && x <= hi; }

msg::TrackState moved(const msg::TrackState& s, std::int64_t stamp_ns) {
  const double dt = static_cast<double>(stamp_ns - s.stamp_ns) / kNsPerS;
  msg::TrackState out = s;
  out.stamp_ns = stamp_ns;
  out.x_m += s.vx_mps * dt;
  out.y_m += s.vy_mps * dt;
  return out;
}

}  // namespace

double wrap_angle(double angle) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  double a = std::remainder(angle, kTwoPi);  // [-pi, pi]
  if (a <= -std::numbers::pi) a += kTwoPi;
  return a;
}

msg::TrackState interpolate(const msg::TrackState& a, const msg::TrackState& b, double w) {
  const auto lerp = [w](double p, double q) { return p + w * (q - p); };
  msg::TrackState s;
  s.stamp_ns = a.stamp_ns + std::llround(w * static_cast<double>(b.stamp_ns - a.stamp_ns));
  s.x_m = lerp(a.x_m, b.x_m);
  s.y_m = lerp(a.y_m, b.y_m);
  s.yaw_rad = wrap_angle(a.yaw_rad + w * wrap_angle(b.yaw_rad - a.yaw_rad));
  s.vx_mps = lerp(a.vx_mps, b.vx_mps);
  s.vy_mps = lerp(a.vy_mps, b.vy_mps);
  return s;
}

StateHistory::StateHistory(double period_s, double length_s, double tolerance_s) {
  if (!(finite_in(period_s, 0.0, kMaxSeconds) && period_s > 0.0) ||
      !finite_in(length_s, 0.0, kMaxSeconds) || !finite_in(tolerance_s, 0.0, kMaxSeconds)) {
    throw std::invalid_argument(
        "StateHistory: period_s must be in (0, 1e6], length_s and tolerance_s in [0, 1e6]");
  }
  period_ns_ = std::max<std::int64_t>(1, to_ns(period_s));
  tolerance_ns_ = to_ns(tolerance_s);
  // The small epsilon keeps 2.0 / 0.5 at 4 despite rounding.
  max_samples_ = static_cast<std::size_t>(std::floor(length_s / period_s + 1e-9)) + 1;
  retention_ns_ = static_cast<std::int64_t>(max_samples_) * period_ns_ + tolerance_ns_;
}

bool StateHistory::record(const msg::TrackState& state) {
  if (!records_.empty()) {
    if (state.stamp_ns < records_.back().stamp_ns) return false;
    if (state.stamp_ns == records_.back().stamp_ns) {
      records_.back() = state;
      return true;
    }
  }
  records_.push_back(state);
  // Keep the newest record at or before the horizon: the oldest sample interpolates
  // between it and its successor.
  const std::int64_t horizon = state.stamp_ns - retention_ns_;
  while (records_.size() > 1 && records_[1].stamp_ns <= horizon) records_.pop_front();
  return true;
}

std::optional<msg::TrackState> StateHistory::at(std::int64_t stamp_ns) const {
  if (records_.empty()) return std::nullopt;
  const msg::TrackState& first = records_.front();
  const msg::TrackState& last = records_.back();
  if (stamp_ns < first.stamp_ns - tolerance_ns_ || stamp_ns > last.stamp_ns + tolerance_ns_) {
    return std::nullopt;
  }
  msg::TrackState s;
  if (stamp_ns <= first.stamp_ns) {
    s = first;
  } else if (stamp_ns >= last.stamp_ns) {
    s = last;
  } else {
    // First record after the stamp; its predecessor is at or before it.
    const auto after =
        std::upper_bound(records_.begin(), records_.end(), stamp_ns,
                         [](std::int64_t t, const msg::TrackState& r) { return t < r.stamp_ns; });
    const msg::TrackState& a = *(after - 1);
    const msg::TrackState& b = *after;
    const double w =
        static_cast<double>(stamp_ns - a.stamp_ns) / static_cast<double>(b.stamp_ns - a.stamp_ns);
    s = interpolate(a, b, w);
  }
  s.stamp_ns = stamp_ns;
  return s;
}

std::optional<msg::TrackState> StateHistory::extrapolated(std::int64_t stamp_ns) const {
  if (records_.empty()) return std::nullopt;
  if (stamp_ns < records_.front().stamp_ns) return moved(records_.front(), stamp_ns);
  if (stamp_ns > records_.back().stamp_ns) return moved(records_.back(), stamp_ns);
  return at(stamp_ns);
}

void StateHistory::sample(std::int64_t now_ns, std::vector<msg::TrackState>& out) const {
  out.clear();
  for (std::size_t k = max_samples_; k-- > 0;) {
    if (auto s = at(now_ns - static_cast<std::int64_t>(k) * period_ns_)) out.push_back(*s);
  }
}

std::vector<msg::TrackState> StateHistory::sample(std::int64_t now_ns) const {
  std::vector<msg::TrackState> out;
  out.reserve(max_samples_);
  sample(now_ns, out);
  return out;
}

const msg::TrackState* StateHistory::latest() const {
  return records_.empty() ? nullptr : &records_.back();
}

const msg::TrackState* StateHistory::oldest() const {
  return records_.empty() ? nullptr : &records_.front();
}

}  // namespace cooperrisk::fusion
