// The ros2msg/ros1msg parser: every construct of the .msg language, name resolution across MSG:
// blocks, the real schemas of the rosbag2 MCAP bags, malformed text (errors with the line), and
// the comparison an importer makes between a bag's schema and the typed decoder's.
#include "ctxmap/bag/msg_schema.hpp"

#include <gtest/gtest.h>

#include "cdr_test_bags.hpp"
#include "ctxmap/bag/cdr_dynamic.hpp"
#include "ctxmap/bag/cdr_messages.hpp"
#include "ctxmap/bag/message_types.hpp"
#include "ctxmap/core/error.hpp"
#include "ctxmap/core/rng.hpp"
#include "io/mutation.hpp"

namespace ctxmap::bag {
namespace {

const MsgField& field(const MsgSchema& s, const std::string& type, const std::string& name) {
  for (const auto& f : s.types.at(type).fields)
    if (f.name == name) return f;
  throw std::runtime_error("no field " + name);
}

TEST(MsgSchema, ParsesEveryConstruct) {
  const std::string text =
      "# leading comment\n"
      "int32 A_CONST=-5   # comment after a constant\n"
      "string GREETING=hello # world\n"
      "string QUOTED = \"a # b\"  # comment\n"
      "float64 x 1.5  # default\n"
      "uint8[16] fixed\n"
      "float32[<=8] bounded\n"
      "string<=10 short_name \"abc\"\n"
      "string<=5[<=3] names\n"
      "int64[] seq [1, 2, 3]\n"
      "geometry_msgs/msg/Point p\n"
      "Inner[2] inners\n"
      "byte b\n"
      "char c\n"
      "\n"
      "================================================================================\n"
      "MSG: geometry_msgs/Point\n"
      "float64 x\nfloat64 y\nfloat64 z\n"
      "================================================================================\n"
      "MSG: my_pkg/Inner\n"
      "bool flag true\n";
  const MsgSchema s = parse_msg_schema(text, "my_pkg/msg/Outer");
  EXPECT_EQ(s.root, "my_pkg/Outer");
  const MsgDefinition& d = s.root_definition();
  ASSERT_EQ(d.constants.size(), 3u);
  EXPECT_EQ(d.constants[0].name, "A_CONST");
  EXPECT_EQ(d.constants[0].value, "-5");
  EXPECT_EQ(d.constants[1].value, "hello");  // ROS 2 cuts the comment; ROS 1 keeps it (below)
  EXPECT_EQ(d.constants[2].value, "a # b");
  ASSERT_EQ(d.fields.size(), 10u);
  EXPECT_EQ(d.fields[0].name, "x");
  EXPECT_EQ(d.fields[0].kind, FieldKind::kFloat64);
  EXPECT_EQ(d.fields[0].default_value, "1.5");
  EXPECT_EQ(d.fields[0].line, 5);
  EXPECT_EQ(field(s, s.root, "fixed").array, ArrayKind::kFixed);
  EXPECT_EQ(field(s, s.root, "fixed").array_size, 16u);
  EXPECT_EQ(field(s, s.root, "bounded").array, ArrayKind::kBounded);
  EXPECT_EQ(field(s, s.root, "bounded").array_size, 8u);
  EXPECT_EQ(field(s, s.root, "short_name").string_bound, 10u);
  EXPECT_EQ(field(s, s.root, "short_name").default_value, "\"abc\"");
  EXPECT_EQ(field(s, s.root, "names").string_bound, 5u);
  EXPECT_EQ(field(s, s.root, "names").array_size, 3u);
  EXPECT_EQ(field(s, s.root, "seq").array, ArrayKind::kSequence);
  EXPECT_EQ(field(s, s.root, "seq").default_value, "[1, 2, 3]");
  EXPECT_EQ(field(s, s.root, "p").type, "geometry_msgs/Point");
  EXPECT_EQ(field(s, s.root, "inners").type, "my_pkg/Inner");  // short name, own package
  EXPECT_EQ(field(s, s.root, "b").kind, FieldKind::kUint8);    // ROS 2 byte = octet
  EXPECT_EQ(field(s, s.root, "c").kind, FieldKind::kUint8);
  EXPECT_EQ(field(s, "my_pkg/Inner", "flag").default_value, "true");
  EXPECT_EQ(s.types.at("geometry_msgs/Point").line, 17);
}

TEST(MsgSchema, SuppliesBuiltinsAndResolvesWithoutTypeName) {
  // No block for builtin_interfaces/Time or std_msgs/Header: their fields are known.
  const MsgSchema s = parse_msg_schema("std_msgs/Header header\nbuiltin_interfaces/Duration d\n");
  EXPECT_EQ(s.types.at("std_msgs/Header").fields.size(), 2u);
  EXPECT_EQ(s.types.at("builtin_interfaces/Time").fields[1].name, "nanosec");
  EXPECT_EQ(s.types.at("builtin_interfaces/Duration").fields[0].kind, FieldKind::kInt32);
  // Without the root's type name a short name resolves to the one block of that name.
  const MsgSchema t =
      parse_msg_schema("Inner i\n=====\nMSG: pkg/msg/Inner\nint8 v\n", "", SchemaDialect::kRos2);
  EXPECT_EQ(field(t, "", "i").type, "pkg/Inner");
}

TEST(MsgSchema, Ros1Dialect) {
  const std::string text =
      "Header header\ntime t\nduration d\nbyte b\nchar c\nstring S=x # y\n"
      "================================================================================\n"
      "MSG: std_msgs/Header\nuint32 seq\ntime stamp\nstring frame_id\n";
  const MsgSchema s = parse_msg_schema(text, "my/Msg", SchemaDialect::kRos1);
  EXPECT_EQ(field(s, "my/Msg", "header").type, "std_msgs/Header");
  EXPECT_EQ(field(s, "my/Msg", "t").kind, FieldKind::kTime);
  EXPECT_EQ(field(s, "my/Msg", "d").kind, FieldKind::kDuration);
  EXPECT_EQ(field(s, "my/Msg", "b").kind, FieldKind::kInt8);  // ROS 1 byte is signed
  EXPECT_EQ(field(s, "my/Msg", "c").kind, FieldKind::kUint8);
  EXPECT_EQ(s.root_definition().constants[0].value, "x # y");
  EXPECT_EQ(field(s, "std_msgs/Header", "seq").kind, FieldKind::kUint32);
  // ROS 1 supplies its own Header when the text has none.
  const MsgSchema t = parse_msg_schema("Header h\n", "my/Msg", SchemaDialect::kRos1);
  EXPECT_EQ(t.types.at("std_msgs/Header").fields.size(), 3u);
  EXPECT_THROW(parse_msg_schema("int32 x 5\n", "my/Msg", SchemaDialect::kRos1), core::Error);
  EXPECT_THROW(parse_msg_schema("time t\n", "my/Msg", SchemaDialect::kRos2), core::Error);
  EXPECT_EQ(schema_dialect("ros1msg"), SchemaDialect::kRos1);
  EXPECT_EQ(schema_dialect("ros2msg"), SchemaDialect::kRos2);
  EXPECT_THROW(schema_dialect("ros2idl"), core::Error);
}

struct Bad {
  const char* text;
  int line;
  const char* says;
};

TEST(MsgSchema, MalformedTextNamesTheLine) {
  const Bad cases[] = {
      {"int32 x\nfloat64\n", 2, "expected '<type> <name>'"},
      {"int32 x\nint32 2x\n", 2, "bad field name '2x'"},
      {"int32 x\nint32 x\n", 2, "defined twice"},
      {"int32[abc] x\n", 1, "bad size"},
      {"int32[<=] x\n", 1, "bad size"},
      {"int32[99999999999] x\n", 1, "bad size"},
      {"int32<=5 x\n", 1, "only strings take a bound"},
      {"in$t x\n", 1, "bad type"},
      {"# c\nfloat64 x abc\n", 2, "bad float64 value 'abc'"},
      {"bool b maybe\n", 1, "bad bool value"},
      {"int32[] a 1, 2\n", 1, "must be written [a, b, ...]"},
      {"int32[3] A=[1]\n", 1, "primitive, non-array"},
      {"int32 A=\n", 1, "has no value"},
      {"geometry_msgs/Point p 5\n", 1, "cannot have a default"},
      {"int32 x\nfoo_msgs/Missing m\n", 2, "unknown type 'foo_msgs/Missing'"},
      {"int32 x\n=====\nint32 y\n", 3, "expected 'MSG: pkg/Name'"},
      {"int32 x\nMSG: a/B\n", 2, "without the '=====' separator"},
      {"int32 x\n=====\nMSG: NoPackage\n", 3, "bad type name"},
      {"a/B b\n=====\nMSG: a/B\na/B again\n", 4, "contains itself"},
      {"x/A a\n=====\nMSG: x/A\nx/C c\n=====\nMSG: x/C\nx/A back\n", 7, "contains itself"},
      {"int32 x\n=====\n", 2, "separator at the end"},
      {"Inner i\n=====\nMSG: a/Inner\nint8 v\n=====\nMSG: b/Inner\nint8 v\n", 1, "ambiguous"},
  };
  std::string deep = "p/T0 t\n";
  for (int i = 0; i < 70; ++i)
    deep += "=====\nMSG: p/T" + std::to_string(i) + "\np/T" + std::to_string(i + 1) + " t\n";
  deep += "=====\nMSG: p/T70\nint8 x\n";
  EXPECT_THROW(parse_msg_schema(deep), core::Error);
  for (const Bad& c : cases) {
    try {
      parse_msg_schema(c.text, "", SchemaDialect::kRos2, "topic /t");
      ADD_FAILURE() << "accepted: " << c.text;
    } catch (const core::Error& e) {
      EXPECT_EQ(e.location().line, c.line) << c.text << " -> " << e.what();
      EXPECT_EQ(e.location().file, "topic /t");
      EXPECT_NE(std::string(e.what()).find(c.says), std::string::npos)
          << c.text << " -> " << e.what();
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << "one line";
    }
  }
}

TEST(MsgSchema, OwnDefinitionsParseAndAgreeWithThemselves) {
  const std::vector<std::pair<std::string_view, std::string>> defs = {
      {MessageType<LaserScan>::ros2_name, MessageType<LaserScan>::definition()},
      {MessageType<Image>::ros2_name, MessageType<Image>::definition()},
      {MessageType<CompressedImage>::ros2_name, MessageType<CompressedImage>::definition()},
      {MessageType<CameraInfo>::ros2_name, MessageType<CameraInfo>::definition()},
      {MessageType<Odometry>::ros2_name, MessageType<Odometry>::definition()},
      {MessageType<TfMessage>::ros2_name, MessageType<TfMessage>::definition()},
      {MessageType<StringMessage>::ros2_name, MessageType<StringMessage>::definition()}};
  for (const auto& [name, text] : defs) {
    const MsgSchema s = parse_msg_schema(text, name);
    EXPECT_FALSE(s.root_definition().fields.empty()) << name;
    EXPECT_EQ(schema_difference(text, text, name, "self"), "") << name;
    EXPECT_TRUE(schema_compatible(text, text)) << name;
  }
  const MsgSchema odom = parse_msg_schema(MessageType<Odometry>::definition(), "nav_msgs/Odometry");
  EXPECT_EQ(field(odom, "geometry_msgs/PoseWithCovariance", "covariance").array_size, 36u);
  EXPECT_EQ(field(odom, "geometry_msgs/Quaternion", "w").default_value, "1");
}

// A LaserScan schema as rosbag2 writes it: comments, constants-free, dependency blocks with their
// own comments, short names.
const char* kRealLikeScan =
    "# Single scan from a planar laser range-finder\n"
    "std_msgs/Header header # timestamp in the header is the acquisition time\n"
    "float32 angle_min            # start angle of the scan [rad]\n"
    "float32 angle_max\nfloat32 angle_increment\nfloat32 time_increment\nfloat32 scan_time\n"
    "float32 range_min\nfloat32 range_max\n"
    "float32[] ranges             # range data [m]\n"
    "float32[] intensities\n"
    "================================================================================\n"
    "MSG: std_msgs/Header\n# Standard metadata\nbuiltin_interfaces/Time stamp\nstring frame_id\n"
    "================================================================================\n"
    "MSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n";

TEST(MsgSchema, DifferenceFromTheTypedDecoder) {
  const std::string& scan = MessageType<LaserScan>::definition();
  const char* type = "sensor_msgs/msg/LaserScan";
  EXPECT_EQ(schema_difference(kRealLikeScan, scan, type, "topic /scan"), "");
  std::string wrong = kRealLikeScan;
  wrong.replace(wrong.find("float32[] ranges"), 16, "float64[] ranges");
  EXPECT_EQ(schema_difference(wrong, scan, type, "topic /scan"),
            "field ranges: float64[] in the bag, float32[] expected");
  wrong = kRealLikeScan;
  wrong.replace(wrong.find("float32[] intensities"), 21, "");
  EXPECT_EQ(schema_difference(wrong, scan, type, "topic /scan"),
            "field intensities missing in the bag");
  wrong = kRealLikeScan;
  wrong.replace(wrong.find("int32 sec"), 9, "uint32 sec");
  EXPECT_EQ(schema_difference(wrong, scan, type, "topic /scan"),
            "field header.stamp.sec: uint32 in the bag, int32 expected");
  wrong = kRealLikeScan;
  wrong.replace(wrong.find("float32 angle_max"), 17, "float32 angle_maximum");
  EXPECT_EQ(schema_difference(wrong, scan, type, "topic /scan"),
            "field 3 is angle_maximum in the bag, angle_max expected");
  std::string odom = MessageType<Odometry>::definition();
  odom.replace(odom.find("float64[36] covariance"), 22, "float64[9] covariance");
  EXPECT_EQ(schema_difference(odom, MessageType<Odometry>::definition(), "nav_msgs/Odometry", "t"),
            "field pose.covariance: float64[9] in the bag, float64[36] expected");
  EXPECT_FALSE(schema_compatible(MessageType<Image>::definition(), scan));
  // A schema that does not parse is the bag's error, naming the topic and line.
  try {
    schema_difference("std_msgs/Header header\nfloat32 angle_min\nfloat32[x] ranges\n", scan, type,
                      "topic /scan");
    ADD_FAILURE();
  } catch (const core::Error& e) {
    EXPECT_EQ(std::string(e.what()), "topic /scan:3: bad size in type 'float32[x]'");
  }
}

TEST(MsgSchema, RealMcapSchemas) {
  const auto dir = test::rosbag2_data();
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "no real bags in " << dir;
  std::map<std::string, test::McapSchema> all;
  for (const char* f : {"cdr_test_mcap/cdr_test_0.mcap", "talker_mcap/talker.mcap",
                        "only_topics_mcap/only_topics.mcap"})
    all.merge(test::read_mcap_schemas(dir / f));
  ASSERT_EQ(all.size(), 6u);
  for (const auto& [name, schema] : all) {
    SCOPED_TRACE(name);
    ASSERT_EQ(schema.encoding, "ros2msg");
    EXPECT_NO_THROW(parse_msg_schema(schema.data, name, SchemaDialect::kRos2, name));
  }
  const MsgSchema arrays =
      parse_msg_schema(all["test_msgs/msg/Arrays"].data, "test_msgs/msg/Arrays");
  EXPECT_EQ(arrays.root_definition().fields.size(), 32u);
  EXPECT_EQ(field(arrays, arrays.root, "basic_types_values").type, "test_msgs/BasicTypes");
  EXPECT_EQ(field(arrays, arrays.root, "int64_values_default").default_value,
            "[0, 9223372036854775807, -9223372036854775808]");
  EXPECT_EQ(arrays.types.at("test_msgs/Constants").constants.size(), 13u);
  EXPECT_EQ(arrays.types.at("test_msgs/Constants").fields.size(), 0u);
  EXPECT_EQ(field(arrays, "test_msgs/Defaults", "int8_value").default_value, "-50");
  const MsgSchema log =
      parse_msg_schema(all["rcl_interfaces/msg/Log"].data, "rcl_interfaces/msg/Log");
  EXPECT_EQ(log.root_definition().constants.size(), 5u);
  EXPECT_EQ(log.root_definition().fields.size(), 7u);
  const MsgSchema events = parse_msg_schema(all["rcl_interfaces/msg/ParameterEvent"].data,
                                            "rcl_interfaces/msg/ParameterEvent");
  EXPECT_EQ(field(events, events.root, "new_parameters").type, "rcl_interfaces/Parameter");
  EXPECT_EQ(field(events, "rcl_interfaces/Parameter", "value").type,
            "rcl_interfaces/ParameterValue");
  EXPECT_EQ(events.types.at("rcl_interfaces/ParameterValue").fields.size(), 10u);
  EXPECT_EQ(
      schema_difference(all["std_msgs/msg/String"].data, MessageType<StringMessage>::definition(),
                        "std_msgs/msg/String", "topic /topic"),
      "");
}

// Mutated definitions either parse or throw core::Error; what parses is then used to decode a valid
// payload and compared with the original, which again may only throw core::Error.
TEST(MsgSchemaFuzz, MutatedDefinitionsOnlyThrowCoreError) {
  struct Source {
    std::string type;
    std::string text;
    std::vector<std::uint8_t> payload;
  };
  std::vector<Source> sources = {
      {"sensor_msgs/LaserScan", MessageType<LaserScan>::definition(), cdr::encode(LaserScan{})},
      {"sensor_msgs/CameraInfo", MessageType<CameraInfo>::definition(), cdr::encode(CameraInfo{})},
      {"nav_msgs/Odometry", MessageType<Odometry>::definition(), cdr::encode(Odometry{})},
      {"tf2_msgs/TFMessage", MessageType<TfMessage>::definition(), cdr::encode(TfMessage{})},
      {"sensor_msgs/LaserScan", kRealLikeScan, cdr::encode(LaserScan{})}};
  const auto dir = test::rosbag2_data();
  if (std::filesystem::exists(dir)) {
    auto mcap = test::read_mcap_schemas(dir / "cdr_test_mcap/cdr_test_0.mcap");
    const auto messages = test::read_db3(dir / "cdr_test_db3/cdr_test_0.db3");
    sources.push_back({"test_msgs/Arrays", mcap["test_msgs/msg/Arrays"].data, messages.at(1).data});
    for (auto& [name, schema] : test::read_mcap_schemas(dir / "talker_mcap/talker.mcap"))
      sources.push_back({name, schema.data, cdr::encode(StringMessage{"x"})});
  }
  core::Rng rng(4242);
  int parsed = 0, rejected = 0;
  for (int it = 0; it < 1200; ++it) {
    const Source& src = sources[static_cast<std::size_t>(it) % sources.size()];
    const std::string text = io::test::mutate(src.text, rng);
    try {
      const MsgSchema s = parse_msg_schema(text, src.type, SchemaDialect::kRos2, "fuzz");
      ++parsed;
      schema_difference(s, parse_msg_schema(src.text, src.type));
      decode_cdr(s, src.payload);
    } catch (const core::Error&) {
      ++rejected;
    } catch (const std::exception& e) {
      ADD_FAILURE() << src.type << " iteration " << it << ": non-core exception: " << e.what();
    }
  }
  EXPECT_GT(parsed, 100);  // the mutations must not all die in the parser
  EXPECT_GT(rejected, 100);
}

}  // namespace
}  // namespace ctxmap::bag
