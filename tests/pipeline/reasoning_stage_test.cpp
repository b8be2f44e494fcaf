// The reasoning stage end to end on the demo hall (oracle poses, masks and clustering feed it)
// against the loopback fake VLM server: every scripted fault, both protocols, the cache, the key.
#include "ctxmap/pipeline/reasoning_stage.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <sstream>

#include "ctxmap/io/atomic_write.hpp"
#include "ctxmap/perception/mask_io.hpp"
#include "ctxmap/pipeline/perception_stage.hpp"
#include "demo_recording.hpp"
#include "reasoning/fake_vlm_server.hpp"
#include "true_trajectory.hpp"

namespace ctxmap::pipeline {
namespace {

namespace fs = std::filesystem;
using reasoning::testing::FakeStep;
using reasoning::testing::FakeVlmServer;

// Segment (oracle masks, ground-truth poses) and cluster once; each test copies the result.
const fs::path& perception_run() {
  static const fs::path run = [] {
    const io::Recording rec = io::Recording::open(ctxmap::testing::demo_recording());
    const core::Trajectory poses = ctxmap::testing::true_trajectory(rec);
    std::random_device rd;
    const fs::path dir = fs::temp_directory_path() / ("ctxmap-reason-base-" + std::to_string(rd()));
    PerceptionConfig pc;
    pc.segmentation.backend = "oracle";
    run_segment_stage(rec, poses, pc, dir);
    run_cluster_stage(AssociationConfig{}, dir);
    return dir;
  }();
  return run;
}

struct TempRun {
  fs::path dir;
  TempRun() {
    std::random_device rd;
    dir = fs::temp_directory_path() / ("ctxmap-reason-" + std::to_string(rd()));
    fs::copy(perception_run(), dir, fs::copy_options::recursive);
  }
  ~TempRun() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

std::vector<nlohmann::json> records(const fs::path& run) {
  std::vector<nlohmann::json> out;
  std::istringstream in(io::read_file(run / "reasoning.jsonl"));
  for (std::string line; std::getline(in, line);) out.push_back(nlohmann::json::parse(line));
  return out;
}

const io::Recording& demo() {
  static const io::Recording rec = io::Recording::open(ctxmap::testing::demo_recording());
  return rec;
}

std::string answer(const std::string& cls, const std::string& movability) {
  return nlohmann::json{
      {"object_class", cls}, {"movability", movability}, {"short_explanation", "seen in the views"}}
      .dump();
}

ReasoningConfig http_config(const std::string& backend, const std::string& base_url) {
  ReasoningConfig c;
  c.backend.backend = backend;
  c.backend.model = backend == "gemini" ? "gemini-test" : "gpt-test";
  c.backend.base_url = base_url;
  c.backend.timeout_s = 1.0;
  c.retry.initial_backoff_s = 0.05;
  c.retry.max_backoff_s = 0.2;
  c.cache_dir = "none";
  return c;
}

TEST(ReasoningStage, OracleAnswersGroundTruth) {
  TempRun run;
  ReasoningConfig c;
  c.backend.backend = "oracle";
  const auto s = run_reason_stage(demo(), c, run.dir);
  const auto clusters = read_clusters(run.dir / "clusters.json");
  ASSERT_EQ(s.objects, static_cast<int>(clusters.size()));
  const auto recs = records(run.dir);
  ASSERT_EQ(recs.size(), clusters.size());
  int checked = 0;
  for (std::size_t k = 0; k < recs.size(); ++k) {
    EXPECT_EQ(recs[k]["cluster"], clusters[k].id);
    for (const auto& o : demo().ground_truth()->objects) {
      if (o.id != clusters[k].gt_instance) continue;
      EXPECT_EQ(recs[k]["object_class"], o.class_name);
      EXPECT_EQ(recs[k]["movability"], std::string(core::to_string(o.movability)));
      EXPECT_EQ(recs[k]["status"], "ok");
      ++checked;
    }
  }
  EXPECT_GE(checked, 18);
  EXPECT_EQ(s.requests, 0);
}

// One object per scripted case, in cluster order (one request in flight keeps the order).
TEST(ReasoningStage, ScriptedServerEveryCaseEndsInARecord) {
  TempRun run;
  FakeVlmServer server;
  server.expect_schema = true;
  ::setenv("CTXMAP_TEST_OPENAI_KEY", "sk-scripted-0123456789", 1);
  server.expected_openai_key = "sk-scripted-0123456789";
  ReasoningConfig c = http_config("openai", server.openai_base_url());
  c.backend.api_key_env = "CTXMAP_TEST_OPENAI_KEY";
  c.max_in_flight = 1;
  c.retry.max_attempts = 3;

  server.push({.body = answer("pallet", "movable"), .tokens_in = 900, .tokens_out = 40});
  server.push({.body = "The views show a rack with uprights.\n" + answer("shelf", "immovable")});
  server.push({.body = "```json\n" + answer("forklift", "mobile") + "\n```"});
  server.push({.body = "{\"object_class\": \"box\", \"movability\": "});  // broken
  server.push({.body = answer("person", "walking")});                     // invalid
  server.push({.status = 429,
               .body = reasoning::testing::error_body(429, "slow down"),
               .retry_after = "1"});
  server.push({.body = answer("box", "Movable")});
  server.push({.status = 500, .body = reasoning::testing::error_body(500, "oops")});
  server.push({.body = answer("amr", "dynamic")});
  server.push({.body = answer("barrier", "immovable"), .delay_ms = 2500});  // beyond the timeout
  server.push({.body = answer("barrier", "immovable")});
  server.push({.status = 400, .body = reasoning::testing::error_body(400, "bad image")});
  const int clusters = static_cast<int>(read_clusters(run.dir / "clusters.json").size());
  ASSERT_GE(clusters, 10);
  for (int k = 9; k < clusters; ++k) server.push({.body = answer("box", "movable")});

  const auto s = run_reason_stage(demo(), c, run.dir);
  const auto recs = records(run.dir);
  ASSERT_EQ(static_cast<int>(recs.size()), clusters);
  EXPECT_EQ(s.objects, clusters);
  auto expect = [&](int k, const char* cls, const char* mov, const char* status, int attempts) {
    SCOPED_TRACE("object " + std::to_string(k));
    EXPECT_EQ(recs[k]["object_class"], cls);
    EXPECT_EQ(recs[k]["movability"], mov);
    EXPECT_EQ(recs[k]["status"], status);
    EXPECT_EQ(recs[k]["attempts"], attempts);
    EXPECT_FALSE(recs[k]["views"].empty());
  };
  expect(0, "pallet", "movable", "ok", 1);
  EXPECT_EQ(recs[0]["tokens_in"], 900);
  EXPECT_EQ(recs[0]["short_explanation"], "seen in the views");
  expect(1, "shelf", "immovable", "ok", 1);
  expect(2, "forklift", "mobile", "ok", 1);
  expect(3, "unknown", "unknown", "unknown", 1);
  EXPECT_NE(recs[3]["raw_text"].get<std::string>().find("\"box\""), std::string::npos);
  EXPECT_FALSE(recs[3]["reason"].get<std::string>().empty());
  expect(4, "unknown", "unknown", "unknown", 1);
  expect(5, "box", "movable", "ok", 2);  // 429, Retry-After 1 s, then the answer
  EXPECT_GE(recs[5]["latency_s"].get<double>(), 1.0);
  expect(6, "amr", "mobile", "ok", 2);           // 500, then "dynamic" read as mobile
  expect(7, "barrier", "immovable", "ok", 2);    // timed out once
  expect(8, "unknown", "unknown", "failed", 1);  // 400: not worth a retry
  EXPECT_NE(recs[8]["error"].get<std::string>().find("400"), std::string::npos);
  for (int k = 9; k < clusters; ++k) expect(k, "box", "movable", "ok", 1);
  EXPECT_EQ(s.failed, 1);
  EXPECT_EQ(s.unknown, 2);
  EXPECT_EQ(s.answered, clusters - 3);
  EXPECT_EQ(s.requests, server.request_count());
  EXPECT_TRUE(server.violations().empty()) << server.violations().front();
  ::unsetenv("CTXMAP_TEST_OPENAI_KEY");
}

TEST(ReasoningStage, GeminiRouteAndSingleView) {
  TempRun run;
  FakeVlmServer server;
  server.expect_schema = true;
  ::setenv("CTXMAP_TEST_GEMINI_KEY", "gm-key-abcdef", 1);
  server.expected_gemini_key = "gm-key-abcdef";
  ReasoningConfig c = http_config("gemini", server.gemini_base_url());
  c.backend.api_key_env = "CTXMAP_TEST_GEMINI_KEY";
  c.views.views = "single";
  const int clusters = static_cast<int>(read_clusters(run.dir / "clusters.json").size());
  for (int k = 0; k < clusters; ++k) server.push({.body = answer("pallet", "movable")});
  const auto s = run_reason_stage(demo(), c, run.dir);
  EXPECT_EQ(s.answered, clusters);
  for (const auto& r : records(run.dir)) EXPECT_EQ(r["views"].size(), 1u);
  for (const auto& q : server.requests()) EXPECT_EQ(q.images, 1);
  EXPECT_TRUE(server.violations().empty()) << server.violations().front();
  ::unsetenv("CTXMAP_TEST_GEMINI_KEY");
}

// Green pixels (the mask's fill and outline) in the full-frame half of each view sent.
std::vector<int> green_pixels_per_request(const FakeVlmServer& server) {
  std::vector<int> out;
  for (const auto& q : server.requests()) {
    int green = 0;
    for (const auto& part : q.body["messages"][0]["content"]) {
      if (part.value("type", "") != "image_url") continue;
      const std::string url = part["image_url"]["url"];
      const auto bytes = reasoning::testing::base64_decode(url.substr(url.find(',') + 1));
      const std::vector<std::uint8_t> buf(bytes->begin(), bytes->end());
      const cv::Mat img = cv::imdecode(buf, cv::IMREAD_COLOR);
      for (int y = 0; y < img.rows; ++y)
        for (int x = 0; x < img.cols / 2; ++x) {
          const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
          green += p[1] > p[2] + 60 && p[1] > p[0] + 60 ? 1 : 0;
        }
    }
    out.push_back(green);
  }
  return out;
}

// A piece of a mask (Observation::columns) is shown alone: the view highlights the mask only in
// the piece's columns. Every observation made a piece of its mask's first 4 columns: no view shows
// more green than the whole mask's, and the wide masks' views less than half.
TEST(ReasoningStage, PiecesAreShownAlone) {
  auto green = [](bool pieces) {
    TempRun run;
    if (pieces) {
      auto obs = read_observations(run.dir / "observations.json");
      for (auto& o : obs) {
        const auto frame = perception::read_frame_masks(
            run.dir / "masks" / fmt::format("{:06d}.json", o.frame), false);
        const cv::Rect box = frame.masks.at(static_cast<std::size_t>(o.mask)).box;
        o.columns = {box.x, box.x + 3};
      }
      write_observations(run.dir / "observations.json", obs);
    }
    FakeVlmServer server;
    server.expect_schema = true;
    ReasoningConfig c = http_config("openai", server.openai_base_url());
    c.views.views = "single";
    c.max_in_flight = 1;  // requests in cluster order, the same in both runs
    const int clusters = static_cast<int>(read_clusters(run.dir / "clusters.json").size());
    for (int k = 0; k < clusters; ++k) server.push({.body = answer("pallet", "movable")});
    run_reason_stage(demo(), c, run.dir);
    for (const auto& v : server.violations()) ADD_FAILURE() << v;
    return green_pixels_per_request(server);
  };
  const auto whole = green(false), pieces = green(true);
  ASSERT_EQ(whole.size(), pieces.size());
  ASSERT_GE(whole.size(), 15u);
  int much_less = 0;
  for (std::size_t k = 0; k < whole.size(); ++k) {
    EXPECT_LE(pieces[k], whole[k] + 5) << "request " << k;  // a few pixels of JPEG noise
    much_less += 2 * pieces[k] < whole[k] ? 1 : 0;
  }
  EXPECT_GE(much_less, 10);
}

// Four in flight, then a re-run from the cache: zero requests, the same answers; the key is in
// no file of the run directory (cache included) and in nothing the CLI prints.
TEST(ReasoningStage, CacheRerunAndKeyAppearsNowhere) {
  TempRun run;
  FakeVlmServer server;
  server.expect_schema = true;
  const std::string key = "sk-never-write-me-7f3a9c";
  ::setenv("CTXMAP_TEST_OPENAI_KEY", key.c_str(), 1);
  server.expected_openai_key = key;
  ReasoningConfig c = http_config("openai", server.openai_base_url());
  c.backend.api_key_env = "CTXMAP_TEST_OPENAI_KEY";
  c.cache_dir = "";  // <run>/cache/vlm
  const int clusters = static_cast<int>(read_clusters(run.dir / "clusters.json").size());
  for (int k = 0; k < clusters; ++k) server.push({.body = answer("pallet", "movable")});
  const auto first = run_reason_stage(demo(), c, run.dir);
  EXPECT_EQ(first.requests, clusters);
  EXPECT_EQ(first.cache_hits, 0);
  const std::string first_lines = io::read_file(run.dir / "reasoning.jsonl");
  const auto second = run_reason_stage(demo(), c, run.dir);
  EXPECT_EQ(second.requests, 0);
  EXPECT_EQ(second.cache_hits, clusters);
  EXPECT_EQ(server.request_count(), clusters);
  const auto recs = records(run.dir);
  for (const auto& r : recs) EXPECT_TRUE(r["cache_hit"].get<bool>());

  // The CLI as a user runs it, output captured.
  const std::string cmd = std::string(CTXMAP_BINARY) + " reason --recording " +
                          ctxmap::testing::demo_recording().string() + " --run " +
                          run.dir.string() + " --backend openai --model gpt-test --base-url " +
                          server.openai_base_url() + " --api-key-env CTXMAP_TEST_OPENAI_KEY 2>&1";
  std::string printed;
  if (FILE* p = ::popen(cmd.c_str(), "r")) {
    char buf[512];
    while (std::fgets(buf, sizeof buf, p)) printed += buf;
    EXPECT_EQ(::pclose(p), 0) << printed;
  }
  EXPECT_NE(printed.find("reason:"), std::string::npos) << printed;
  EXPECT_EQ(printed.find(key), std::string::npos);
  int files = 0;
  for (const auto& e : fs::recursive_directory_iterator(run.dir)) {
    if (!e.is_regular_file()) continue;
    ++files;
    EXPECT_EQ(io::read_file(e.path()).find(key), std::string::npos) << e.path();
  }
  EXPECT_GT(files, clusters);  // the cache entries are among them
  EXPECT_TRUE(server.violations().empty()) << server.violations().front();
  ::unsetenv("CTXMAP_TEST_OPENAI_KEY");
}

std::pair<int, std::string> run_cli(const std::string& args) {
  std::string printed;
  int rc = -1;
  if (FILE* p = ::popen((std::string(CTXMAP_BINARY) + " " + args + " 2>&1").c_str(), "r")) {
    char buf[512];
    while (std::fgets(buf, sizeof buf, p)) printed += buf;
    rc = ::pclose(p);
  }
  return {rc, printed};
}

TEST(VlmCheck, OneRequestInTheFormatOrAClearFailure) {
  FakeVlmServer server;
  server.expect_schema = true;
  server.push({.body = answer("box", "movable")});
  server.push({.body = "I cannot tell."});
  const std::string args = "vlm-check --backend openai --model gpt-test --base-url " +
                           server.openai_base_url() + " --api-key-env CTXMAP_TEST_UNSET_KEY";
  const auto [ok_rc, ok_out] = run_cli(args);
  EXPECT_EQ(ok_rc, 0) << ok_out;
  EXPECT_NE(ok_out.find("status ok"), std::string::npos) << ok_out;
  const auto [bad_rc, bad_out] = run_cli(args);
  EXPECT_NE(bad_rc, 0) << bad_out;
  EXPECT_NE(bad_out.find("not in the requested format"), std::string::npos) << bad_out;
  EXPECT_EQ(server.request_count(), 2);
  EXPECT_TRUE(server.violations().empty()) << server.violations().front();
}

}  // namespace
}  // namespace ctxmap::pipeline
