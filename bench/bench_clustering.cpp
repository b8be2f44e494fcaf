// Association clustering on synthetic observations: objects on a grid, each seen 10 times with
// jittered, partial point sets. The object count grows with N so the density (overlapping pairs
// per observation) stays fixed and the time must grow near-linearly in N.
// Run: build/bench/bench_clustering
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "ctxmap/association/clustering.hpp"

namespace {

using namespace ctxmap;

constexpr int kViewsPerObject = 10;

// Each object a box of 0.3-0.8 m on a 2 m grid; each view sees a random ~60% arc of its outline.
std::vector<association::Observation> synthetic(int n) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> size(0.3, 0.8), unit(0.0, 1.0);
  std::normal_distribution<double> jitter(0.0, 0.01);
  const int objects = n / kViewsPerObject;
  const int side = static_cast<int>(std::ceil(std::sqrt(objects)));
  std::vector<association::Observation> obs;
  obs.reserve(static_cast<std::size_t>(n));
  for (int k = 0; k < objects; ++k) {
    const double cx = 2.0 * (k % side), cy = 2.0 * (k / side);
    const double w = size(rng), h = size(rng);
    for (int v = 0; v < kViewsPerObject; ++v) {
      association::Observation o;
      o.id = static_cast<int>(obs.size());
      o.gt_instance = k + 1;
      const double start = unit(rng);
      for (int p = 0; p < 60; ++p) {
        const double t = std::fmod(start + 0.6 * p / 60.0, 1.0) * 2 * std::numbers::pi;
        o.points.emplace_back(cx + 0.5 * w * std::cos(t) + jitter(rng),
                              cy + 0.5 * h * std::sin(t) + jitter(rng));
      }
      obs.push_back(std::move(o));
    }
  }
  return obs;
}

void BM_ClusterObservations(benchmark::State& state) {
  auto obs = synthetic(static_cast<int>(state.range(0)));
  const association::ClusteringConfig config;
  std::size_t clusters = 0;
  for (auto _ : state) {
    auto result = association::cluster_observations(obs, config);
    clusters = result.size();
    benchmark::DoNotOptimize(result.data());
  }
  state.counters["clusters"] = static_cast<double>(clusters);
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_ClusterObservations)
    ->Arg(1000)
    ->Arg(3000)
    ->Arg(10000)
    ->Unit(benchmark::kMillisecond)
    ->Complexity(benchmark::oN);

}  // namespace

BENCHMARK_MAIN();
