#pragma once
// Test helper: publishes raw CDR payloads on a DDS topic, bypassing every bus, so
// tests can feed malformed or hostile samples to Fast DDS and Cyclone readers
// (a RiskMap whose cells_f32 declares 10^9 elements, a truncated sample...).
//
// It owns its own Fast DDS participant, UDPv4 only (no shared memory, so readers
// of another vendor in the same process receive it too), and one reliable,
// volatile, KEEP_LAST(10) writer. No Fast DDS header is included here.

#include <chrono>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

namespace cooperrisk::test {

class RawFastDdsWriter {
 public:
  struct Options {
    std::uint32_t domain_id = 0;
    std::string topic;      ///< e.g. "v2x/risk_map"
    std::string type_name;  ///< scoped wire type name, e.g. "v2x::RiskMap"
    /// Keyed types must be matched as keyed (DDS does not match a keyed reader with
    /// a keyless writer). The key is taken as the leading CDR string of the payload
    /// (every keyed type of idl/cooperrisk.idl starts with its string key) and
    /// sent as the standard MD5 key hash; a payload too short for it gets hash 0.
    bool keyed = true;
    /// Multicast discovery; when false, announces by unicast to this host.
    bool multicast = true;
  };

  /// Creates the participant, topic and writer. Throws std::runtime_error when
  /// Fast DDS refuses any of them.
  explicit RawFastDdsWriter(const Options& options);
  ~RawFastDdsWriter();
  RawFastDdsWriter(const RawFastDdsWriter&) = delete;
  RawFastDdsWriter& operator=(const RawFastDdsWriter&) = delete;

  /// Writes `payload` as is: it must start with the 4-byte encapsulation header
  /// (00 01 00 00 for little-endian CDR). Returns false when the write failed.
  bool write(const std::vector<std::uint8_t>& payload);

  /// Waits until at least `count` readers are matched; false on timeout.
  [[nodiscard]] bool wait_for_matched(std::uint32_t count, std::chrono::milliseconds timeout);

  /// Readers currently matched.
  [[nodiscard]] std::uint32_t matched() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Builds little-endian XCDR1 payloads by hand (with the encapsulation header),
/// aligning every primitive to its size relative to the end of the header.
class CdrBuilder {
 public:
  CdrBuilder() : bytes_{0x00, 0x01, 0x00, 0x00} {}

  CdrBuilder& u8(std::uint8_t v) { return put(v); }
  CdrBuilder& boolean(bool v) { return put(static_cast<std::uint8_t>(v ? 1 : 0)); }
  CdrBuilder& u16(std::uint16_t v) { return put(v); }
  CdrBuilder& u32(std::uint32_t v) { return put(v); }
  CdrBuilder& i64(std::int64_t v) { return put(v); }
  CdrBuilder& u64(std::uint64_t v) { return put(v); }
  CdrBuilder& f32(float v) { return put(v); }
  CdrBuilder& f64(double v) { return put(v); }
  /// A CDR string: length including the terminating NUL, the characters, NUL.
  CdrBuilder& string(const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size() + 1));
    bytes_.insert(bytes_.end(), s.begin(), s.end());
    bytes_.push_back(0);
    return *this;
  }
  /// Raw bytes, unaligned (for truncated or garbage tails).
  CdrBuilder& raw(const std::vector<std::uint8_t>& b) {
    bytes_.insert(bytes_.end(), b.begin(), b.end());
    return *this;
  }
  [[nodiscard]] const std::vector<std::uint8_t>& bytes() const { return bytes_; }

 private:
  template <class V>
  CdrBuilder& put(V v) {
    while ((bytes_.size() - 4) % sizeof(V) != 0) bytes_.push_back(0);
    const auto at = bytes_.size();
    bytes_.resize(at + sizeof(V));
    std::memcpy(bytes_.data() + at, &v, sizeof(V));  // this host is little-endian
    return *this;
  }
  std::vector<std::uint8_t> bytes_;
};

}  // namespace cooperrisk::test
