// The dynamic decoder: payloads of the typed encoders decoded by their own definitions, and the
// real rosbag2 bags (a real writer: rclcpp and Fast-CDR) decoded by schemas written here from the
// test_msgs / std_msgs / rcl_interfaces field lists, compared with the values the rosbag2 tests
// publish into them (test_msgs fixtures, rosbag2's play end-to-end test, the demo talker).
#include "ctxmap/bag/cdr_dynamic.hpp"

#include <gtest/gtest.h>

#include "cdr_test_bags.hpp"
#include "ctxmap/bag/cdr_messages.hpp"
#include "ctxmap/bag/cdr_writer.hpp"
#include "ctxmap/bag/message_types.hpp"
#include "ctxmap/core/error.hpp"

namespace ctxmap::bag {

LaserScan sample_scan();
CameraInfo sample_camera_info();
Odometry sample_odometry();
TfMessage sample_tf();
Image sample_image();

namespace {

using nlohmann::json;
using Bytes = std::vector<std::uint8_t>;

template <class T>
json dynamic(const T& message, std::size_t* consumed = nullptr) {
  const MsgSchema s = parse_msg_schema(MessageType<T>::definition(), MessageType<T>::ros2_name);
  return decode_cdr(s, cdr::encode(message), consumed);
}

TEST(CdrDynamic, DecodesTypedPayloadsByTheirDefinitions) {
  const LaserScan scan = sample_scan();
  std::size_t consumed = 0;
  const json j = dynamic(scan, &consumed);
  EXPECT_EQ(consumed, cdr::encode(scan).size());
  EXPECT_EQ(j["header"]["stamp"]["sec"], 1'700'000'000);
  EXPECT_EQ(j["header"]["stamp"]["nanosec"], 123'456'789);
  EXPECT_EQ(j["header"]["frame_id"], "laser_front");
  EXPECT_EQ(j["angle_increment"].get<float>(), scan.angle_increment);
  EXPECT_EQ(j["ranges"].get<std::vector<float>>(), scan.ranges);
  EXPECT_EQ(j["intensities"].get<std::vector<float>>(), scan.intensities);

  const json cam = dynamic(sample_camera_info());
  EXPECT_EQ(cam["distortion_model"], "rational_polynomial");
  EXPECT_EQ(cam["d"].size(), 8u);
  EXPECT_EQ(cam["k"][8], 108.0);
  EXPECT_EQ(cam["p"][11], 211.0);
  EXPECT_EQ(cam["binning_y"], 2);
  EXPECT_EQ(cam["roi"]["width"], 40);
  EXPECT_EQ(cam["roi"]["do_rectify"], true);

  const json odom = dynamic(sample_odometry());
  EXPECT_EQ(odom["child_frame_id"], "base_link");
  EXPECT_EQ(odom["pose"]["pose"]["position"]["y"], -2.5);
  EXPECT_EQ(odom["pose"]["pose"]["orientation"]["w"], 0.92387953251128674);
  EXPECT_EQ(odom["pose"]["covariance"][35], 0.01 * 35);
  EXPECT_EQ(odom["twist"]["twist"]["angular"]["z"], -0.2);
  EXPECT_EQ(odom["twist"]["covariance"][1], -0.02);

  const json tf = dynamic(sample_tf());
  ASSERT_EQ(tf["transforms"].size(), 2u);
  EXPECT_EQ(tf["transforms"][1]["child_frame_id"], "odom");
  EXPECT_EQ(tf["transforms"][1]["header"]["frame_id"], "map");
  EXPECT_EQ(tf["transforms"][0]["transform"]["translation"]["z"], 0.3);
  EXPECT_EQ(tf["transforms"][0]["transform"]["rotation"]["z"], 1.0);

  const json image = dynamic(sample_image());
  EXPECT_EQ(image["encoding"], "rgb8");
  EXPECT_EQ(image["step"], 9);
  EXPECT_EQ(image["data"].get<Bytes>(), sample_image().data);
}

TEST(CdrDynamic, BigEndianAndRos1Time) {
  const MsgSchema s =
      parse_msg_schema("time t\nduration d\nint16[2] v\n", "my/Msg", SchemaDialect::kRos1);
  cdr::Writer w(cdr::ByteOrder::kBig);
  w.u32(7);
  w.u32(8);
  w.i32(-1);
  w.i32(-2);
  w.write<std::int16_t>(-300);
  w.write<std::int16_t>(300);
  const json j = decode_cdr(s, w.take());
  EXPECT_EQ(j["t"]["sec"], 7);
  EXPECT_EQ(j["t"]["nsec"], 8);
  EXPECT_EQ(j["d"]["nsec"], -2);
  EXPECT_EQ(j["v"], json::parse("[-300, 300]"));
}

TEST(CdrDynamic, BadPayloadsThrowCoreError) {
  const MsgSchema s = parse_msg_schema("uint8[] a\nstring<=3[<=2] b\nint64[1000000] c\n", "my/M");
  cdr::Writer ok;
  ok.sequence_count(1);
  ok.u8(9);
  ok.sequence_count(0);
  const Bytes valid = ok.take();
  EXPECT_THROW(decode_cdr(s, valid), core::Error);  // the fixed array is not there
  const MsgSchema small = parse_msg_schema("uint8[] a\nstring<=3[<=2] b\n", "my/M");
  EXPECT_EQ(decode_cdr(small, valid)["a"], json::parse("[9]"));
  Bytes big_count = valid;
  big_count[4] = 0xff;  // a count of 255 with one byte left
  EXPECT_THROW(decode_cdr(small, big_count), core::Error);
  cdr::Writer over;
  over.sequence_count(0);
  over.sequence_count(3);  // beyond the bound 2
  for (int i = 0; i < 3; ++i) over.string("x");
  try {
    decode_cdr(small, over.take());
    ADD_FAILURE();
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("field b: sequence of 3 elements exceeds its bound 2"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(decode_cdr(small, Bytes{}), core::Error);
  EXPECT_THROW(decode_cdr(small, Bytes{0x00, 0x0b, 0, 0, 0, 0, 0, 0}), core::Error);
  const MsgSchema ws = parse_msg_schema("wstring w\n", "my/W");
  EXPECT_THROW(decode_cdr(ws, Bytes{0, 1, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0}), core::Error);
}

// test_msgs as the cdr_test bags were recorded (April 2020), from the package's field lists.
constexpr const char* kBasicTypes =
    "bool bool_value\nbyte byte_value\nchar char_value\nfloat32 float32_value\n"
    "float64 float64_value\nint8 int8_value\nuint8 uint8_value\nint16 int16_value\n"
    "uint16 uint16_value\nint32 int32_value\nuint32 uint32_value\nint64 int64_value\n"
    "uint64 uint64_value\n";

std::string arrays_schema() {
  std::string s =
      "bool[3] bool_values\nbyte[3] byte_values\nchar[3] char_values\n"
      "float32[3] float32_values\nfloat64[3] float64_values\nint8[3] int8_values\n"
      "uint8[3] uint8_values\nint16[3] int16_values\nuint16[3] uint16_values\n"
      "int32[3] int32_values\nuint32[3] uint32_values\nint64[3] int64_values\n"
      "uint64[3] uint64_values\nstring[3] string_values\nBasicTypes[3] basic_types_values\n"
      "Constants[3] constants_values\nDefaults[3] defaults_values\n";
  for (const char* t : {"bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16",
                        "uint16", "int32", "uint32", "int64", "uint64", "string"})
    s += std::string(t) + "[3] " + t + "_values_default\n";
  s += "int32 alignment_check\n";
  s += "=====\nMSG: test_msgs/BasicTypes\n" + std::string(kBasicTypes);
  s += "=====\nMSG: test_msgs/Constants\nint32 INT32_CONST=-30000\n";  // constants only
  s += "=====\nMSG: test_msgs/Defaults\n" + std::string(kBasicTypes);
  return s;
}

void expect_basic_types_zero(const json& b, const std::string& where) {
  for (const auto& [key, value] : b.items()) {
    if (value.is_boolean())
      EXPECT_FALSE(value.get<bool>()) << where << "." << key;
    else
      EXPECT_EQ(value.get<double>(), 0.0) << where << "." << key;
  }
}

void expect_arrays_message(const json& m) {
  // rosbag2's play end-to-end test publishes these two fields and checks them on playback.
  EXPECT_EQ(m["bool_values"], json::parse("[true, false, true]"));
  EXPECT_EQ(m["string_values"],
            json::parse(R"(["Complex Hello1", "Complex Hello2", "Complex Hello3"])"));
  EXPECT_EQ(m["float64_values"], json::parse("[0.0, 0.0, 0.0]"));
  EXPECT_EQ(m["uint64_values"], json::parse("[0, 0, 0]"));
  for (int i = 0; i < 3; ++i) expect_basic_types_zero(m["basic_types_values"][i], "basic");
  // The Defaults messages and the *_values_default arrays hold the defaults their .msg states.
  const json& d = m["defaults_values"][2];
  EXPECT_EQ(d["bool_value"], true);
  EXPECT_EQ(d["byte_value"], 50);
  EXPECT_EQ(d["char_value"], 100);
  EXPECT_EQ(d["float32_value"], 1.125);
  EXPECT_EQ(d["int8_value"], -50);
  EXPECT_EQ(d["uint8_value"], 200);
  EXPECT_EQ(d["int16_value"], -1000);
  EXPECT_EQ(d["uint16_value"], 2000);
  EXPECT_EQ(d["int32_value"], -30000);
  EXPECT_EQ(d["uint32_value"], 60000);
  EXPECT_EQ(d["int64_value"], -40000000);
  EXPECT_EQ(d["uint64_value"], 50000000);
  EXPECT_EQ(m["bool_values_default"], json::parse("[false, true, false]"));
  EXPECT_EQ(m["float32_values_default"], json::parse("[1.125, 0.0, -1.125]"));
  EXPECT_EQ(m["float64_values_default"], json::parse("[3.1415, 0.0, -3.1415]"));
  EXPECT_EQ(m["int8_values_default"], json::parse("[0, 127, -128]"));
  EXPECT_EQ(m["uint16_values_default"], json::parse("[0, 1, 65535]"));
  EXPECT_EQ(m["int32_values_default"], json::parse("[0, 2147483647, -2147483648]"));
  EXPECT_EQ(m["uint32_values_default"], json::parse("[0, 1, 4294967295]"));
  EXPECT_EQ(m["int64_values_default"],
            json::parse("[0, 9223372036854775807, -9223372036854775808]"));
  EXPECT_EQ(m["uint64_values_default"], json::parse("[0, 1, 18446744073709551615]"));
  EXPECT_EQ(m["string_values_default"], json::parse(R"(["", "max value", "min value"])"));
  EXPECT_EQ(m["alignment_check"], 0);
}

TEST(CdrDynamic, RealCdrTestBag) {
  const auto dir = test::rosbag2_data();
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "no real bags in " << dir;
  const auto messages = test::read_db3(dir / "cdr_test_db3/cdr_test_0.db3");
  ASSERT_EQ(messages.size(), 7u);
  const MsgSchema basic = parse_msg_schema(kBasicTypes, "test_msgs/msg/BasicTypes");
  const MsgSchema arrays = parse_msg_schema(arrays_schema(), "test_msgs/msg/Arrays");
  // The MCAP twin's own schema, an independent text, must decode the same values.
  const auto mcap = test::read_mcap_schemas(dir / "cdr_test_mcap/cdr_test_0.mcap");
  const MsgSchema arrays_mcap =
      parse_msg_schema(mcap.at("test_msgs/msg/Arrays").data, "test_msgs/msg/Arrays");
  int n_basic = 0, n_arrays = 0;
  for (const auto& m : messages) {
    SCOPED_TRACE(m.topic);
    std::size_t consumed = 0;
    if (m.type == "test_msgs/msg/BasicTypes") {
      ++n_basic;
      const json j = decode_cdr(basic, m.data, &consumed);
      EXPECT_EQ(j["int32_value"], 123);  // rosbag2's play test expects 123 in every message
      json rest = j;
      rest.erase("int32_value");
      expect_basic_types_zero(rest, "BasicTypes");
    } else {
      ASSERT_EQ(m.type, "test_msgs/msg/Arrays");
      ++n_arrays;
      const json j = decode_cdr(arrays, m.data, &consumed);
      expect_arrays_message(j);
      EXPECT_EQ(decode_cdr(arrays_mcap, m.data), j);
    }
    EXPECT_EQ(consumed, m.data.size()) << "every byte read, none past the end";
  }
  EXPECT_EQ(n_basic, 3);
  EXPECT_EQ(n_arrays, 4);
}

TEST(CdrDynamic, RealTalkerBag) {
  const auto dir = test::rosbag2_data();
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "no real bags in " << dir;
  const auto messages = test::read_db3(dir / "talker_db3/talker.db3");
  ASSERT_EQ(messages.size(), 20u);
  const MsgSchema log = parse_msg_schema(
      "byte INFO=20\nbuiltin_interfaces/Time stamp\nuint8 level\nstring name\nstring msg\n"
      "string file\nstring function\nuint32 line\n",
      "rcl_interfaces/msg/Log");
  const MsgSchema str =
      parse_msg_schema(MessageType<StringMessage>::definition(), "std_msgs/String");
  int n_string = 0, n_log = 0;
  for (const auto& m : messages) {
    std::size_t consumed = 0;
    if (m.topic == "/topic") {
      ASSERT_EQ(m.type, "std_msgs/msg/String");
      const std::string expected = "Hello, world! " + std::to_string(n_string++);
      EXPECT_EQ(decode_cdr(str, m.data, &consumed)["data"], expected);
      StringMessage typed;
      cdr::decode(m.data, typed);
      EXPECT_EQ(typed.data, expected);
    } else {
      ASSERT_EQ(m.topic, "/rosout");
      const json j = decode_cdr(log, m.data, &consumed);
      EXPECT_EQ(j["level"], 20);
      EXPECT_EQ(j["name"], "minimal_publisher");
      EXPECT_EQ(j["msg"], "Publishing: 'Hello, world! " + std::to_string(n_log++) + "'");
      EXPECT_EQ(j["function"], "operator()");
      EXPECT_EQ(j["line"], 38);
      EXPECT_NE(j["file"].get<std::string>().find("minimal_publisher/lambda.cpp"),
                std::string::npos);
      // The log stamp is when the node published, within a second before the bag's receipt.
      const std::int64_t stamp = j["stamp"]["sec"].get<std::int64_t>() * 1'000'000'000 +
                                 j["stamp"]["nanosec"].get<std::int64_t>();
      EXPECT_LE(stamp, m.timestamp);
      EXPECT_GT(stamp, m.timestamp - 1'000'000'000);
    }
    EXPECT_EQ(consumed, m.data.size());
  }
  EXPECT_EQ(n_string, 10);
  EXPECT_EQ(n_log, 10);
}

}  // namespace
}  // namespace ctxmap::bag
