// libFuzzer: the validation every bus runs on every received sample (msg::validate). The
// first byte picks the message type; the rest fills its fields in field-table order
// (numbers from raw bytes, so NaN, infinities and extremes occur; lists of up to 16
// elements; strings of up to 64 bytes; enums from any underlying value). Validation must
// answer "valid" or one message naming the field, never crash.
#include <fuzzer/FuzzedDataProvider.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include "cooperrisk/msg/validate.hpp"
#include "cooperrisk/msg/visit.hpp"

namespace {

using namespace cooperrisk;

template <class T>
struct IsVector : std::false_type {};
template <class T, class A>
struct IsVector<std::vector<T, A>> : std::true_type {};
template <class T>
struct IsArray : std::false_type {};
template <class T, std::size_t N>
struct IsArray<std::array<T, N>> : std::true_type {};

template <class F>
void fill(FuzzedDataProvider& in, F& field) {
  if constexpr (std::is_same_v<F, bool>) {
    field = in.ConsumeBool();
  } else if constexpr (std::is_enum_v<F>) {
    field = static_cast<F>(in.ConsumeIntegral<std::underlying_type_t<F>>());
  } else if constexpr (std::is_floating_point_v<F>) {
    // Raw bytes: every bit pattern, NaN and infinity included.
    const auto bytes = in.ConsumeBytes<std::uint8_t>(sizeof(F));
    F value{};
    if (!bytes.empty()) std::memcpy(&value, bytes.data(), std::min(bytes.size(), sizeof(F)));
    field = value;
  } else if constexpr (std::is_integral_v<F>) {
    field = in.ConsumeIntegral<F>();
  } else if constexpr (std::is_same_v<F, std::string>) {
    field = in.ConsumeRandomLengthString(64);
  } else if constexpr (IsVector<F>::value) {
    field.resize(in.ConsumeIntegralInRange<std::size_t>(0, 16));
    for (auto& element : field) {
      if constexpr (std::is_same_v<typename F::value_type, bool>) {
        element = in.ConsumeBool();
      } else {
        fill(in, element);
      }
    }
  } else if constexpr (IsArray<F>::value) {
    for (auto& element : field) fill(in, element);
  } else {
    static_assert(msg::Reflected<F>, "a message field type the fuzzer cannot fill");
    msg::visit_fields(field, [&](const char*, auto& member) { fill(in, member); });
  }
}

template <class T>
void check(FuzzedDataProvider& in) {
  T message{};
  fill(in, message);
  (void)msg::validate(message);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  switch (in.ConsumeIntegralInRange<int>(0, 8)) {
    case 0: check<msg::AgentInfo>(in); break;
    case 1: check<msg::DetectionFrame>(in); break;
    case 2: check<msg::FusedObjects>(in); break;
    case 3: check<msg::PredictionSet>(in); break;
    case 4: check<msg::RiskMap>(in); break;
    case 5: check<msg::Plan>(in); break;
    case 6: check<msg::Status>(in); break;
    case 7: check<msg::Clock>(in); break;
    default: check<msg::GroundTruth>(in); break;
  }
  return 0;
}
