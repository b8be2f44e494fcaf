// Random corruption of valid payloads of every typed decoder: decoding may fail, but only ever with
// core::Error; another exception type, a crash or an out-of-bounds read (under sanitizers) is a
// bug.
#include <gtest/gtest.h>

#include <functional>

#include "cdr_test_bags.hpp"
#include "ctxmap/bag/cdr_dynamic.hpp"
#include "ctxmap/bag/cdr_messages.hpp"
#include "ctxmap/bag/message_types.hpp"
#include "ctxmap/core/error.hpp"
#include "ctxmap/core/rng.hpp"
#include "io/mutation.hpp"

namespace ctxmap::bag {

LaserScan sample_scan();
Image sample_image();
CompressedImage sample_compressed();
CameraInfo sample_camera_info();
Odometry sample_odometry();
TfMessage sample_tf();
StringMessage sample_string();

namespace {

using Bytes = std::vector<std::uint8_t>;
using Decoder = std::function<void(const Bytes&)>;

template <class T>
Decoder decoder() {
  return [](const Bytes& b) {
    T out;
    cdr::decode(b, out);
  };
}

// The dynamic decoder by T's own definition.
template <class T>
Decoder dynamic_decoder() {
  auto schema = std::make_shared<MsgSchema>(
      parse_msg_schema(MessageType<T>::definition(), MessageType<T>::ros2_name));
  return [schema](const Bytes& b) { decode_cdr(*schema, b); };
}

template <class T>
void only_core_errors(const Decoder& decode, const T& valid, const char* name, core::Rng& rng,
                      int iterations, int& errors) {
  for (int it = 0; it < iterations; ++it) {
    const std::string s = io::test::mutate(std::string(valid.begin(), valid.end()), rng);
    try {
      decode(Bytes(s.begin(), s.end()));
    } catch (const core::Error&) {
      ++errors;
    } catch (const std::exception& e) {
      ADD_FAILURE() << name << " iteration " << it << ": non-core exception: " << e.what();
    }
  }
}

struct Case {
  const char* name;
  Bytes valid;
  Decoder decode;
};

std::vector<Case> cases() {
  return {{"LaserScan", cdr::encode(sample_scan()), decoder<LaserScan>()},
          {"Image", cdr::encode(sample_image()), decoder<Image>()},
          {"CompressedImage", cdr::encode(sample_compressed()), decoder<CompressedImage>()},
          {"CameraInfo", cdr::encode(sample_camera_info()), decoder<CameraInfo>()},
          {"Odometry", cdr::encode(sample_odometry()), decoder<Odometry>()},
          {"TfMessage", cdr::encode(sample_tf()), decoder<TfMessage>()},
          {"StringMessage", cdr::encode(sample_string()), decoder<StringMessage>()}};
}

TEST(CdrFuzz, MutatedPayloadsOnlyThrowCoreError) {
  core::Rng rng(20261216);
  int errors = 0;
  const auto all = cases();
  for (const Case& c : all) only_core_errors(c.decode, c.valid, c.name, rng, 200, errors);
  // Most mutations (truncations, shifted counts) must be caught rather than silently accepted.
  EXPECT_GT(errors, 200 * static_cast<int>(all.size()) / 5);
}

TEST(CdrFuzz, DynamicDecoderOnlyThrowsCoreError) {
  core::Rng rng(77);
  int errors = 0;
  const std::vector<Decoder> dynamic = {
      dynamic_decoder<LaserScan>(),       dynamic_decoder<Image>(),
      dynamic_decoder<CompressedImage>(), dynamic_decoder<CameraInfo>(),
      dynamic_decoder<Odometry>(),        dynamic_decoder<TfMessage>(),
      dynamic_decoder<StringMessage>()};
  const auto all = cases();
  for (std::size_t i = 0; i < all.size(); ++i)
    only_core_errors(dynamic[i], all[i].valid, all[i].name, rng, 150, errors);
  // A real writer's payload with every primitive kind and nested arrays, when the data is here.
  const auto dir = test::rosbag2_data();
  if (std::filesystem::exists(dir)) {
    const auto mcap = test::read_mcap_schemas(dir / "cdr_test_mcap/cdr_test_0.mcap");
    auto schema = std::make_shared<MsgSchema>(
        parse_msg_schema(mcap.at("test_msgs/msg/Arrays").data, "test_msgs/msg/Arrays"));
    const auto messages = test::read_db3(dir / "cdr_test_db3/cdr_test_0.db3");
    const Bytes& arrays = messages.at(1).data;
    only_core_errors([schema](const Bytes& b) { decode_cdr(*schema, b); }, arrays, "Arrays", rng,
                     300, errors);
  }
  EXPECT_GT(errors, 100);
}

TEST(CdrFuzz, EveryTruncationIsAnError) {
  for (const Case& c : cases()) {
    for (std::size_t n = 0; n < c.valid.size(); ++n) {
      const Bytes prefix(c.valid.begin(), c.valid.begin() + static_cast<std::ptrdiff_t>(n));
      EXPECT_THROW(c.decode(prefix), core::Error) << c.name << " cut to " << n << " bytes";
    }
    EXPECT_NO_THROW(c.decode(c.valid)) << c.name;
  }
}

}  // namespace
}  // namespace ctxmap::bag
