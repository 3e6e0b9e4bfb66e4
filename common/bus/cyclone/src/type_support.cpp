#include "type_support.hpp"

#include <array>
#include <stdexcept>
#include <string>

#include "conversion.hpp"

namespace cooperrisk::bus::cyclone {
namespace {

template <class T>
dds_return_t write_plain(dds_entity_t writer, const void* message, dds_time_t source_stamp,
                         ScratchArena& arena) {
  CType<T> sample{};
  to_c(*static_cast<const T*>(message), sample, arena);
  return dds_write_ts(writer, &sample, source_stamp);
}

template <class T>
PlainMessage plain_from_c(const void* c_sample) {
  auto out = std::make_unique<T>();
  from_c(*static_cast<const CType<T>*>(c_sample), *out);
  return PlainMessage(out.release(), [](void* p) { delete static_cast<T*>(p); });
}

using Table = std::array<TypeSupport, msg::kMessageTypeCount>;

Table make_table() {
  Table table{};
  msg::for_each_message_type([&table]<class T>() {
    const auto type = msg::MessageTraits<T>::type;
    const auto* descriptor = CTypeOf<T>::descriptor();
    if (msg::MessageTraits<T>::wire_name != descriptor->m_typename) {
      // Would silently stop interoperating with Fast DDS (REFERENCE.md §8).
      throw std::logic_error("Cyclone type name " + std::string(descriptor->m_typename) +
                             " differs from " + std::string(msg::MessageTraits<T>::wire_name));
    }
    table.at(static_cast<std::size_t>(type)) = {type, msg::MessageTraits<T>::wire_name, descriptor,
                                                &write_plain<T>, &plain_from_c<T>};
  });
  return table;
}

}  // namespace

const TypeSupport& type_support(msg::MessageType type) {
  static const Table table = make_table();
  return table.at(static_cast<std::size_t>(type));
}

}  // namespace cooperrisk::bus::cyclone
