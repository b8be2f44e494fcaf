#pragma once
// Decoding any CDR payload by its parsed message definition (msg_schema.hpp) into a generic value
// tree: an object per message (fields in definition order), an array per array or sequence,
// numbers (int64/uint64 exact), booleans and strings. ROS 1 time and duration become
// {"sec", "nsec"} objects. For bags of types ctxmap has no struct for (bag info, tests); the typed
// decoders of cdr_messages.hpp are the fast path.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <span>

#include "ctxmap/bag/msg_schema.hpp"

namespace ctxmap::bag {

// Throws core::Error naming the type, the offset and the field when the payload is shorter than
// the schema says, states a count beyond the bytes left or above a sequence's bound, has an
// unknown encapsulation, or holds a wstring (not supported). consumed, when given, receives the
// offset after the last field (a payload may carry trailing bytes, which are ignored).
nlohmann::json decode_cdr(const MsgSchema& schema, std::span<const std::uint8_t> payload,
                          std::size_t* consumed = nullptr);

}  // namespace ctxmap::bag
