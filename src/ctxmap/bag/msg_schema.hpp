#pragma once
// ROS message definitions as bags carry them: the .msg text of a type, then one block per
// dependency after a line of '=' and "MSG: pkg/Name" (MCAP's ros2msg and ros1msg schema
// encodings, rosbag2's message_definitions). Parsed into a schema that the dynamic decoder
// (cdr_dynamic.hpp) walks and that says whether a bag's type is the one a typed decoder expects.
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace ctxmap::bag {

enum class SchemaDialect { kRos2, kRos1 };

// Primitive kinds after the dialect's aliases are applied: ROS 2 byte and char are uint8; ROS 1
// byte is int8 and char uint8. kTime and kDuration are ROS 1's built-in time and duration.
enum class FieldKind {
  kBool,
  kInt8,
  kUint8,
  kInt16,
  kUint16,
  kInt32,
  kUint32,
  kInt64,
  kUint64,
  kFloat32,
  kFloat64,
  kString,
  kWString,
  kTime,
  kDuration,
  kMessage,
};

enum class ArrayKind { kNone, kFixed, kBounded, kSequence };  // x, x[N], x[<=N], x[]

struct MsgField {
  std::string name;
  FieldKind kind = FieldKind::kInt32;
  std::string type;                // kMessage: the resolved "pkg/Name"; else the spelling used
  std::uint32_t string_bound = 0;  // string<=N: N; 0 when unbounded
  ArrayKind array = ArrayKind::kNone;
  std::uint32_t array_size = 0;  // kFixed: N, kBounded: the bound
  std::string default_value;     // ROS 2 default ("1.5", "[1, 2]", "\"text\""), "" when none
  int line = 0;                  // 1-based line in the schema text
};

struct MsgConstant {
  std::string name;
  FieldKind kind = FieldKind::kInt32;
  std::string type;
  std::string value;  // as written (string constants: unquoted)
  int line = 0;
};

struct MsgDefinition {
  std::string name;  // "pkg/Name"; the root's may be "" when its type name was not given
  std::vector<MsgField> fields;
  std::vector<MsgConstant> constants;
  int line = 0;  // where its block starts
};

struct MsgSchema {
  SchemaDialect dialect = SchemaDialect::kRos2;
  std::string root;                            // key of the root type in types
  std::map<std::string, MsgDefinition> types;  // every type reached, built-ins added
  const MsgDefinition& root_definition() const { return types.at(root); }
};

// "sensor_msgs/msg/LaserScan" -> "sensor_msgs/LaserScan"; other names unchanged.
std::string normalize_type_name(std::string_view type);

// "ros2msg" or "ros1msg"; anything else throws core::Error naming it.
SchemaDialect schema_dialect(std::string_view schema_encoding);

// Parses a definition. type_name (either spelling, may be empty) names the root type and the
// package that short type names of its fields resolve in. builtin_interfaces/Time and Duration,
// and std_msgs/Header, are supplied when the text has no block for them. Malformed text throws
// core::Error "<source>:<line>: ...", the line counted in text.
MsgSchema parse_msg_schema(std::string_view text, std::string_view type_name = "",
                           SchemaDialect dialect = SchemaDialect::kRos2,
                           std::string_view source = "schema");

// Why data written by `actual` would not decode as `expected`: the first field (dotted path) whose
// name, type or array shape differs, e.g. "field ranges: float64[] in the bag, float32[]
// expected". "" when they agree in everything the wire format depends on (constants, defaults,
// comments and string/sequence bounds do not count).
std::string schema_difference(const MsgSchema& actual, const MsgSchema& expected);

// The same from texts, as an importer checks a topic: bag_schema as the bag carries it for a topic
// of type type_name, expected_definition the typed decoder's (MessageType<T>::definition()).
// source names the topic in the error thrown when bag_schema does not parse.
std::string schema_difference(std::string_view bag_schema, std::string_view expected_definition,
                              std::string_view type_name, std::string_view source,
                              SchemaDialect dialect = SchemaDialect::kRos2);
bool schema_compatible(std::string_view bag_schema, std::string_view expected_definition);

}  // namespace ctxmap::bag
