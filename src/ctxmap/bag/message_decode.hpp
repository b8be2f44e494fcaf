#pragma once
// Decodes a payload by the encoding of the topic it came from.
#include "ctxmap/bag/bag.hpp"
#include "ctxmap/bag/cdr_messages.hpp"
#include "ctxmap/bag/ros1_messages.hpp"

namespace ctxmap::bag {

template <class T>
T decode_message(const TopicInfo& topic, std::span<const std::uint8_t> payload) {
  T out;
  if (topic.encoding == Encoding::kRos1)
    ros1::decode(payload.data(), payload.size(), out);
  else
    cdr::decode(payload, out);
  return out;
}

}  // namespace ctxmap::bag
