#pragma once
// Quality of service of a publisher or subscription, vendor-neutral. Each bus maps
// it onto its own QoS; the in-process bus implements the same semantics itself.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace cooperrisk::bus {

struct QoS {
  enum class Reliability : std::uint8_t { kBestEffort, kReliable };
  enum class Durability : std::uint8_t { kVolatile, kTransientLocal };
  enum class History : std::uint8_t { kKeepLast, kKeepAll };
  enum class Liveliness : std::uint8_t { kAutomatic, kManualByTopic };

  Reliability reliability = Reliability::kReliable;
  /// Set explicitly on both sides: the vendors' defaults differ (Fast DDS writers
  /// TRANSIENT_LOCAL, Cyclone VOLATILE).
  Durability durability = Durability::kVolatile;
  History history = History::kKeepLast;
  std::uint32_t depth = 10;  ///< per instance (key), KEEP_LAST only
  /// Maximum period between samples of one instance; 0 = none. A subscription
  /// counts each missed period (SubscriptionStatus::deadline_missed).
  double deadline_s = 0.0;
  /// Samples older than this are not delivered; 0 = forever. Fast DDS measures the
  /// age from the source stamp, Cyclone from arrival (measured, REFERENCE.md §8).
  double lifespan_s = 0.0;
  Liveliness liveliness = Liveliness::kAutomatic;
  double liveliness_lease_s = 0.0;  ///< 0 = infinite
  /// DDS partition; "" is the default partition. A publisher and a subscription
  /// match when their partitions are equal or one is a pattern (`*`, `?`, `[...]`,
  /// as in fnmatch) matching the other; `*` also matches the default partition (as
  /// in both vendors). Agents and planners publish in the partition of their own id
  /// so DDS Security permissions can grant each identity only its own data
  /// (docs/security.md); their readers subscribe with `*`.
  std::string partition;

  /// This QoS in partition `name`.
  [[nodiscard]] QoS in_partition(std::string name) const {
    QoS q = *this;
    q.partition = std::move(name);
    return q;
  }

  /// Latest value per key, lossy: sensor streams (detections, agent info).
  static QoS sensor_data(std::uint32_t depth = 1) {
    QoS q;
    q.reliability = Reliability::kBestEffort;
    q.depth = depth;
    return q;
  }
  /// Every sample, in order, retransmitted on loss: maps, plans, clock.
  static QoS reliable(std::uint32_t depth = 10) {
    QoS q;
    q.depth = depth;
    return q;
  }
  /// Reliable and kept for late joiners: configuration-like data.
  static QoS latched(std::uint32_t depth = 1) {
    QoS q;
    q.durability = Durability::kTransientLocal;
    q.depth = depth;
    return q;
  }
};

/// "reliable/volatile/keep_last(1)" and the like, for logs and errors.
[[nodiscard]] std::string to_string(const QoS& qos);

/// True when a publisher in partition `a` and a subscription in `b` match (either
/// may be a pattern; see QoS::partition).
[[nodiscard]] bool partitions_match(const std::string& a, const std::string& b);

/// The DDS partition list that gives QoS::partition its meaning on both vendors:
/// empty for the default partition, else `partition`, plus "" when it is a pattern
/// matching the empty name. Measured: Fast DDS 2.9 does not match `*` with the
/// default partition and Cyclone 0.10 does, so a Cyclone reader in `*` believed
/// itself matched to a Fast DDS writer that never sent to it.
[[nodiscard]] std::vector<std::string> dds_partitions(const std::string& partition);

/// The partition every subscription to per-identity data uses: all of them.
inline constexpr const char* kAnyPartition = "*";

}  // namespace cooperrisk::bus
