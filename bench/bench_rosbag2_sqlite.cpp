// Reading a rosbag2 sqlite3 bag: 100 MB of 300 KB messages (image-sized), uncompressed and with
// zstd message compression, written once by create_rosbag2_sqlite into the system temp directory
// (page cache warm after the first pass). bytes_per_second counts payload bytes handed to the
// visitor; the visitor touches one byte per message, so this is the storage layer alone.
// Run: build/bench/bench_rosbag2_sqlite
#include <benchmark/benchmark.h>

#include <filesystem>
#include <random>

#include "ctxmap/bag/rosbag2_reader.hpp"
#include "ctxmap/bag/rosbag2_writer.hpp"

namespace {

namespace fs = std::filesystem;
using namespace ctxmap;

constexpr std::size_t kMessageBytes = 300 * 1000;
constexpr std::size_t kMessages = 100'000'000 / kMessageBytes;  // 333 messages, 100 MB

struct BenchBag {
  fs::path dir;
  explicit BenchBag(bag::Compression compression) {
    dir = fs::temp_directory_path() /
          ("ctxmap-bench-rosbag2-" + bag::to_string(compression) + std::to_string(::getpid()));
    fs::remove_all(dir);
    auto w = bag::create_rosbag2_sqlite(dir, {bag::Storage::kSqlite3, compression}, false);
    const std::size_t topic = w->add_topic("/camera/image_raw", "sensor_msgs/msg/Image", "", "");
    // Half noise, half flat: compressible about as much as a camera image is.
    std::mt19937 rng(7);
    std::vector<std::uint8_t> payload(kMessageBytes);
    for (std::size_t i = 0; i < kMessages; ++i) {
      for (std::size_t k = 0; k < payload.size(); ++k)
        payload[k] = k % 2 ? static_cast<std::uint8_t>(rng()) : static_cast<std::uint8_t>(i);
      w->write(topic, static_cast<std::int64_t>(i) * 33'000'000, payload);
    }
    w->close();
  }
  ~BenchBag() { fs::remove_all(dir); }
};

void read_bag(benchmark::State& state, bag::Compression compression) {
  const BenchBag bag(compression);
  std::uint64_t bytes = 0;
  std::uint64_t messages = 0;
  for (auto _ : state) {
    auto reader = bag::open_rosbag2(bag.dir, nullptr);
    std::uint64_t sum = 0;
    reader->read({}, [&](const bag::MessageView& m) {
      sum += m.data[m.data.size() / 2];
      bytes += m.data.size();
      ++messages;
      return true;
    });
    benchmark::DoNotOptimize(sum);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(bytes));
  state.SetItemsProcessed(static_cast<std::int64_t>(messages));
}

void BM_ReadSqlite3Uncompressed(benchmark::State& state) {
  read_bag(state, bag::Compression::kNone);
}
void BM_ReadSqlite3ZstdMessages(benchmark::State& state) {
  read_bag(state, bag::Compression::kZstd);
}
BENCHMARK(BM_ReadSqlite3Uncompressed)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_ReadSqlite3ZstdMessages)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
