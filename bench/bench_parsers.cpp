// The recording parsers on the io fuzz test's corruptions (tests/io/mutation.hpp): one mutation
// of one file, then opening the recording and reading what it feeds. The fuzz test checks that
// every corruption ends in core::Error; this measures how fast (it once asserted 600 mutations
// in under 8 s). Run: build/bench/bench_parsers  (docs/performance.md records the figures)
#include <benchmark/benchmark.h>

#include <map>
#include <string>
#include <vector>

#include "io/io_test_util.hpp"
#include "io/mutation.hpp"

namespace {

using namespace ctxmap;

void BM_CorruptedRecording(benchmark::State& state) {
  io::test::TempDir tmp;
  const auto dir = tmp / "rec";
  io::test::write_recording(dir, io::test::make_info("binary", "png"), /*with_gt=*/true);
  const std::vector<std::string> targets = {"recording.yaml",          "frames.csv",
                                            "scans/front/000001.scan", "images/000002.png",
                                            "gt/objects.yaml",         "gt/poses.csv"};
  std::map<std::string, std::string> original;
  for (const auto& t : targets) original[t] = io::test::slurp(dir / t);
  core::Rng rng(20240611);  // the fuzz test's seed: the same sequence of corruptions
  std::size_t it = 0;
  int rejected = 0;
  for (auto _ : state) {
    const std::string& target = targets[it++ % targets.size()];
    io::test::spit(dir / target, io::test::mutate(original[target], rng));
    try {
      io::test::open_and_read_all(dir, target);
    } catch (const core::Error&) {
      ++rejected;
    }
    io::test::spit(dir / target, original[target]);
  }
  state.counters["rejected"] = benchmark::Counter(rejected, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_CorruptedRecording)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
