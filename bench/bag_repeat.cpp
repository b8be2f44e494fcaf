// A bag N times as long, for the import's memory figure (docs/performance.md): the messages of
// BAG repeated N times back to back, every header stamp and log time shifted by the bag's span
// each time; the latched /tf_static and ground-truth strings once. The robot jumps back to its
// start at each repetition, which the importer takes as any odometry.
//
// With JITTER_S, the images (with their CameraInfo and masks) and every laser but the first move
// by a deterministic offset in [-JITTER_S, JITTER_S], the same for all messages of one stamp:
// sensors that are not triggered together, for the sensitivity of the import's tolerances.
//
//   bench/bag_repeat BAG OUT.mcap N [JITTER_S]
#include <fmt/format.h>

#include <iostream>
#include <map>

#include "ctxmap/bag/bag.hpp"
#include "ctxmap/bag/cdr_messages.hpp"
#include "ctxmap/bag/message_types.hpp"
#include "ctxmap/core/error.hpp"

namespace bag = ctxmap::bag;

namespace {

// A fixed pseudo-random offset per original stamp, in [-jitter_ns, jitter_ns].
std::int64_t jitter_of(std::int64_t stamp_ns, std::int64_t jitter_ns) {
  if (jitter_ns == 0) return 0;
  const auto h = static_cast<std::uint64_t>(stamp_ns / 1'000'000) * 2654435761u;
  return static_cast<std::int64_t>(h % 2001) * jitter_ns / 1000 - jitter_ns;
}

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
  if (argc != 4 && argc != 5) {
    std::cerr << "usage: bag_repeat BAG OUT.mcap N [JITTER_S]\n";
    return 2;
  }
  try {
    const auto in = bag::open_bag(argv[1]);
    const int n = std::stoi(argv[3]);
    const auto jitter_ns = static_cast<std::int64_t>(argc == 5 ? std::stod(argv[4]) * 1e9 : 0.0);
    std::string first_laser;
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
        const bool laser = bag::is_type<bag::LaserScan>(topic.type) &&
                           topic.name.find("/ground_truth/") == std::string::npos;
        // "/front/scan" -> "/front/": also matches its "/ground_truth/front/beam_ids".
        if (laser && first_laser.empty())
          first_laser = topic.name.substr(0, topic.name.rfind('/') + 1);
        const bool camera = bag::is_type<bag::Image>(topic.type) ||
                            bag::is_type<bag::CompressedImage>(topic.type) ||
                            bag::is_type<bag::CameraInfo>(topic.type);
        const bool moves = camera || (bag::is_type<bag::LaserScan>(topic.type) &&
                                      topic.name.find(first_laser) == std::string::npos);
        const std::int64_t j = moves ? jitter_of(m.log_time_ns, jitter_ns) : 0;
        const bool once =
            bag::is_type<bag::StringMessage>(topic.type) || topic.name == "/tf_static";
        if (once) {
          if (k == 0) out->write(ids[m.topic], m.log_time_ns, m.data);
        } else {
          out->write(ids[m.topic], m.log_time_ns + dt + j, shift(topic.type, m.data, dt + j));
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
