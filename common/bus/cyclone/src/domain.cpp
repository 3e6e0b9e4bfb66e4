#include "domain.hpp"

#include <map>
#include <mutex>
#include <stdexcept>
#include <utility>

#include "entity.hpp"

namespace cooperrisk::bus::cyclone {
namespace {

struct SharedDomain {
  Entity domain;  // empty when the domain was created outside this registry
  std::string xml;
  std::size_t leases = 0;
};

// Leaked on purpose: leases may be released from static destructors of other
// translation units after this one's statics are gone.
std::mutex& registry_mutex() {
  static auto* mutex = new std::mutex;
  return *mutex;
}
std::map<dds_domainid_t, SharedDomain>& registry() {
  static auto* domains = new std::map<dds_domainid_t, SharedDomain>;
  return *domains;
}

}  // namespace

DomainLease DomainLease::acquire(std::uint32_t domain_id, const std::string& xml) {
  const auto id = static_cast<dds_domainid_t>(domain_id);
  std::lock_guard lock(registry_mutex());
  auto& domains = registry();
  if (auto it = domains.find(id); it != domains.end()) {
    if (it->second.xml != xml) {
      throw std::runtime_error("Cyclone DDS: domain " + std::to_string(domain_id) +
                               " already exists in this process with another configuration "
                               "(one domain per id per process; use the same DdsConfig)");
    }
    ++it->second.leases;
    return DomainLease(id);
  }
  SharedDomain shared;
  shared.xml = xml;
  const dds_entity_t handle = dds_create_domain(id, xml.c_str());
  if (handle == DDS_RETCODE_PRECONDITION_NOT_MET) {
    // Created by other code of this process (e.g. an implicit dds_create_participant):
    // join it, and leave its deletion to its creator.
  } else if (handle < 0) {
    // Cyclone prints the reason (unknown interface, socket buffer beyond the kernel
    // limit, port out of range...) on stderr; the XML shows what was asked for.
    throw std::runtime_error("Cyclone DDS: dds_create_domain(" + std::to_string(domain_id) +
                             ") failed: " + describe(handle) +
                             "; Cyclone's reason is on stderr; configuration: " + xml);
  } else {
    shared.domain = Entity(handle);
  }
  shared.leases = 1;
  domains.emplace(id, std::move(shared));
  return DomainLease(id);
}

DomainLease::DomainLease(DomainLease&& other) noexcept
    : id_(other.id_), held_(std::exchange(other.held_, false)) {}

DomainLease& DomainLease::operator=(DomainLease&& other) noexcept {
  if (this != &other) {
    release();
    id_ = other.id_;
    held_ = std::exchange(other.held_, false);
  }
  return *this;
}

DomainLease::~DomainLease() { release(); }

void DomainLease::release() noexcept {
  if (!held_) return;
  held_ = false;
  std::lock_guard lock(registry_mutex());
  auto& domains = registry();
  auto it = domains.find(id_);
  if (it == domains.end()) return;
  // Deleting under the lock keeps a concurrent acquire() from joining a domain that
  // is about to disappear.
  if (--it->second.leases == 0) domains.erase(it);
}

}  // namespace cooperrisk::bus::cyclone
