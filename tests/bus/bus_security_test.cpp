// DDS Security over both vendors (docs/security.md): authentication against the
// test PKI of deploy/security/make_pki.sh, the per-role permissions, and payload
// encryption checked on a packet capture of the loopback interface.
//
// Cyclone keeps one configuration (security included) per domain and process, so a
// process holds one Cyclone identity per domain; the pairs here mix vendors or use
// Fast DDS on both sides. Cyclone to Cyclone runs across processes in the secured
// deployment test (tests/deploy).

#include <arpa/inet.h>
#include <linux/if_packet.h>
#include <net/ethernet.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "bus_test_support.hpp"
#include "cooperrisk/bus/bus_factory.hpp"
#include "sample_messages.hpp"

namespace cooperrisk::test {
namespace {

using namespace std::chrono_literals;
using bus::BusKind;
using bus::QoS;
namespace fs = std::filesystem;

/// Runs make_pki.sh into a fresh directory of this test process: `trusted` holds
/// the deployment's identities, `rogue` an agent with the same name from another CA.
class TestPki {
 public:
  static const TestPki& get() {
    static const TestPki pki;
    return pki;
  }
  fs::path root;
  fs::path trusted;
  fs::path rogue;

  TestPki(const TestPki&) = delete;
  TestPki& operator=(const TestPki&) = delete;
  ~TestPki() {
    std::error_code ignored;
    fs::remove_all(root, ignored);  // test keys: leave nothing behind
  }

 private:
  TestPki() {
    root = fs::temp_directory_path() / ("cooperrisk_pki_" + std::to_string(::getpid()));
    fs::remove_all(root);
    trusted = root / "trusted";
    rogue = root / "rogue";
    make(trusted, "agent:cav1 agent:cav2 fusion risk observer");
    make(rogue, "agent:cav1");
  }
  static void make(const fs::path& dir, const std::string& identities) {
    const std::string command = std::string("bash ") + COOPERRISK_SOURCE_DIR +
                                "/deploy/security/make_pki.sh '" + dir.string() + "' " + identities +
                                " > /dev/null";
    if (std::system(command.c_str()) != 0) throw std::runtime_error("failed: " + command);
  }
};

bus::DdsSecurityConfig security_of(const fs::path& pki, const std::string& identity) {
  bus::DdsSecurityConfig s;
  s.identity_ca = (pki / "ca/identity_ca.pem").string();
  s.identity_certificate = (pki / identity / "cert.pem").string();
  s.private_key = (pki / identity / "key.pem").string();
  s.permissions_ca = (pki / "ca/permissions_ca.pem").string();
  s.governance = (pki / "governance.p7s").string();
  s.permissions = (pki / identity / "permissions.p7s").string();
  return s;
}

/// Loopback, no shared memory (so the wire is the UDP a capture sees).
bus::DdsConfig dds(std::uint32_t domain) {
  bus::DdsConfig c = bus::loopback_dds_config(domain);
  c.shared_memory = false;
  return c;
}

// Domains of their own: these tests use the real topic names (the permissions grant
// them), which must not reach the system tests' nodes. Unit tests take 1-200, system
// tests 61-83, 171-178 and 211-215; security documents allow at most 230.
std::uint32_t test_domain() { return 216 + static_cast<std::uint32_t>(::getpid()) % 8; }
std::uint32_t open_domain() { return 224 + static_cast<std::uint32_t>(::getpid()) % 7; }

std::unique_ptr<bus::Bus> secured_bus(BusKind kind, const std::string& identity,
                                      const fs::path& pki = TestPki::get().trusted,
                                      std::uint32_t domain = test_domain()) {
  bus::DdsConfig c = dds(domain);
  c.security = security_of(pki, identity);
  static SystemClock clock;
  return bus::make_bus(kind, c, identity, clock);
}

std::unique_ptr<bus::Bus> open_bus(BusKind kind, const std::string& name,
                                   std::uint32_t domain = test_domain()) {
  static SystemClock clock;
  return bus::make_bus(kind, dds(domain), name, clock);
}

const char* name_of(BusKind kind) { return kind == BusKind::kFastDds ? "fastdds" : "cyclone"; }

// --- authentication -------------------------------------------------------------------

struct Sides {
  BusKind agent;
  BusKind fusion;
};
std::string sides_name(const ::testing::TestParamInfo<Sides>& info) {
  return std::string("agent_") + name_of(info.param.agent) + "_fusion_" + name_of(info.param.fusion);
}

class Authentication : public ::testing::TestWithParam<Sides> {};

// A certified agent reaches fusion in its own partition; a participant without
// security, and one whose certificate comes from another CA (with the same name),
// never match fusion and none of their frames arrives, while the certified
// agent's frames keep arriving.
TEST_P(Authentication, OnlyParticipantsOfTheTrustedPkiMatchFusion) {
  auto fusion = secured_bus(GetParam().fusion, "fusion");
  auto agent = secured_bus(GetParam().agent, "agent_cav1");
  // Intruders on Fast DDS (any number of Fast DDS identities fit in one process).
  auto unsecured = open_bus(BusKind::kFastDds, "intruder_plain");
  auto rogue = secured_bus(BusKind::kFastDds, "agent_cav1", TestPki::get().rogue);

  std::vector<std::string> senders;
  auto reader = fusion->subscribe<msg::DetectionFrame>(
      "v2x/detections", QoS::reliable(100).in_partition(bus::kAnyPartition),
      [&](const msg::DetectionFrame& f, const bus::SampleInfo&) { senders.push_back(f.agent_id); });
  const QoS own = QoS::reliable(100).in_partition("cav1");
  auto certified = agent->advertise<msg::DetectionFrame>("v2x/detections", own);
  auto plain = unsecured->advertise<msg::DetectionFrame>("v2x/detections", own);
  auto forged = rogue->advertise<msg::DetectionFrame>("v2x/detections", own);

  ASSERT_TRUE(spin_until({fusion.get(), agent.get()},
                         [&] { return certified.status().matched == 1; }, 30s))
      << "the certified agent never matched fusion";
  int round = 0;
  const auto published_and_received = [&] {
    if (round < 20) {
      ++round;
      certified.publish(sample_detection_frame(round, "cav1"));
      plain.publish(sample_detection_frame(round, "ghost_plain"));
      forged.publish(sample_detection_frame(round, "ghost_rogue"));
    }
    return std::count(senders.begin(), senders.end(), "cav1") == 20;
  };
  ASSERT_TRUE(spin_until({fusion.get(), agent.get(), unsecured.get(), rogue.get()},
                         published_and_received, 30s));
  EXPECT_EQ(senders.size(), 20U) << "frames of an unauthenticated participant arrived";
  EXPECT_EQ(reader.status().matched, 1U);
  EXPECT_EQ(plain.status().matched, 0U);
  EXPECT_EQ(forged.status().matched, 0U);
}

// Across vendors only where the Cyclone participant starts the handshake: Cyclone
// 0.10 cannot read the DH public key of a Fast DDS 2.9 handshake request (measured,
// docs/security.md). The participant with the lower GUID starts, and with security
// the GUID comes from the certificate's subject, so the direction is fixed per pair
// of identities: for agent_cav1 and fusion, agent_cav1 on Fast DDS works.
INSTANTIATE_TEST_SUITE_P(Vendors, Authentication,
                         ::testing::Values(Sides{BusKind::kFastDds, BusKind::kFastDds},
                                           Sides{BusKind::kFastDds, BusKind::kCyclone}),
                         sides_name);

// --- access control ------------------------------------------------------------------

class AccessControl : public ::testing::TestWithParam<BusKind> {};

// The permissions of agent_cav1 grant its own partition only: writing detections
// for cav2, or a risk map, is refused when the writer is created; its own works.
TEST_P(AccessControl, AnAgentMayPublishOnlyItsOwnData) {
  auto agent = secured_bus(GetParam(), "agent_cav1");
  EXPECT_NO_THROW((void)agent->advertise<msg::DetectionFrame>(
      "v2x/detections", QoS::reliable().in_partition("cav1")));
  EXPECT_NO_THROW((void)agent->advertise<msg::Status>("v2x/status", QoS::reliable()));
  EXPECT_THROW((void)agent->advertise<msg::DetectionFrame>("v2x/detections",
                                                           QoS::reliable().in_partition("cav2")),
               std::runtime_error);
  if (GetParam() == BusKind::kCyclone) {
    // Measured: Fast DDS 2.9 lets a writer without a partition through when the topic
    // has a grant in any partition; Cyclone refuses it (docs/security.md).
    EXPECT_THROW((void)agent->advertise<msg::DetectionFrame>("v2x/detections", QoS::reliable()),
                 std::runtime_error)
        << "the default partition is not the agent's";
  }
  EXPECT_THROW((void)agent->advertise<msg::RiskMap>("v2x/risk_map", QoS::reliable()),
               std::runtime_error);
  EXPECT_THROW((void)agent->subscribe<msg::RiskMap>("v2x/risk_map", QoS::reliable(),
                                                    [](const auto&, const auto&) {}),
               std::runtime_error)
      << "agents do not read risk maps";
}

// Partly configured security and unreadable files are refused before DDS starts,
// naming the key and the file.
TEST_P(AccessControl, IncompleteSecurityNamesTheMissingFile) {
  bus::DdsConfig c = dds(test_domain());
  c.security = security_of(TestPki::get().trusted, "agent_cav1");
  c.security.permissions.clear();
  SystemClock clock;
  try {
    (void)bus::make_bus(GetParam(), c, "agent_cav1", clock);
    FAIL() << "accepted security without permissions";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("dds.security.permissions is empty"), std::string::npos)
        << e.what();
  }
  c.security.permissions = "/nonexistent/permissions.p7s";
  try {
    (void)bus::make_bus(GetParam(), c, "agent_cav1", clock);
    FAIL() << "accepted a missing permissions file";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'/nonexistent/permissions.p7s' cannot be read"),
              std::string::npos)
        << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(Vendors, AccessControl,
                         ::testing::Values(BusKind::kFastDds, BusKind::kCyclone),
                         [](const auto& param_info) { return std::string(name_of(param_info.param)); });

// --- encryption ----------------------------------------------------------------------

/// Watches every frame on the loopback interface while it lives (AF_PACKET;
/// needs CAP_NET_RAW) for the strings it was told to watch. Each frame is
/// matched as it arrives and then dropped: the whole suite's loopback traffic
/// passes here, so nothing is kept and the receiving thread never waits on a
/// search. `ok()` is false when the socket could not be opened.
class LoopbackCapture {
 public:
  LoopbackCapture() {
    fd_ = ::socket(AF_PACKET, SOCK_RAW, htons(ETH_P_ALL));
    if (fd_ < 0) return;
    sockaddr_ll address{};
    address.sll_family = AF_PACKET;
    address.sll_protocol = htons(ETH_P_ALL);
    address.sll_ifindex = static_cast<int>(if_nametoindex("lo"));
    timeval timeout{0, 50'000};
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
    // A deep queue so a busy machine does not overflow it (FORCE: root may go
    // past rmem_max; the plain option is the fallback).
    const int queue_bytes = 32 << 20;
    if (::setsockopt(fd_, SOL_SOCKET, SO_RCVBUFFORCE, &queue_bytes, sizeof queue_bytes) != 0) {
      ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &queue_bytes, sizeof queue_bytes);
    }
    if (::bind(fd_, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0) {
      ::close(fd_);
      fd_ = -1;
      return;
    }
    thread_ = std::thread([this] {
      std::vector<char> frame(70000);
      while (!stop_) {
        const ssize_t n = ::recv(fd_, frame.data(), frame.size(), 0);
        if (n <= 0) continue;
        const std::string_view bytes(frame.data(), static_cast<std::size_t>(n));
        std::lock_guard lock(mutex_);
        for (auto& [text, seen] : watched_) {
          if (!seen && bytes.find(text) != std::string_view::npos) seen = true;
        }
      }
    });
  }
  ~LoopbackCapture() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
    if (fd_ >= 0) ::close(fd_);
  }
  LoopbackCapture(const LoopbackCapture&) = delete;
  LoopbackCapture& operator=(const LoopbackCapture&) = delete;

  [[nodiscard]] bool ok() const { return fd_ >= 0; }
  /// Frames from now on are searched for `text`.
  void watch(const std::string& text) {
    std::lock_guard lock(mutex_);
    watched_.emplace_back(text, false);
  }
  /// True once a frame since `watch(text)` held `text`.
  [[nodiscard]] bool seen(const std::string& text) {
    std::lock_guard lock(mutex_);
    return std::any_of(watched_.begin(), watched_.end(),
                       [&](const auto& entry) { return entry.first == text && entry.second; });
  }
  /// Frames the kernel dropped because the queue was full, since the last call; nullopt
  /// when the kernel does not say (then no window can be shown to be complete).
  [[nodiscard]] std::optional<unsigned> dropped_since_last_call() const {
    tpacket_stats stats{};
    socklen_t size = sizeof stats;
    if (::getsockopt(fd_, SOL_PACKET, PACKET_STATISTICS, &stats, &size) != 0) return std::nullopt;
    return stats.tp_drops;
  }
  /// Sends datagrams with a fresh sentinel to 127.0.0.1 (again every 100 ms)
  /// until the capture saw one: every frame sent before it has then been
  /// matched, or counted as dropped.
  [[nodiscard]] bool flush() {
    const std::string sentinel = "CAPTURE_SENTINEL_" + std::to_string(::getpid()) + "_" +
                                 std::to_string(++sentinels_);
    watch(sentinel);
    const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(9);  // discard
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    const auto end = std::chrono::steady_clock::now() + 10s;
    auto next_send = std::chrono::steady_clock::now();
    bool arrived = false;
    while (!arrived && std::chrono::steady_clock::now() < end) {
      if (std::chrono::steady_clock::now() >= next_send) {
        ::sendto(fd, sentinel.data(), sentinel.size(), 0, reinterpret_cast<sockaddr*>(&to),
                 sizeof to);
        next_send += 100ms;
      }
      std::this_thread::sleep_for(1ms);
      arrived = seen(sentinel);
    }
    ::close(fd);
    return arrived;
  }

 private:
  int fd_ = -1;
  int sentinels_ = 0;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  std::mutex mutex_;
  std::vector<std::pair<std::string, bool>> watched_;
};

struct WirePair {
  BusKind writer;
  BusKind reader;
};

class Encryption : public ::testing::TestWithParam<WirePair> {
 protected:
  /// Publishes a Status carrying `marker` from `writer` until `reader` got it;
  /// true when it arrived intact.
  static bool deliver(bus::Bus& writer, bus::Bus& reader, const std::string& marker) {
    std::vector<msg::Status> got;
    auto sub = reader.subscribe<msg::Status>(
        "v2x/status", QoS::reliable(), [&](const msg::Status& s, const bus::SampleInfo&) {
          if (s.node_name == marker) got.push_back(s);
        });
    auto pub = writer.advertise<msg::Status>("v2x/status", QoS::reliable());
    if (!spin_until({&reader, &writer}, [&] { return pub.status().matched >= 1; }, 30s)) return false;
    msg::Status status;
    status.node_name = marker;
    status.detail = marker + " in the detail";
    // Again every 100 ms: a writer can see the reader before the reader (its keys
    // included) is ready for it, and the first Fast DDS -> Cyclone sample can be lost
    // (docs/decisions/0003-dds-settings.md).
    auto next = std::chrono::steady_clock::now();
    const auto resend_until_received = [&] {
      if (std::chrono::steady_clock::now() >= next) {
        pub.publish(status);
        next += 100ms;
      }
      return !got.empty();
    };
    return spin_until({&reader, &writer}, resend_until_received, 15s) &&
           got.front().detail == status.detail;
  }
};

// Cross-vendor pairs talk over real UDP on loopback (a vendor delivers inside one
// process without the wire). Without security the marker is on the wire (the
// capture works); with the governance's ENCRYPT it is not, yet arrives intact.
TEST_P(Encryption, NoPlaintextOfThePayloadOnTheWire) {
  LoopbackCapture capture;
  if (!capture.ok()) GTEST_SKIP() << "no raw socket on lo (needs CAP_NET_RAW)";
  const std::string pid = std::to_string(::getpid());
  {
    // Control, on its own domain: Cyclone holds one configuration per domain.
    auto writer = open_bus(GetParam().writer, "plain_writer", open_domain());
    auto reader = open_bus(GetParam().reader, "plain_reader", open_domain());
    const std::string marker = "PLAINTEXT_MARKER_OPEN_" + pid;
    capture.watch(marker);
    ASSERT_TRUE(deliver(*writer, *reader, marker));
    ASSERT_TRUE(capture.flush());
    ASSERT_TRUE(capture.seen(marker)) << "the capture did not see an unencrypted sample";
  }
  auto writer = secured_bus(GetParam().writer, "risk");
  auto reader = secured_bus(GetParam().reader, "observer");
  // A window in which the kernel dropped frames proves nothing (the plaintext
  // could have been among them): such a window is tried again, a fresh marker
  // each time, and the test needs one window without drops.
  constexpr int kWindows = 3;
  for (int window = 1; window <= kWindows; ++window) {
    const std::string marker = "PLAINTEXT_MARKER_SECURED_" + pid + "_" + std::to_string(window);
    capture.watch(marker);
    (void)capture.dropped_since_last_call();
    ASSERT_TRUE(deliver(*writer, *reader, marker)) << "the secured sample did not arrive";
    ASSERT_TRUE(capture.flush()) << "the capture's own sentinel never came back";
    EXPECT_FALSE(capture.seen(marker)) << "the payload crossed the wire in plaintext";
    const std::optional<unsigned> dropped = capture.dropped_since_last_call();
    ASSERT_TRUE(dropped.has_value()) << "the kernel's drop count of the capture is unknown";
    if (*dropped == 0) return;
    std::cerr << "capture window " << window << " dropped " << *dropped << " frames\n";
  }
  FAIL() << "every one of " << kWindows << " capture windows dropped frames";
}

INSTANTIATE_TEST_SUITE_P(Vendors, Encryption,
                         // risk on Fast DDS, observer on Cyclone: the Cyclone side
                         // starts the handshake (see Authentication).
                         ::testing::Values(WirePair{BusKind::kFastDds, BusKind::kCyclone}),
                         [](const auto& param_info) {
                           return std::string(name_of(param_info.param.writer)) + "_to_" +
                                  name_of(param_info.param.reader);
                         });

}  // namespace
}  // namespace cooperrisk::test
