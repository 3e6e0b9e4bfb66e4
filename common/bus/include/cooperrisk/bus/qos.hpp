#pragma once
// Quality of service of a publisher or subscription, vendor-neutral. Each bus maps
// it onto its own QoS; the in-process bus implements the same semantics itself.

#include <cstdint>
#include <string>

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

}  // namespace cooperrisk::bus
