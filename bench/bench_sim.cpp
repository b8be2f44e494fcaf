// Simulator hot paths on the demo hall: one camera frame (ray casting + shading) and one laser
// scan. Run: build/bench/bench_sim  (docs/performance.md records the figures)
#include <benchmark/benchmark.h>

#include "ctxmap/sim/camera_renderer.hpp"
#include "ctxmap/sim/laser_simulator.hpp"
#include "ctxmap/sim/recorder.hpp"
#include "ctxmap/sim/route.hpp"

namespace {

using namespace ctxmap;

const sim::Scene& demo_scene() {
  static const sim::Scene scene = sim::load_scene(CTXMAP_SOURCE_DIR "/scenes/demo_hall.yaml");
  return scene;
}

void BM_RenderFrame(benchmark::State& state) {
  const sim::World world(demo_scene());
  const auto calib = sim::simulated_calibration(demo_scene().robot);
  const sim::CameraRenderer renderer(world, calib.camera);
  const sim::Route route(demo_scene().route);
  const core::Iso3 base_from_optical =
      demo_scene().robot.camera.pose.to_iso3() * core::body_from_optical();
  double t = 0;
  for (auto _ : state) {
    auto view = renderer.render(route.pose_at(t).to_iso3() * base_from_optical);
    benchmark::DoNotOptimize(view.mask.data);
    t = std::fmod(t + 7.3, route.duration());
  }
}
BENCHMARK(BM_RenderFrame)->Unit(benchmark::kMillisecond);

void BM_LaserScan(benchmark::State& state) {
  const sim::World world(demo_scene());
  const auto& spec = demo_scene().robot.lasers[0];
  const sim::LaserSimulator laser(world, spec);
  const sim::Route route(demo_scene().route);
  core::Rng rng(1);
  double t = 0;
  for (auto _ : state) {
    auto scan = laser.scan(route.pose_at(t).to_iso3() * spec.pose.to_iso3(), rng);
    benchmark::DoNotOptimize(scan.ranges.data());
    t = std::fmod(t + 7.3, route.duration());
  }
}
BENCHMARK(BM_LaserScan)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
