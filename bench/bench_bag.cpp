// Reading MCAP bags: a ~200 MB bag of 640x480 rgb8 images (30 Hz) and laser scans (40 Hz, 1440
// beams) written by our writer into a temporary directory, read back message by message. The
// figure is message bytes per second, payloads only touched (image decoding excluded), for each
// chunk compression; peak_rss_MB shows that memory stays at a few chunks, not the bag's size.
// Run: build/bench/bench_bag  (docs/performance.md records the figures)
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <map>

#include "ctxmap/bag/mcap_reader.hpp"
#include "ctxmap/bag/mcap_writer.hpp"
#include "ctxmap/core/rng.hpp"
#include "temp_dir.hpp"

namespace {

using namespace ctxmap;

constexpr std::size_t kImageBytes = 640 * 480 * 3;
constexpr int kImages = 217;  // ~200 MB of images

// A camera-like image: smooth gradients moving from frame to frame, with one bit of sensor noise,
// so the codecs see data neither constant nor random (zstd packs it to about half).
std::vector<std::uint8_t> image(int frame, core::Rng& rng) {
  std::vector<std::uint8_t> px(kImageBytes);
  for (std::size_t y = 0; y < 480; ++y)
    for (std::size_t x = 0; x < 640; ++x) {
      const std::uint64_t noise = rng.next_u64();
      for (std::size_t c = 0; c < 3; ++c)
        px[(y * 640 + x) * 3 + c] = static_cast<std::uint8_t>(
            (x / 3 + y / 2 + static_cast<std::size_t>(frame) * (c + 1)) + ((noise >> (8 * c)) & 1));
    }
  return px;
}

std::vector<std::uint8_t> scan(int i, core::Rng& rng) {
  std::vector<std::uint8_t> b(1440 * 4 + 64);
  for (std::size_t k = 0; k < b.size(); ++k)
    b[k] = static_cast<std::uint8_t>(k % 4 == 3 ? 0x40 : (i + k + (rng.next_u64() & 3)));
  return b;
}

const testing::TempDir& dir() {
  static const testing::TempDir d("bench-bag");
  return d;
}

// Writes the bag once per compression; returns its path and message bytes.
std::pair<std::filesystem::path, std::uint64_t> bag(bag::Compression c) {
  static std::map<bag::Compression, std::pair<std::filesystem::path, std::uint64_t>> made;
  if (const auto it = made.find(c); it != made.end()) return it->second;
  const auto path =
      dir() / ("bench-" + (c == bag::Compression::kNone ? std::string("none") : bag::to_string(c)) +
               ".mcap");
  bag::WriterOptions options;
  options.compression = c;
  auto w = bag::create_mcap(path, options, true);
  const auto cam = w->add_topic("/camera/image_raw", "sensor_msgs/msg/Image", "# image", "");
  const auto laser = w->add_topic("/front/scan", "sensor_msgs/msg/LaserScan", "# scan", "");
  core::Rng rng(1);
  std::uint64_t bytes = 0;
  const std::int64_t t0 = 1'700'000'000'000'000'000;
  int scans = 0;
  for (int f = 0; f < kImages; ++f) {
    const std::int64_t t = t0 + std::int64_t{f} * 33'333'333;
    while (t0 + std::int64_t{scans} * 25'000'000 <= t) {
      const auto s = scan(scans, rng);
      w->write(laser, t0 + std::int64_t{scans++} * 25'000'000, s);
      bytes += s.size();
    }
    const auto img = image(f, rng);
    w->write(cam, t, img);
    bytes += img.size();
  }
  w->close();
  return made[c] = {path, bytes};
}

double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

void BM_ReadMcap(benchmark::State& state) {
  const auto c = static_cast<bag::Compression>(state.range(0));
  const auto [path, bytes] = bag(c);
  std::uint64_t sum = 0;
  for (auto _ : state) {
    const auto reader = bag::open_mcap(path);
    reader->read({}, [&](const bag::MessageView& v) {
      sum += v.data[v.data.size() / 2];  // touch the payload
      return true;
    });
  }
  benchmark::DoNotOptimize(sum);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes));
  state.counters["bag_MB"] = static_cast<double>(std::filesystem::file_size(path)) / 1e6;
  state.counters["peak_rss_MB"] = peak_rss_mb();
  state.SetLabel(c == bag::Compression::kNone ? "none" : bag::to_string(c));
}
BENCHMARK(BM_ReadMcap)
    ->Arg(static_cast<int>(bag::Compression::kNone))
    ->Arg(static_cast<int>(bag::Compression::kZstd))
    ->Arg(static_cast<int>(bag::Compression::kLz4))
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0)
    ->UseRealTime();

void BM_OpenMcapSummary(benchmark::State& state) {
  const auto path = bag(bag::Compression::kZstd).first;
  for (auto _ : state) benchmark::DoNotOptimize(bag::open_mcap(path)->summary().message_count);
}
BENCHMARK(BM_OpenMcapSummary)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
