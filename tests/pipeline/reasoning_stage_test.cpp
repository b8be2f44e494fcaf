// The reasoning stage end to end on the demo hall (oracle poses, masks and clustering feed it)
// against the loopback fake VLM server: every scripted fault, both protocols, the cache, the key.
#include "ctxmap/pipeline/reasoning_stage.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <sstream>

#include "ctxmap/association/cluster_io.hpp"
#include "ctxmap/association/observation_io.hpp"
#include "ctxmap/io/atomic_write.hpp"
#include "ctxmap/perception/mask_io.hpp"
#include "ctxmap/pipeline/eval_stage.hpp"
#include "ctxmap/pipeline/perception_stage.hpp"
#include "demo_recording.hpp"
#include "reasoning/fake_vlm_server.hpp"
#include "temp_dir.hpp"
#include "true_trajectory.hpp"

namespace ctxmap::pipeline {
namespace {

namespace fs = std::filesystem;
using reasoning::testing::FakeStep;
using reasoning::testing::FakeVlmServer;

// Segment (oracle masks, ground-truth poses) and cluster once; each test copies the result.
// The run lies in a subdirectory of a temporary directory removed when the test program exits.
const fs::path& perception_run() {
  static const ctxmap::testing::TempDir base("reason-base");
  static const fs::path run = [] {
    const io::Recording rec = io::Recording::open(ctxmap::testing::demo_recording());
    const core::Trajectory poses = ctxmap::testing::true_trajectory(rec);
    const fs::path dir = base / "run";
    PerceptionConfig pc;
    pc.segmentation.backend = "oracle";
    run_segment_stage(rec, poses, pc, dir, EvalStageConfig{}.tolerance_m);
    run_cluster_stage(AssociationConfig{}, dir);
    return dir;
  }();
  return run;
}

// A copy of perception_run() in a temporary directory of its own, removed with it.
struct TempRun : ctxmap::testing::TempDir {
  TempRun() : TempDir("reason") { fs::copy(perception_run(), path(), fs::copy_options::recursive); }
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
  const auto s = run_reason_stage(demo(), c, run.path());
  const auto clusters = association::read_clusters(run.path() / "clusters.json");
  ASSERT_EQ(s.objects, static_cast<int>(clusters.size()));
  const auto recs = records(run.path());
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
  // Like a model, the oracle answers for the views it would be shown, and says which.
  for (const auto& r : recs) EXPECT_FALSE(r["views"].empty()) << r.dump();
}

TEST(ReasoningStage, NoisyAnswersAreReproducibleAndWithoutNoiseTheOracles) {
  TempRun oracle, noisy, zero;
  ReasoningConfig c;
  c.backend.backend = "oracle";
  run_reason_stage(demo(), c, oracle.path());
  c.backend.backend = "noisy";
  const auto s = run_reason_stage(demo(), c, noisy.path());
  EXPECT_EQ(s.requests, 0);
  const auto first = records(noisy.path());
  run_reason_stage(demo(), c, noisy.path());
  const auto again = records(noisy.path());
  const auto truth = records(oracle.path());
  ASSERT_EQ(first.size(), truth.size());
  ASSERT_EQ(again.size(), truth.size());
  int changed = 0;
  for (std::size_t k = 0; k < first.size(); ++k) {
    EXPECT_EQ(first[k]["backend"], "noisy");
    EXPECT_EQ(first[k]["object_class"], again[k]["object_class"]);
    EXPECT_EQ(first[k]["movability"], again[k]["movability"]);
    changed += first[k]["object_class"] != truth[k]["object_class"] ||
               first[k]["movability"] != truth[k]["movability"];
  }
  EXPECT_GT(changed, 0);
  c.noisy.unknown_rate = c.noisy.class_rate = c.noisy.synonym_rate = c.noisy.movability_rate =
      c.noisy.spelling_rate = 0.0;
  run_reason_stage(demo(), c, zero.path());
  const auto plain = records(zero.path());
  ASSERT_EQ(plain.size(), truth.size());
  for (std::size_t k = 0; k < plain.size(); ++k) {
    EXPECT_EQ(plain[k]["object_class"], truth[k]["object_class"]);
    EXPECT_EQ(plain[k]["movability"], truth[k]["movability"]);
    EXPECT_EQ(plain[k]["status"], truth[k]["status"]);
  }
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
  const int clusters =
      static_cast<int>(association::read_clusters(run.path() / "clusters.json").size());
  ASSERT_GE(clusters, 10);
  for (int k = 9; k < clusters; ++k) server.push({.body = answer("box", "movable")});

  const auto s = run_reason_stage(demo(), c, run.path());
  const auto recs = records(run.path());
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
  expect(5, "box", "movable", "ok", 2);  // 429, Retry-After 1 s (capped at 0.2 s), the answer
  EXPECT_GE(recs[5]["latency_s"].get<double>(), 0.2);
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
  const int clusters =
      static_cast<int>(association::read_clusters(run.path() / "clusters.json").size());
  for (int k = 0; k < clusters; ++k) server.push({.body = answer("pallet", "movable")});
  const auto s = run_reason_stage(demo(), c, run.path());
  EXPECT_EQ(s.answered, clusters);
  for (const auto& r : records(run.path())) EXPECT_EQ(r["views"].size(), 1u);
  for (const auto& q : server.requests()) EXPECT_EQ(q.images, 1);
  EXPECT_TRUE(server.violations().empty()) << server.violations().front();
  ::unsetenv("CTXMAP_TEST_GEMINI_KEY");
}

// The share of the full-frame view's pixels that are green (the mask's fill and outline), per view
// sent. The composite is scaled to max_side by its longest side, and its width depends on the
// crop's, so the full view's size in the sent image differs between views: it is the composite's
// height times the frame's aspect.
std::vector<double> green_share_per_request(const FakeVlmServer& server, double frame_aspect) {
  std::vector<double> out;
  for (const auto& q : server.requests()) {
    int green = 0, pixels = 0;
    for (const auto& part : q.body["messages"][0]["content"]) {
      if (part.value("type", "") != "image_url") continue;
      const std::string url = part["image_url"]["url"];
      const auto bytes = reasoning::testing::base64_decode(url.substr(url.find(',') + 1));
      const std::vector<std::uint8_t> buf(bytes->begin(), bytes->end());
      const cv::Mat img = cv::imdecode(buf, cv::IMREAD_COLOR);
      // One column short of the seam, so the separator's resampled edge does not count.
      const int full_width =
          std::min(img.cols, static_cast<int>(std::floor(img.rows * frame_aspect)) - 1);
      pixels += img.rows * full_width;
      for (int y = 0; y < img.rows; ++y)
        for (int x = 0; x < full_width; ++x) {
          const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
          green += p[1] > p[2] + 60 && p[1] > p[0] + 60 ? 1 : 0;
        }
    }
    out.push_back(pixels > 0 ? static_cast<double>(green) / pixels : 0.0);
  }
  return out;
}

// A piece of a mask (Observation::columns) is shown alone: the view highlights the mask only in
// the piece's columns. Every observation made a piece of its mask's first 4 columns: no view shows
// more of its full frame green than the whole mask's, and the wide masks' views less than half.
TEST(ReasoningStage, PiecesAreShownAlone) {
  auto green = [](bool pieces) {
    TempRun run;
    if (pieces) {
      auto obs = association::read_observations(run.path() / "observations.json");
      for (auto& o : obs) {
        const auto frame = perception::read_frame_masks(
            run.path() / "masks" / fmt::format("{:06d}.json", o.frame), false);
        const cv::Rect box = frame.masks.at(static_cast<std::size_t>(o.mask)).box;
        o.columns = {box.x, box.x + 3};
      }
      association::write_observations(run.path() / "observations.json", obs);
    }
    FakeVlmServer server;
    server.expect_schema = true;
    ReasoningConfig c = http_config("openai", server.openai_base_url());
    c.views.views = "single";
    c.max_in_flight = 1;  // requests in cluster order, the same in both runs
    const int clusters =
        static_cast<int>(association::read_clusters(run.path() / "clusters.json").size());
    for (int k = 0; k < clusters; ++k) server.push({.body = answer("pallet", "movable")});
    run_reason_stage(demo(), c, run.path());
    for (const auto& v : server.violations()) ADD_FAILURE() << v;
    const auto& camera = demo().calibration().camera;
    return green_share_per_request(server, static_cast<double>(camera.width) / camera.height);
  };
  const auto whole = green(false), pieces = green(true);
  ASSERT_EQ(whole.size(), pieces.size());
  ASSERT_GE(whole.size(), 15u);
  int much_less = 0;
  for (std::size_t k = 0; k < whole.size(); ++k) {
    EXPECT_LE(pieces[k], whole[k] * 1.05 + 1e-4) << "request " << k;  // JPEG noise at the edge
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
  const int clusters =
      static_cast<int>(association::read_clusters(run.path() / "clusters.json").size());
  for (int k = 0; k < clusters; ++k) server.push({.body = answer("pallet", "movable")});
  const auto first = run_reason_stage(demo(), c, run.path());
  EXPECT_EQ(first.requests, clusters);
  EXPECT_EQ(first.cache_hits, 0);
  const std::string first_lines = io::read_file(run.path() / "reasoning.jsonl");
  const auto second = run_reason_stage(demo(), c, run.path());
  EXPECT_EQ(second.requests, 0);
  EXPECT_EQ(second.cache_hits, clusters);
  EXPECT_EQ(server.request_count(), clusters);
  const auto recs = records(run.path());
  for (const auto& r : recs) EXPECT_TRUE(r["cache_hit"].get<bool>());

  // The CLI as a user runs it, output captured.
  const std::string cmd = std::string(CTXMAP_BINARY) + " reason --recording " +
                          ctxmap::testing::demo_recording().string() + " --run " +
                          run.path().string() + " --backend openai --model gpt-test --base-url " +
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
  for (const auto& e : fs::recursive_directory_iterator(run.path())) {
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
  ::setenv("CTXMAP_TEST_VLMCHECK_KEY", "sk-vlm-check", 1);
  server.expected_openai_key = "sk-vlm-check";
  server.push({.body = answer("box", "movable")});
  server.push({.body = "I cannot tell."});
  const std::string args = "vlm-check --backend openai --model gpt-test --base-url " +
                           server.openai_base_url() + " --api-key-env CTXMAP_TEST_VLMCHECK_KEY";
  const auto [ok_rc, ok_out] = run_cli(args);
  EXPECT_EQ(ok_rc, 0) << ok_out;
  EXPECT_NE(ok_out.find("status ok"), std::string::npos) << ok_out;
  const auto [bad_rc, bad_out] = run_cli(args);
  EXPECT_NE(bad_rc, 0) << bad_out;
  EXPECT_NE(bad_out.find("not in the requested format"), std::string::npos) << bad_out;
  EXPECT_EQ(server.request_count(), 2);
  EXPECT_TRUE(server.violations().empty()) << server.violations().front();
  ::unsetenv("CTXMAP_TEST_VLMCHECK_KEY");
}

int cluster_count(const fs::path& run) {
  return static_cast<int>(association::read_clusters(run / "clusters.json").size());
}

int count_status(const std::vector<nlohmann::json>& recs, const std::string& status) {
  int n = 0;
  for (const auto& r : recs) n += r["status"] == status;
  return n;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// A port nothing listens on (the server that had it is gone): connections are refused.
int free_port() {
  FakeVlmServer probe;
  return probe.port();
}

// The endpoint down: every object fails, and the stage says so once. The same run directory
// re-run with the endpoint back at its address sends every failed object's request (nothing
// failed was cached) and all end ok; a third run is served from the cache.
TEST(ReasoningStage, EndpointDownThenUpAsksTheFailedAgain) {
  TempRun run;
  const int port = free_port();
  ReasoningConfig c = http_config("openai", "http://127.0.0.1:" + std::to_string(port) + "/v1");
  c.cache_dir = "";  // <run>/cache/vlm
  const int clusters = cluster_count(run.path());
  const auto down = run_reason_stage(demo(), c, run.path());
  EXPECT_EQ(down.failed, clusters);
  EXPECT_EQ(count_status(records(run.path()), "failed"), clusters);
  EXPECT_TRUE(contains(down.stop_reason, "could not connect to")) << down.stop_reason;
  EXPECT_LE(down.requests, 5);  // fail-fast after 3 refused connections

  FakeVlmServer server(port);
  server.expect_schema = true;
  for (int k = 0; k < clusters; ++k) server.push({.body = answer("pallet", "movable")});
  const auto up = run_reason_stage(demo(), c, run.path());
  EXPECT_EQ(server.request_count(), clusters);
  EXPECT_EQ(up.requests, clusters);
  EXPECT_EQ(up.answered, clusters);
  EXPECT_EQ(up.failed, 0);
  EXPECT_EQ(up.stop_reason, "");
  EXPECT_EQ(count_status(records(run.path()), "ok"), clusters);

  const auto again = run_reason_stage(demo(), c, run.path());
  EXPECT_EQ(again.requests, 0);
  EXPECT_EQ(again.cache_hits, clusters);
  EXPECT_TRUE(server.violations().empty()) << server.violations().front();
}

// Only well-formed answers are cached: an unparsable reply and a failed query are asked again.
TEST(ReasoningStage, UnparsableAndFailedAnswersAreAskedAgain) {
  TempRun run;
  FakeVlmServer server;
  server.expect_schema = true;
  ReasoningConfig c = http_config("openai", server.openai_base_url());
  c.cache_dir = "";
  c.max_in_flight = 1;
  const int clusters = cluster_count(run.path());
  server.push({.body = "I am not sure what this is."});
  server.push({.status = 400, .body = reasoning::testing::error_body(400, "bad image")});
  for (int k = 2; k < clusters; ++k) server.push({.body = answer("box", "movable")});
  const auto first = run_reason_stage(demo(), c, run.path());
  EXPECT_EQ(first.unknown, 1);
  EXPECT_EQ(first.failed, 1);
  server.push({.body = answer("shelf", "immovable")});
  server.push({.body = answer("pallet", "movable")});
  const auto second = run_reason_stage(demo(), c, run.path());
  EXPECT_EQ(second.requests, 2);
  EXPECT_EQ(second.cache_hits, clusters - 2);
  EXPECT_EQ(second.answered, clusters);
  const auto recs = records(run.path());
  EXPECT_EQ(recs[0]["object_class"], "shelf");
  EXPECT_EQ(recs[1]["object_class"], "pallet");
  EXPECT_EQ(server.request_count(), clusters + 2);
  EXPECT_TRUE(server.violations().empty()) << server.violations().front();
}

// Every request rejected with 401: the stage stops within 5 requests (4 in flight), and every
// object ends failed with the one line that says what to fix.
TEST(ReasoningStage, AllUnauthorizedStopsWithinFiveRequests) {
  TempRun run;
  FakeVlmServer server;
  server.expect_schema = true;
  ::setenv("CTXMAP_TEST_OPENAI_KEY", "sk-wrong-key-000", 1);
  server.expected_openai_key = "sk-wrong-key-000";
  for (int k = 0; k < 10; ++k)
    server.push({.status = 401, .body = reasoning::testing::error_body(401, "invalid key")});
  ReasoningConfig c = http_config("openai", server.openai_base_url());
  c.backend.api_key_env = "CTXMAP_TEST_OPENAI_KEY";
  const int clusters = cluster_count(run.path());
  const auto s = run_reason_stage(demo(), c, run.path());
  ::unsetenv("CTXMAP_TEST_OPENAI_KEY");
  EXPECT_LE(server.request_count(), 5);
  EXPECT_EQ(s.requests, server.request_count());
  EXPECT_EQ(s.failed, clusters);
  const std::string line =
      "the endpoint rejected the API key (HTTP 401) 3 times in a row: check "
      "$CTXMAP_TEST_OPENAI_KEY";
  EXPECT_TRUE(contains(s.stop_reason, line)) << s.stop_reason;
  int with_line = 0;
  for (const auto& r : records(run.path())) {
    EXPECT_EQ(r["status"], "failed");
    with_line += contains(r["error"].get<std::string>(), line);
  }
  EXPECT_GE(with_line, clusters - 4);  // those in flight when it tripped keep their own 401
}

// The CLI as a user meets it: non-zero exit with the fail-fast line, reasoning.jsonl written.
TEST(ReasonCli, ExitsNonZeroWhenObjectsFail) {
  TempRun run;
  FakeVlmServer server;
  server.expect_schema = true;
  ::setenv("CTXMAP_TEST_OPENAI_KEY", "sk-wrong-key-111", 1);
  server.expected_openai_key = "sk-wrong-key-111";
  for (int k = 0; k < 10; ++k)
    server.push({.status = 403, .body = reasoning::testing::error_body(403, "forbidden")});
  const auto [rc, out] =
      run_cli("reason --recording " + ctxmap::testing::demo_recording().string() + " --run " +
              run.path().string() + " --backend openai --model gpt-test --base-url " +
              server.openai_base_url() + " --api-key-env CTXMAP_TEST_OPENAI_KEY");
  ::unsetenv("CTXMAP_TEST_OPENAI_KEY");
  EXPECT_NE(rc, 0) << out;
  EXPECT_TRUE(contains(out,
                       "ctxmap: error: the endpoint rejected the API key (HTTP 403) 3 "
                       "times in a row: check $CTXMAP_TEST_OPENAI_KEY"))
      << out;
  EXPECT_FALSE(contains(out, "sk-wrong-key-111")) << out;
  EXPECT_LE(server.request_count(), 5);
  EXPECT_EQ(count_status(records(run.path()), "failed"), cluster_count(run.path()));
}

// An --api-key-env naming an unset variable is an error before any request.
TEST(ReasonCli, UnsetKeyVariableIsAnErrorBeforeAnyRequest) {
  TempRun run;
  FakeVlmServer server;
  ::unsetenv("CTXMAP_TEST_UNSET_KEY");
  const auto [rc, out] =
      run_cli("reason --recording " + ctxmap::testing::demo_recording().string() + " --run " +
              run.path().string() + " --backend openai --model gpt-test --base-url " +
              server.openai_base_url() + " --api-key-env CTXMAP_TEST_UNSET_KEY");
  EXPECT_NE(rc, 0) << out;
  EXPECT_TRUE(contains(out, "$CTXMAP_TEST_UNSET_KEY")) << out;
  EXPECT_TRUE(contains(out, "not set")) << out;
  EXPECT_EQ(server.request_count(), 0);
  EXPECT_FALSE(fs::exists(run.path() / "reasoning.jsonl"));
}

// Retry-After: 100000 on every answer: each wait the stage makes is capped at max_backoff_s
// (measured through the sleep seam, so nothing really waits).
TEST(ReasoningStage, RetryAfterIsCappedAtMaxBackoff) {
  TempRun run;
  FakeVlmServer server;
  server.expect_schema = true;
  ReasoningConfig c = http_config("openai", server.openai_base_url());
  c.retry.max_attempts = 3;
  c.retry.initial_backoff_s = 0.05;
  c.retry.max_backoff_s = 1.5;
  c.max_in_flight = 1;
  const int clusters = cluster_count(run.path());
  for (int k = 0; k < 3 * clusters; ++k)
    server.push({.status = 429,
                 .body = reasoning::testing::error_body(429, "slow down"),
                 .retry_after = "100000"});
  std::mutex m;
  std::vector<double> sleeps;
  ReasonStageSeams seams;
  seams.sleep = [&](double s) {
    std::lock_guard lock(m);
    sleeps.push_back(s);
  };
  const auto s = run_reason_stage(demo(), c, run.path(), seams);
  EXPECT_EQ(s.failed, clusters);
  EXPECT_EQ(s.requests, 3 * clusters);  // 429 is no reason to stop the run
  ASSERT_EQ(static_cast<int>(sleeps.size()), 2 * clusters);
  for (double d : sleeps) EXPECT_EQ(d, 1.5);
  EXPECT_TRUE(contains(records(run.path())[0]["error"].get<std::string>(), "429"));
}

// The stage's deadline on an injected clock that only the retry waits advance: the first object
// uses it up, every object ends failed with the deadline's line, and nothing is sent after it.
TEST(ReasoningStage, DeadlineEndsTheRemainingObjectsFailed) {
  TempRun run;
  FakeVlmServer server;
  server.expect_schema = true;
  ReasoningConfig c = http_config("openai", server.openai_base_url());
  c.deadline_s = 3;
  c.max_in_flight = 1;
  c.retry.max_attempts = 10;
  c.retry.initial_backoff_s = 1;
  c.retry.max_backoff_s = 1;
  c.retry.jitter = 0;
  for (int k = 0; k < 10; ++k)
    server.push({.status = 500, .body = reasoning::testing::error_body(500, "busy")});
  std::atomic<double> now{50.0};
  ReasonStageSeams seams;
  seams.clock = [&] { return now.load(); };
  seams.sleep = [&](double s) { now = now + s; };
  const auto s = run_reason_stage(demo(), c, run.path(), seams);
  const int clusters = cluster_count(run.path());
  EXPECT_EQ(server.request_count(), 3);  // at 50, 51 and 52 s
  EXPECT_EQ(s.failed, clusters);
  const std::string line = "deadline passed (reasoning.deadline_s = 3 s)";
  EXPECT_TRUE(contains(s.stop_reason, line)) << s.stop_reason;
  for (const auto& r : records(run.path()))
    EXPECT_TRUE(contains(r["error"].get<std::string>(), line)) << r["error"];
}

// A cache that cannot be written keeps every answer (and warns): it costs requests, not answers.
TEST(ReasoningStage, CacheWriteFailureKeepsTheAnswer) {
  TempRun run;
  FakeVlmServer server;
  server.expect_schema = true;
  ReasoningConfig c = http_config("openai", server.openai_base_url());
  c.cache_dir = (run.path() / "not_a_directory").string();
  io::write_file_atomic(c.cache_dir, "a file where the cache directory should be");
  const int clusters = cluster_count(run.path());
  for (int k = 0; k < clusters; ++k) server.push({.body = answer("pallet", "movable")});
  ::testing::internal::CaptureStderr();
  const auto s = run_reason_stage(demo(), c, run.path());
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(s.answered, clusters);
  EXPECT_EQ(count_status(records(run.path()), "ok"), clusters);
  EXPECT_TRUE(contains(err, "not cached")) << err;
}

// An exception in a worker (here: a damaged mask file) is that object's failed record and a
// warning; every other object is answered and the run completes.
TEST(ReasoningStage, WorkerExceptionIsThatObjectsRecord) {
  TempRun run;
  const auto observations = association::read_observations(run.path() / "observations.json");
  const auto clusters = association::read_clusters(run.path() / "clusters.json");
  const int broken_frame = observations.at(clusters.at(0).observations.at(0)).frame;
  const fs::path broken = run.path() / "masks" / fmt::format("{:06d}.json", broken_frame);
  io::write_file_atomic(broken, "{ not json");
  std::set<int> hit;
  for (const auto& cl : clusters)
    for (int id : cl.observations)
      if (observations.at(id).frame == broken_frame) hit.insert(cl.id);
  ASSERT_LT(hit.size(), clusters.size());

  FakeVlmServer server;
  server.expect_schema = true;
  ReasoningConfig c = http_config("openai", server.openai_base_url());
  for (std::size_t k = 0; k < clusters.size(); ++k)
    server.push({.body = answer("pallet", "movable")});
  ::testing::internal::CaptureStderr();
  const auto s = run_reason_stage(demo(), c, run.path());
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(s.failed, static_cast<int>(hit.size()));
  EXPECT_EQ(s.answered, static_cast<int>(clusters.size() - hit.size()));
  for (const auto& r : records(run.path())) {
    const bool damaged = hit.count(r["cluster"].get<int>()) > 0;
    EXPECT_EQ(r["status"], damaged ? "failed" : "ok");
    if (damaged) {
      EXPECT_TRUE(contains(r["error"].get<std::string>(), broken.filename().string()))
          << r["error"];
    }
  }
  EXPECT_TRUE(contains(err, "warning")) << err;
}

TEST(ReasoningStage, ConfigIsValidatedFirst) {
  ReasoningConfig c;
  c.max_in_flight = 0;
  try {
    run_reason_stage(demo(), c, "/nonexistent/run");
    ADD_FAILURE() << "accepted";
  } catch (const core::Error& e) {
    EXPECT_EQ(e.location().field, "reasoning.max_in_flight") << e.what();
  }
  c = {};
  c.backend.base_url = "file:///etc/passwd";
  EXPECT_THROW(run_reason_stage(demo(), c, "/nonexistent/run"), core::Error);
}

TEST(ReasoningStage, PromptWithoutOntologyPlaceholderNamesTheFile) {
  TempRun run;
  const fs::path prompts = run.path() / "my_prompts";
  fs::create_directories(prompts);
  fs::copy_file(fs::path(CTXMAP_SOURCE_DIR) / "prompts" / "ontology.yaml",
                prompts / "ontology.yaml");
  io::write_file_atomic(prompts / "direct_json.txt", "What is it?\n{{output_format}}\n");
  ReasoningConfig c;
  c.prompts_dir = prompts.string();
  try {
    run_reason_stage(demo(), c, run.path());
    ADD_FAILURE() << "accepted";
  } catch (const core::Error& e) {
    EXPECT_EQ(e.location().file, (prompts / "direct_json.txt").string());
    EXPECT_TRUE(contains(e.what(), "{{ontology}}")) << e.what();
  }
  EXPECT_FALSE(fs::exists(run.path() / "reasoning.jsonl"));
  const auto resources = reason_stage_resources(c);
  EXPECT_EQ(resources,
            (std::vector<fs::path>{prompts / "direct_json.txt", prompts / "ontology.yaml"}));
  ReasoningConfig cot;
  cot.prompt = "cot";
  for (const auto& p : reason_stage_resources(cot)) EXPECT_TRUE(fs::is_regular_file(p)) << p;
  EXPECT_EQ(reason_stage_resources(cot).front().filename(), "cot_json.txt");
}

// prompt: cot under structured output: the schema sent starts with the reasoning field, and an
// answer that reasons first is a well-formed answer.
TEST(ReasoningStage, CotAsksForReasoningInsideTheJson) {
  TempRun run;
  FakeVlmServer server;
  server.expect_schema = true;
  ReasoningConfig c = http_config("openai", server.openai_base_url());
  c.prompt = "cot";
  const int clusters = cluster_count(run.path());
  const std::string reply = nlohmann::ordered_json{
      {"reasoning", "View 1: wooden slats on the floor. View 2: same."},
      {"object_class", "pallet"},
      {"movability", "movable"},
      {"short_explanation",
       "a loose pallet"}}.dump();
  for (int k = 0; k < clusters; ++k) server.push({.body = reply});
  const auto s = run_reason_stage(demo(), c, run.path());
  EXPECT_EQ(s.answered, clusters);
  const auto requests = server.requests();
  ASSERT_FALSE(requests.empty());
  const auto& schema = requests[0].body["response_format"]["json_schema"]["schema"];
  EXPECT_EQ(schema["required"][0], "reasoning");
  const std::string prompt = requests[0].body["messages"][0]["content"][0]["text"];
  EXPECT_TRUE(contains(prompt, "\"reasoning\": ")) << prompt;
  EXPECT_TRUE(server.violations().empty()) << server.violations().front();
}

}  // namespace
}  // namespace ctxmap::pipeline
