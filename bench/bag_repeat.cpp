// A bag N times as long, for the import's memory figure (docs/performance.md): the messages of
// BAG repeated N times back to back, every header stamp and log time shifted by the bag's span
// each time; the latched /tf_static and ground-truth strings once. The robot jumps back to its
// start at each repetition, which the importer takes as any odometry.
//
//   bench/bag_repeat BAG OUT.mcap N
#include <fmt/format.h>

#include <iostream>
#include <map>

#include "ctxmap/bag/bag.hpp"
#include "ctxmap/bag/cdr_messages.hpp"
#include "ctxmap/bag/message_types.hpp"
#include "ctxmap/core/error.hpp"

namespace bag = ctxmap::bag;

namespace {

template <class T>
std::vector<std::uint8_t> shifted(std::span<const std::uint8_t> payload, std::int64_t dt) {
  T m;
  bag::cdr::decode(payload, m);
  if constexpr (std::is_same_v<T, bag::TfMessage>) {
    for (auto& t : m.transforms) t.header.stamp_ns += dt;
  } else {
    m.header.stamp_ns += dt;
  }
  return bag::cdr::encode(m);
}

std::vector<std::uint8_t> shift(const std::string& type, std::span<const std::uint8_t> payload,
                                std::int64_t dt) {
  if (bag::is_type<bag::LaserScan>(type)) return shifted<bag::LaserScan>(payload, dt);
  if (bag::is_type<bag::Image>(type)) return shifted<bag::Image>(payload, dt);
  if (bag::is_type<bag::CompressedImage>(type)) return shifted<bag::CompressedImage>(payload, dt);
  if (bag::is_type<bag::CameraInfo>(type)) return shifted<bag::CameraInfo>(payload, dt);
  if (bag::is_type<bag::Odometry>(type)) return shifted<bag::Odometry>(payload, dt);
  if (bag::is_type<bag::TfMessage>(type)) return shifted<bag::TfMessage>(payload, dt);
  throw ctxmap::core::Error("bag_repeat: cannot shift the stamps of " + type);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: bag_repeat BAG OUT.mcap N\n";
    return 2;
  }
  try {
    const auto in = bag::open_bag(argv[1]);
    const int n = std::stoi(argv[3]);
    const auto& sum = in->summary();
    bag::WriterOptions options;
    options.compression = bag::Compression::kZstd;
    const auto out = bag::create_bag(argv[2], options, /*overwrite=*/true);
    std::map<std::size_t, std::size_t> ids;
    for (std::size_t t = 0; t < sum.topics.size(); ++t)
      ids[t] = out->add_topic(sum.topics[t].name, sum.topics[t].type, sum.topics[t].schema,
                              sum.topics[t].offered_qos);
    const std::int64_t span = sum.end_ns - sum.start_ns + 100'000'000;
    for (int k = 0; k < n; ++k) {
      const std::int64_t dt = k * span;
      in->read({}, [&](const bag::MessageView& m) {
        const auto& topic = sum.topics[m.topic];
        const bool once =
            bag::is_type<bag::StringMessage>(topic.type) || topic.name == "/tf_static";
        if (once) {
          if (k == 0) out->write(ids[m.topic], m.log_time_ns, m.data);
        } else {
          out->write(ids[m.topic], m.log_time_ns + dt, shift(topic.type, m.data, dt));
        }
        return true;
      });
    }
    out->close();
    std::cout << fmt::format("bag_repeat: wrote {} ({} x {})\n", argv[2], n, argv[1]);
  } catch (const std::exception& e) {
    std::cerr << "bag_repeat: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
