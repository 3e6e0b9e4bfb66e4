#include <stdexcept>

#include "checked_type.hpp"
#include "wire_types.hpp"

namespace cooperrisk::bus::fastdds {

eprosima::fastdds::dds::TypeSupport make_type_support(msg::MessageType type) {
  eprosima::fastdds::dds::TypeSupport support;
  msg::for_each_message_type([&]<class T>() {
    if (msg::MessageTraits<T>::type == type) {
      support.reset(new CheckedPubSubType<typename WireTraits<T>::PubSub>());
    }
  });
  if (support.empty()) throw std::logic_error("Fast DDS bus: message type without a wire type");
  // A type that publishes a TypeObject stops interoperating with Cyclone
  // (REFERENCE.md §8): both must be off before register_type.
  support->auto_fill_type_object(false);
  support->auto_fill_type_information(false);
  return support;
}

}  // namespace cooperrisk::bus::fastdds
