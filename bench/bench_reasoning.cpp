// The reasoning stage against the loopback fake VLM server adding 1 s to every request: 20 objects
// with 4 requests in flight, then the re-run from the cache. Not a Google Benchmark (one run of a
// whole stage is the figure); prints wall times and request counts.
// Run: build/bench/bench_reasoning [RECORDING]   (default: records the demo hall into /tmp)
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <random>

#include "ctxmap/io/atomic_write.hpp"
#include "ctxmap/pipeline/eval_stage.hpp"
#include "ctxmap/pipeline/perception_stage.hpp"
#include "ctxmap/pipeline/reasoning_stage.hpp"
#include "ctxmap/sim/recorder.hpp"
#include "ctxmap/sim/scene.hpp"
#include "reasoning/fake_vlm_server.hpp"

namespace fs = std::filesystem;
using namespace ctxmap;

int main(int argc, char** argv) {
  std::random_device rd;
  const fs::path tmp = fs::temp_directory_path() / ("ctxmap-bench-reason-" + std::to_string(rd()));
  fs::path recording = argc > 1 ? fs::path(argv[1]) : tmp / "recording";
  if (argc <= 1) {
    sim::SimulateOptions o;
    o.out = recording;
    sim::simulate(sim::load_scene(CTXMAP_SOURCE_DIR "/scenes/demo_hall.yaml"), o);
  }
  const io::Recording rec = io::Recording::open(recording);
  core::Trajectory poses;
  for (std::size_t i = 0; i < rec.frames().size(); ++i)
    poses.push_back(
        {rec.frames()[i].index, rec.frames()[i].stamp_ns, rec.ground_truth()->poses[i]});
  const fs::path run = tmp / "run";
  pipeline::PerceptionConfig pc;
  pc.segmentation.backend = "oracle";
  pipeline::run_segment_stage(rec, poses, pc, run, pipeline::EvalStageConfig{}.tolerance_m);
  pipeline::run_cluster_stage(pipeline::AssociationConfig{}, run);
  // Exactly 20 objects.
  auto doc = nlohmann::json::parse(io::read_file(run / "clusters.json"));
  auto& list = doc["clusters"];
  if (list.size() < 20) {
    std::fprintf(stderr, "bench_reasoning: only %zu clusters\n", list.size());
    return 1;
  }
  list.erase(list.begin() + 20, list.end());
  io::write_file_atomic(run / "clusters.json", doc.dump());

  reasoning::testing::FakeVlmServer server;
  server.latency_ms = 1000;
  for (int k = 0; k < 20; ++k)
    server.push({.body = R"({"object_class": "pallet", "movability": "movable",
                             "short_explanation": "wooden deck on blocks"})"});
  pipeline::ReasoningConfig c;
  c.backend.backend = "openai";
  c.backend.model = "bench";
  c.backend.base_url = server.openai_base_url();
  c.backend.api_key_env = "CTXMAP_BENCH_NO_KEY";
  c.max_in_flight = 4;
  const auto first = pipeline::run_reason_stage(rec, c, run);
  const int after_first = server.request_count();
  const auto second = pipeline::run_reason_stage(rec, c, run);
  std::printf("20 objects, 1 s per request, %d in flight: %.2f s wall, %d requests, %d answered\n",
              c.max_in_flight, first.wall_s, after_first, first.answered);
  std::printf("re-run from the cache: %.2f s wall, %d requests, %d cache hits\n", second.wall_s,
              server.request_count() - after_first, second.cache_hits);
  std::error_code ec;
  fs::remove_all(tmp, ec);
  return server.violations().empty() ? 0 : 1;
}
