#pragma once
// Process-wide sharing of Cyclone domains.
//
// Cyclone allows one domain instance per domain id per process, and deleting it
// deletes every participant on it. Buses of one process on the same domain id
// therefore share one domain, created with the first bus's configuration and
// deleted when the last bus (or the last writer/reader outliving it) goes.

#include <dds/dds.h>

#include <cstdint>
#include <string>

namespace cooperrisk::bus::cyclone {

/// A reference to the process's Cyclone domain of one id. Move-only.
class DomainLease {
 public:
  /// Creates the domain from `xml` or joins the one this process already has.
  /// Throws std::runtime_error when Cyclone rejects the configuration, or when
  /// the existing domain was created from a different configuration (the second
  /// configuration could not take effect, and silently ignoring it would hide a
  /// mis-configured interface or peer list).
  static DomainLease acquire(std::uint32_t domain_id, const std::string& xml);

  DomainLease(const DomainLease&) = delete;
  DomainLease& operator=(const DomainLease&) = delete;
  DomainLease(DomainLease&& other) noexcept;
  DomainLease& operator=(DomainLease&& other) noexcept;
  ~DomainLease();

  [[nodiscard]] dds_domainid_t id() const noexcept { return id_; }

 private:
  explicit DomainLease(dds_domainid_t id) noexcept : id_(id), held_(true) {}
  void release() noexcept;

  dds_domainid_t id_ = 0;
  bool held_ = false;
};

}  // namespace cooperrisk::bus::cyclone
