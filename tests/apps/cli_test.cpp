// The CLI as a user meets it: help, one-line errors naming file, line and field, non-zero exits,
// and no output left behind when a command fails, and `ctxmap run` resuming after a SIGKILL.
#include <arpa/inet.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "demo_recording.hpp"
#include "run_command.hpp"
#include "small_scene.hpp"
#include "temp_dir.hpp"

namespace {

namespace fs = std::filesystem;

using ctxmap::testing::TempDir;
using Result = ctxmap::testing::CommandResult;  // out: stdout and stderr together

Result run(const std::string& args) {
  return ctxmap::testing::run_command(std::string(CTXMAP_BINARY) + " " + args + " 2>&1");
}

// The command names `ctxmap --help` lists under its subcommands heading.
std::vector<std::string> help_commands() {
  std::istringstream in(run("--help").out);
  std::vector<std::string> names;
  bool listing = false;
  for (std::string line; std::getline(in, line);) {
    std::string lower = line;
    std::transform(lower.begin(), lower.end(), lower.begin(), ::tolower);
    if (lower.rfind("subcommands:", 0) == 0) {
      listing = true;
    } else if (listing && line.rfind("  ", 0) == 0 && line.size() > 2 && line[2] != ' ') {
      std::istringstream words(line);
      std::string name;
      words >> name;
      names.push_back(name);
    } else if (listing && !line.empty() && line[0] != ' ') {
      listing = false;
    }
  }
  return names;
}

TEST(Cli, HelpListsTheCommands) {
  const Result r = run("--help");
  EXPECT_EQ(r.code, 0);
  const auto names = help_commands();
  for (const char* cmd : {"simulate", "check", "overview", "slam", "trajectory-eval", "segment",
                          "cluster", "reason", "vlm-check", "run", "eval", "study", "config"})
    EXPECT_NE(std::find(names.begin(), names.end(), cmd), names.end()) << cmd << "\n" << r.out;
  EXPECT_EQ(run("simulate --help").code, 0);
  EXPECT_NE(run("no-such-command").code, 0);
}

// README's CLI table shows every command `ctxmap --help` lists, so a new command cannot go
// undocumented.
TEST(Cli, ReadmeShowsEveryCommand) {
  std::ifstream in(std::string(CTXMAP_SOURCE_DIR) + "/README.md");
  ASSERT_TRUE(in) << "README.md not found";
  const std::string readme((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto names = help_commands();
  ASSERT_GE(names.size(), 10u);
  for (const auto& name : names)
    EXPECT_NE(readme.find("ctxmap " + name + " "), std::string::npos)
        << "README.md lacks a line for `ctxmap " << name << "`";
  EXPECT_EQ(readme.find("(in progress)"), std::string::npos);
}

TEST(Cli, MalformedSceneFailsWithFileLineFieldAndLeavesNoOutput) {
  TempDir tmp("cli");
  const fs::path scene = tmp.path() / "broken.yaml";
  std::ofstream(scene) << "name: broken\nhall:\n  size_x: 20\n  size_y: -3\n"
                          "route: {waypoints: [{x: 1, y: 1}, {x: 2, y: 1}]}\n";
  const fs::path out = tmp.path() / "rec";
  const Result r = run("simulate --scene " + scene.string() + " --out " + out.string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("broken.yaml:4: hall.size_y"), std::string::npos) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << "one line: " << r.out;
  EXPECT_FALSE(fs::exists(out));
  for (const auto& e : fs::directory_iterator(tmp.path()))
    EXPECT_EQ(e.path().filename().string().find("rec"), std::string::npos) << e.path();
}

TEST(Cli, UnknownSceneKeyIsAnError) {
  TempDir tmp("cli");
  const fs::path scene = tmp.path() / "typo.yaml";
  std::ofstream(scene)
      << "name: t\nroute:\n  sped: 0.4\n  waypoints: [{x: 1, y: 1}, {x: 2, y: 1}]\n";
  const Result r =
      run("simulate --scene " + scene.string() + " --out " + (tmp.path() / "o").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("typo.yaml:3: route.sped: unknown key"), std::string::npos) << r.out;
}

TEST(Cli, SimulateCheckAndOverviewOnASmallScene) {
  TempDir tmp("cli");
  const fs::path scene = tmp.path() / "small.yaml";
  std::ofstream(scene) << ctxmap::testing::kSmallSceneYaml;
  const fs::path rec = tmp.path() / "rec";
  Result r = run("simulate --scene " + scene.string() + " --out " + rec.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("frames"), std::string::npos);
  // A second run refuses to overwrite without --force.
  EXPECT_EQ(run("simulate --scene " + scene.string() + " --out " + rec.string()).code, 1);
  EXPECT_EQ(run("simulate --scene " + scene.string() + " --out " + rec.string() + " --force").code,
            0);
  r = run("check --recording " + rec.string());
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("ground truth: "), std::string::npos);
  const fs::path png = tmp.path() / "plan.png";
  EXPECT_EQ(run("overview --recording " + rec.string() + " --out " + png.string()).code, 0);
  EXPECT_GT(fs::file_size(png), 1000u);
  const fs::path frame = tmp.path() / "frame.png";
  EXPECT_EQ(run("overview --recording " + rec.string() + " --frame 0 --out " + frame.string()).code,
            0);
  EXPECT_TRUE(fs::exists(frame));
  r = run("overview --recording " + rec.string() + " --frame 99999 --out " + frame.string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("past the last frame"), std::string::npos) << r.out;
}

TEST(Cli, ConfigDefaultsAndCheck) {
  Result r = run("config defaults");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("simulate:"), std::string::npos);
  EXPECT_NE(r.out.find("jpeg_quality: 92  #"), std::string::npos) << r.out;
  TempDir tmp("cli");
  const fs::path cfg = tmp.path() / "c.yaml";
  std::ofstream(cfg) << "simulate:\n  jpeg_quality: 80\n  image_fromat: png\n";
  r = run("config check " + cfg.string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("c.yaml:3: simulate.image_fromat: unknown key"), std::string::npos) << r.out;
  std::ofstream(cfg) << "simulate:\n  image_format: png\n";
  EXPECT_EQ(run("config check " + cfg.string()).code, 0);
}

TEST(Cli, MissingRecordingNamesThePath) {
  const Result r = run("check --recording /nonexistent/rec");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("/nonexistent/rec"), std::string::npos) << r.out;
}

}  // namespace

namespace {

TEST(Cli, ConfigRangeErrorsNameTheLine) {
  TempDir tmp("cli");
  const fs::path cfg = tmp.path() / "c.yaml";
  std::ofstream(cfg) << "simulate:\n  jpeg_quality: 0\n";
  const Result r = run("config check " + cfg.string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("c.yaml:2: simulate.jpeg_quality: must be in [1, 100]"), std::string::npos)
      << r.out;
}

}  // namespace

namespace {

TEST(Cli, SlamOnACarmenLogWritesTheMapAndEvaluates) {
  const fs::path log = fs::path(CTXMAP_SHARED_DATA_DIR) / "slam" / "csail" / "csail-noisy-odom.log";
  if (!fs::exists(log)) GTEST_SKIP() << "no shared data at " << log;
  TempDir tmp("cli");
  Result r = run("slam --carmen " + log.string() + " --out " + (tmp.path() / "run").string() +
                 " --particles 10");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("integrated"), std::string::npos) << r.out;
  for (const char* f :
       {"poses.csv", "gm_points.csv", "map.yaml", "map.pgm", "map.png", "slam_summary.json"})
    EXPECT_TRUE(fs::exists(tmp.path() / "run" / f)) << f;
  const fs::path ref = log.parent_path() / "csail-reference.poses";
  r = run("trajectory-eval --estimate " + (tmp.path() / "run" / "poses.csv").string() +
          " --reference " + ref.string() + " --json " + (tmp.path() / "eval.json").string());
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("ATE"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(tmp.path() / "eval.json"));
}

TEST(Cli, SlamInputErrorsAreOneLine) {
  TempDir tmp("cli");
  Result r = run("slam --out " + (tmp.path() / "o").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("exactly one of --recording and --carmen"), std::string::npos) << r.out;
  const fs::path bad = tmp.path() / "bad.log";
  std::ofstream(bad) << "FLASER 3 1.0 2.0\n";
  r = run("slam --carmen " + bad.string() + " --out " + (tmp.path() / "o").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("bad.log:1"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(tmp.path() / "o"));
  r = run("slam --carmen " + bad.string() + " --oracle --out " + (tmp.path() / "o").string());
  EXPECT_NE(r.code, 0);
}

}  // namespace

namespace {

// A loopback TCP port that takes connections (the kernel completes them from the backlog) and
// never answers, so a VLM request to it blocks for as long as the client is willing to wait.
class SilentServer {
 public:
  SilentServer() {
    fd_ = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t len = sizeof addr;
    if (fd_ < 0 || bind(fd_, reinterpret_cast<sockaddr*>(&addr), len) != 0 ||
        listen(fd_, 64) != 0 || getsockname(fd_, reinterpret_cast<sockaddr*>(&addr), &len) != 0)
      return;
    port_ = ntohs(addr.sin_port);
  }
  ~SilentServer() {
    if (fd_ >= 0) close(fd_);
  }
  SilentServer(const SilentServer&) = delete;
  SilentServer& operator=(const SilentServer&) = delete;
  int port() const { return port_; }

 private:
  int fd_ = -1;
  int port_ = 0;
};

// `ctxmap run` killed with SIGKILL inside its reason stage, then run again: the completed stages
// are not redone, the interrupted one is, and the run finishes with every artifact. The first run
// asks a VLM that never answers, so once stages/cluster.json appears the process can only be
// inside the reason stage: no guess about how long any stage takes.
TEST(Cli, RunKilledMidwayResumesWithoutRedoingCompletedStages) {
  TempDir dir("cli");
  SilentServer vlm;
  ASSERT_GT(vlm.port(), 0);
  const std::string rec = ctxmap::testing::demo_recording().string();
  const fs::path out = dir.path() / "run";
  const fs::path config = dir.path() / "silent_vlm.yaml";
  std::ofstream(config) << "reasoning:\n  max_in_flight: 1\n  backend:\n    backend: openai\n"
                        << "    model: silent\n    api_key_env: CTXMAP_TEST_SILENT_KEY\n"
                        << "    base_url: http://127.0.0.1:" << vlm.port() << "/v1\n"
                        << "    timeout_s: 3600\n";
  setenv("CTXMAP_TEST_SILENT_KEY", "not-a-secret", 1);
  const std::string binary = CTXMAP_BINARY;
  std::vector<std::string> args = {binary,  "run",        "--recording", rec,
                                   "--out", out.string(), "--config",    config.string()};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, binary.c_str(), &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  // Polls for the manifest of the last stage before reason; the bound only stops a broken run
  // from hanging the test, it is not a performance expectation.
  const fs::path cluster_done = out / "stages" / "cluster.json";
  int status = 0;
  bool exited = false;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::minutes(30);
  while (!fs::exists(cluster_done) && std::chrono::steady_clock::now() < give_up) {
    if (waitpid(pid, &status, WNOHANG) == pid) {
      exited = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_FALSE(exited) << "ctxmap run exited before it reached the reason stage";
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  ASSERT_TRUE(fs::exists(cluster_done)) << "cluster never completed";
  ASSERT_TRUE(WIFSIGNALED(status)) << "ctxmap run finished although its VLM never answered";
  EXPECT_FALSE(fs::exists(out / "stages" / "reason.json"));

  // The default configuration (oracle VLM) changes only the reasoning section.
  const Result again = run("run --recording " + rec + " --out " + out.string());
  ASSERT_EQ(again.code, 0) << again.out;
  for (const char* stage : {"slam     unchanged, skipped", "segment  unchanged, skipped",
                            "cluster  unchanged, skipped"})
    EXPECT_NE(again.out.find(stage), std::string::npos) << stage << "\n" << again.out;
  EXPECT_EQ(again.out.find("reason   unchanged, skipped"), std::string::npos) << again.out;
  EXPECT_TRUE(fs::exists(out / "stages" / "reason.json"));
  for (const char* f : {"semantic_map.ply", "objects.json", "metrics.json", "run_summary.json"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
}

}  // namespace
