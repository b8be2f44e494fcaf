// The stage contract of `ctxmap run` (pipeline/stage.hpp): every stage's manifest lists every
// input its declaration names, with its hash, and a change to any declared input (a config key of
// the stage, a file of the recording, a prompt line, an ontology alias) re-runs that stage and
// the ones after it, and nothing before it, whether the recording is named by a relative or an
// absolute path.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>

#include "ctxmap/io/atomic_write.hpp"
#include "ctxmap/io/recording.hpp"
#include "ctxmap/io/scan_file.hpp"
#include "ctxmap/pipeline/reasoning_stage.hpp"
#include "ctxmap/pipeline/run.hpp"
#include "demo_recording.hpp"
#include "reasoning/fake_vlm_server.hpp"
#include "redone.hpp"
#include "temp_dir.hpp"

namespace ctxmap::pipeline {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::vector<std::string> kStages = {"slam", "segment", "cluster", "reason", "fuse", "eval"};

// The stages from `first` to the end.
std::vector<std::string> from(const std::string& first) {
  const auto it = std::find(kStages.begin(), kStages.end(), first);
  return {it, kStages.end()};
}

// Replaces the first occurrence of `what` in a text file.
void edit(const fs::path& file, const std::string& what, const std::string& with) {
  std::string text = io::read_file(file);
  const auto at = text.find(what);
  ASSERT_NE(at, std::string::npos) << what << " not in " << file;
  text.replace(at, what.size(), with);
  std::ofstream(file, std::ios::binary) << text;
}

class StageContract : public ::testing::Test {
 protected:
  void SetUp() override {
    rec_ = tmp_.path() / "rec";
    fs::copy(ctxmap::testing::demo_recording(), rec_, fs::copy_options::recursive);
    prompts_ = tmp_.path() / "prompts";
    fs::copy(CTXMAP_SOURCE_DIR "/prompts", prompts_, fs::copy_options::recursive);
    config_.reasoning.prompts_dir = prompts_.string();
    out_ = tmp_.path() / "run";
    quiet_.quiet = true;
  }
  std::vector<std::string> run() { return redone(run_pipeline(rec_, out_, config_, quiet_)); }

  ctxmap::testing::TempDir tmp_;
  fs::path rec_, prompts_, out_;
  PipelineConfig config_;  // built-in segmenter, SLAM, oracle VLM
  RunOptions quiet_;
};

TEST_F(StageContract, ManifestListsEveryDeclaredInputWithItsHash) {
  ASSERT_EQ(run(), kStages);
  const io::Recording rec = io::Recording::open(rec_);
  for (const Stage& stage : pipeline_stages(rec, out_, config_, quiet_)) {
    const json m = json::parse(io::read_file(out_ / "stages" / (stage.name + ".json")));
    std::set<std::string> declared;
    for (const auto& f : stage.inputs.run_files) declared.insert("run:" + f.generic_string());
    for (const auto& d : stage.inputs.run_dirs)
      for (const auto& e : fs::recursive_directory_iterator(out_ / d))
        if (e.is_regular_file())
          declared.insert("run:" + fs::relative(e.path(), out_).generic_string());
    for (const auto& f : stage.inputs.recording_files)
      declared.insert("recording:" + f.generic_string());
    for (const auto& f : stage.inputs.resources) declared.insert("resource:" + f.generic_string());
    std::set<std::string> listed;
    for (const auto& [key, hash] : m.at("inputs").items()) {
      listed.insert(key);
      EXPECT_EQ(hash.get<std::string>().size(), 64u) << stage.name << " " << key;
    }
    EXPECT_EQ(listed, declared) << stage.name;
    EXPECT_FALSE(stage.inputs.config.empty()) << stage.name;
  }
  // What the issue found missing: the reason stage's prompt and ontology, every scan for SLAM.
  const json reason = json::parse(io::read_file(out_ / "stages" / "reason.json"));
  EXPECT_TRUE(reason.at("inputs").contains("resource:" + (prompts_ / "direct_json.txt").string()));
  EXPECT_TRUE(reason.at("inputs").contains("resource:" + (prompts_ / "ontology.yaml").string()));
  const json slam = json::parse(io::read_file(out_ / "stages" / "slam.json"));
  std::size_t scans = 0;
  for (const auto& [key, hash] : slam.at("inputs").items()) scans += key.find("scans/") != key.npos;
  EXPECT_EQ(scans, rec.frames().size() * rec.calibration().lasers.size());
}

TEST_F(StageContract, ConfigKeyOfAStageRerunsItAndTheStagesAfter) {
  ASSERT_EQ(run(), kStages);
  EXPECT_TRUE(run().empty());
  // A key only eval reads (map completeness) re-runs eval alone.
  config_.eval.completeness_min_hits = 4;
  EXPECT_EQ(run(), from("eval"));
  // The truth tolerance also labels the map points of the segment stage (its stage metrics and the
  // oracles): the first stage that reads it re-runs.
  config_.eval.tolerance_m = 0.11;
  EXPECT_EQ(run(), from("segment"));
  config_.fusion.tolerance_cells = 5;
  EXPECT_EQ(run(), from("fuse"));
  config_.reasoning.views.max_views = 2;
  EXPECT_EQ(run(), from("reason"));
  config_.association.clustering.iou_threshold = 0.31;
  EXPECT_EQ(run(), from("cluster"));
  config_.perception.map_points_range = 9.0;
  EXPECT_EQ(run(), from("segment"));
  config_.map.resolution = 0.04;
  EXPECT_EQ(run(), from("slam"));
  EXPECT_TRUE(run().empty());
}

TEST_F(StageContract, PromptLineAndOntologyAliasRerunReasonOnwards) {
  ASSERT_EQ(run(), kStages);
  edit(prompts_ / "direct_json.txt", "\n", "\nAnswer carefully.\n");
  EXPECT_EQ(run(), from("reason"));
  EXPECT_TRUE(run().empty());
  edit(prompts_ / "ontology.yaml", "pallet standing on the floor, box,",
       "pallet standing on the floor, box or crate,");
  EXPECT_EQ(run(), from("reason"));
}

TEST_F(StageContract, ChangedRecordingIsNoticedByRelativeAndAbsolutePath) {
  ASSERT_EQ(run(), kStages);
  const io::Recording rec = io::Recording::open(rec_);
  // The same recording by a relative path is the same input.
  const fs::path cwd = fs::current_path();
  fs::current_path(tmp_.path());
  const fs::path relative = "rec";
  EXPECT_TRUE(redone(run_pipeline(relative, "run", config_, quiet_)).empty());

  // One scan's range changed (a NaN, as a failing sensor writes): SLAM and everything after.
  {
    const fs::path scan = rec_ / rec.frames()[40].scans[0];
    std::vector<float> ranges = io::read_scan(scan);
    ranges[ranges.size() / 2] = std::numeric_limits<float>::quiet_NaN();
    io::write_scan_binary(scan, ranges);
  }
  EXPECT_EQ(redone(run_pipeline(relative, "run", config_, quiet_)), from("slam"));
  // One odometry value: frames.csv, read by every stage.
  {
    std::string csv = io::read_file(rec_ / "frames.csv");
    const auto row = csv.find("\n100,");
    ASSERT_NE(row, std::string::npos);
    const auto odom_x_end = csv.find(',', csv.find(',', csv.find(',', row + 1) + 1) + 1);
    char& last_digit = csv[odom_x_end - 1];
    ASSERT_TRUE(std::isdigit(static_cast<unsigned char>(last_digit)));
    last_digit = last_digit == '9' ? '8' : static_cast<char>(last_digit + 1);
    std::ofstream(rec_ / "frames.csv", std::ios::binary) << csv;
  }
  EXPECT_EQ(redone(run_pipeline(relative, "run", config_, quiet_)), from("slam"));
  fs::current_path(cwd);
  // One image, by the absolute path: SLAM does not read images, the segment stage does.
  std::size_t with_image = 0;
  while (rec.frames()[with_image].image.empty()) ++with_image;
  const fs::path image = rec_ / rec.frames()[with_image].image;
  cv::Mat pixels = cv::imread(image.string());
  cv::rectangle(pixels, {0, 0, 40, 40}, {0, 0, 255}, cv::FILLED);
  ASSERT_TRUE(cv::imwrite(image.string(), pixels));
  EXPECT_EQ(run(), from("segment"));
  EXPECT_TRUE(run().empty());
}

// `ctxmap run` as a user meets it: the VLM endpoint is down, so the run writes its map with the
// objects unknown but exits non-zero, and its reason stage gets no manifest; the same command
// with the endpoint back sends the failed objects' requests and exits 0.
TEST(RunCli, EndpointDownThenUpRetriesTheFailedObjectsAndExitsZero) {
  ctxmap::testing::TempDir tmp;
  const fs::path rec = ctxmap::testing::demo_recording();
  int port = 0;
  {
    reasoning::testing::FakeVlmServer probe;  // gone at the end of the block: refused
    port = probe.port();
  }
  std::ofstream(tmp / "vlm.yaml") << "reasoning:\n  backend:\n    backend: openai\n"
                                  << "    model: gpt-test\n    base_url: http://127.0.0.1:" << port
                                  << "/v1\n    timeout_s: 2\n  retry:\n"
                                  << "    initial_backoff_s: 0.05\n    max_backoff_s: 0.1\n";
  const std::string cmd = std::string(CTXMAP_BINARY) + " run --recording " + rec.string() +
                          " --out " + (tmp / "run").string() + " --config " +
                          (tmp / "vlm.yaml").string() + " > " + (tmp / "log").string() + " 2>&1";
  const int down = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(down));
  EXPECT_NE(WEXITSTATUS(down), 0);
  const std::string log = io::read_file(tmp / "log");
  EXPECT_NE(log.find("stage reason is incomplete"), std::string::npos) << log;
  EXPECT_NE(log.find("could not connect"), std::string::npos) << log;
  EXPECT_TRUE(fs::exists(tmp / "run" / "semantic_map.csv"));
  EXPECT_FALSE(fs::exists(tmp / "run" / "stages" / "reason.json"));
  const json first = json::parse(io::read_file(tmp / "run" / "reasoning_summary.json"));
  const int objects = first.at("objects").get<int>();
  ASSERT_GT(objects, 0);
  EXPECT_EQ(first.at("failed").get<int>(), objects);

  reasoning::testing::FakeVlmServer server(port);
  for (int k = 0; k < objects; ++k)
    server.push({.body = R"({"object_class": "pallet", "movability": "movable",)"
                         R"( "short_explanation": "seen"})"});
  const int up = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(up));
  EXPECT_EQ(WEXITSTATUS(up), 0) << io::read_file(tmp / "log");
  EXPECT_EQ(server.request_count(), objects);
  EXPECT_TRUE(fs::exists(tmp / "run" / "stages" / "reason.json"));
  const std::string rerun = io::read_file(tmp / "log");
  EXPECT_NE(rerun.find("slam     unchanged, skipped"), std::string::npos) << rerun;
  const json second = json::parse(io::read_file(tmp / "run" / "reasoning_summary.json"));
  EXPECT_EQ(second.at("answered").get<int>(), objects);
}

}  // namespace
}  // namespace ctxmap::pipeline
