// The shipped DDS deployment profiles (deploy/dds/*.yaml): each loads with the strict
// config loader the role executables use, and has the properties REFERENCE.md §8
// requires of its use (checked on the DdsConfig and on the Cyclone XML it maps to).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include "cooperrisk/bus/cyclone_bus.hpp"
#include "cooperrisk/bus/dds_config.hpp"
#include "cooperrisk/core/config.hpp"

namespace cooperrisk {
namespace {

const std::filesystem::path kProfiles = std::filesystem::path(COOPERRISK_DEPLOY_DIR) / "dds";

std::map<std::string, std::filesystem::path> profiles() {
  std::map<std::string, std::filesystem::path> out;
  for (const auto& entry : std::filesystem::directory_iterator(kProfiles)) {
    if (entry.path().extension() == ".yaml") out[entry.path().stem().string()] = entry.path();
  }
  return out;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(DdsProfiles, ExactlyTheDocumentedProfilesShip) {
  std::set<std::string> names;
  for (const auto& [name, path] : profiles()) names.insert(name);
  // A new profile needs its own expectations below and a row in docs/deployment.md.
  EXPECT_EQ(names, (std::set<std::string>{"container", "multi_host_multicast", "multi_host_unicast",
                                          "one_host"}));
}

TEST(DdsProfiles, EveryProfileLoadsStrictlyAndSharesTheDeploymentDomain) {
  std::set<std::uint32_t> domains;
  for (const auto& [name, path] : profiles()) {
    SCOPED_TRACE(name);
    bus::DdsConfig c;
    ASSERT_NO_THROW(c = config::load_file<bus::DdsConfig>(path));
    domains.insert(c.domain_id);
    // 1 MB risk maps at 10 Hz: >= 4 MiB socket buffers; SHM segments >= 16 MiB.
    EXPECT_GE(c.socket_buffer_bytes, 4U * 1024U * 1024U);
    if (c.shared_memory) {
      EXPECT_GE(c.shared_memory_segment_bytes, 16U * 1024U * 1024U);
    }
    // Without multicast, discovery needs somebody to ask.
    if (!c.multicast) {
      EXPECT_FALSE(c.peers.empty());
    }

    // The loader the processes use rejects a misspelt key in the same file.
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf() << "\nmulticats: true\n";
    EXPECT_THROW((void)config::load_string<bus::DdsConfig>(text.str(), path.string()),
                 config::ConfigError);
  }
  // Every process of a deployment must be on one domain, whichever profile it uses.
  EXPECT_EQ(domains.size(), 1U);
}

TEST(DdsProfiles, OneHostStaysOnLoopbackWithSharedMemory) {
  const auto c = config::load_file<bus::DdsConfig>(kProfiles / "one_host.yaml");
  EXPECT_EQ(c.network_interface, "lo");
  EXPECT_FALSE(c.multicast);
  EXPECT_TRUE(c.shared_memory);
  const std::string xml = bus::cyclone_config_xml(c);
  EXPECT_TRUE(contains(xml, "<NetworkInterface name=\"lo\"/>")) << xml;
  EXPECT_TRUE(contains(xml, "<ParticipantIndex>auto</ParticipantIndex>")) << xml;
  EXPECT_TRUE(contains(xml, "<Peer address=\"127.0.0.1\"/>")) << xml;
}

TEST(DdsProfiles, MulticastProfileLeavesCycloneOnDefaultPorts) {
  const auto c = config::load_file<bus::DdsConfig>(kProfiles / "multi_host_multicast.yaml");
  EXPECT_TRUE(c.multicast);
  EXPECT_TRUE(c.peers.empty());
  const std::string xml = bus::cyclone_config_xml(c);
  EXPECT_TRUE(contains(xml, "<AllowMulticast>true</AllowMulticast>")) << xml;
  EXPECT_FALSE(contains(xml, "<ParticipantIndex>")) << xml;
}

TEST(DdsProfiles, UnicastProfileTurnsMulticastOffAndGivesCycloneAParticipantIndex) {
  const auto c = config::load_file<bus::DdsConfig>(kProfiles / "multi_host_unicast.yaml");
  EXPECT_FALSE(c.multicast);
  ASSERT_GE(c.peers.size(), 2U);
  const std::string xml = bus::cyclone_config_xml(c);
  // REFERENCE.md §8: Cyclone unicast discovery needs ParticipantIndex auto.
  EXPECT_TRUE(contains(xml, "<AllowMulticast>false</AllowMulticast>")) << xml;
  EXPECT_TRUE(contains(xml, "<ParticipantIndex>auto</ParticipantIndex>")) << xml;
  for (const auto& peer : c.peers)
    EXPECT_TRUE(contains(xml, "<Peer address=\"" + peer + "\"/>")) << peer << "\n" << xml;
}

TEST(DdsProfiles, ContainerProfileIsUdpOnly) {
  const auto c = config::load_file<bus::DdsConfig>(kProfiles / "container.yaml");
  // REFERENCE.md §8: Fast DDS without a shared IPC namespace picks SHM and delivers nothing.
  EXPECT_FALSE(c.shared_memory);
  // The container's own interface, not a host interface name that may not exist there.
  EXPECT_TRUE(c.network_interface.empty());
}

}  // namespace
}  // namespace cooperrisk
