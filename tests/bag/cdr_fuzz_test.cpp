// Random corruption of valid payloads of every typed decoder: decoding may fail, but only ever with
// core::Error; another exception type, a crash or an out-of-bounds read (under sanitizers) is a
// bug.
#include <gtest/gtest.h>

#include <functional>

#include "ctxmap/bag/cdr_messages.hpp"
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
  const int iterations = 1400;
  for (int it = 0; it < iterations; ++it) {
    const Case& c = all[static_cast<std::size_t>(it) % all.size()];
    const std::string s = io::test::mutate(std::string(c.valid.begin(), c.valid.end()), rng);
    const Bytes mutated(s.begin(), s.end());
    try {
      c.decode(mutated);
    } catch (const core::Error&) {
      ++errors;
    } catch (const std::exception& e) {
      ADD_FAILURE() << c.name << " iteration " << it << ": non-core exception: " << e.what();
    }
  }
  // Most mutations (truncations, shifted counts) must be caught rather than silently accepted.
  EXPECT_GT(errors, iterations / 5);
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
