// Every reasoning key with a bound or rule: a config file with a bad value fails where it is read,
// naming file, line and key; the same config built in code fails run_reason_stage before it reads
// anything, naming the same key.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <string>

#include "ctxmap/core/config_fields.hpp"
#include "ctxmap/core/error.hpp"
#include "ctxmap/io/atomic_write.hpp"
#include "ctxmap/pipeline/config.hpp"
#include "ctxmap/pipeline/reasoning_stage.hpp"
#include "temp_dir.hpp"

namespace ctxmap::pipeline {
namespace {

namespace fs = std::filesystem;

struct Bad {
  std::string yaml;   // the reasoning section, its bad value on the last line
  std::string field;  // dotted below reasoning
};

const std::vector<Bad>& bad_values() {
  static const std::vector<Bad> cases = {
      {"max_in_flight: 0", "max_in_flight"},
      {"max_in_flight: -3", "max_in_flight"},
      {"deadline_s: 0", "deadline_s"},
      {"fail_fast_after: 0", "fail_fast_after"},
      {"retry:\n  max_attempts: 0", "retry.max_attempts"},
      {"retry:\n  jitter: 1.5", "retry.jitter"},
      {"retry:\n  jitter: -0.1", "retry.jitter"},
      {"retry:\n  initial_backoff_s: -1", "retry.initial_backoff_s"},
      {"retry:\n  initial_backoff_s: 4\n  max_backoff_s: 2", "retry.max_backoff_s"},
      {"composite:\n  jpeg_quality: 101", "composite.jpeg_quality"},
      {"noisy:\n  class_rate: 1.5", "noisy.class_rate"},
      {"noisy:\n  synonym_rate: -0.1", "noisy.synonym_rate"},
      {"noisy:\n  seed: -1", "noisy.seed"},
      {"composite:\n  jpeg_quality: 0", "composite.jpeg_quality"},
      {"composite:\n  max_side: 0", "composite.max_side"},
      {"composite:\n  mask_alpha: 2", "composite.mask_alpha"},
      {"views:\n  max_views: 0", "views.max_views"},
      {"views:\n  min_mask_area: -1", "views.min_mask_area"},
      {"backend:\n  timeout_s: 0", "backend.timeout_s"},
      {"backend:\n  timeout_s: -1", "backend.timeout_s"},
      {"backend:\n  base_url: file:///etc/passwd", "backend.base_url"},
      {"backend:\n  base_url: api.openai.com/v1", "backend.base_url"},
      {"backend:\n  max_tokens_field: tokens", "backend.max_tokens_field"},
  };
  return cases;
}

// A config file holding `text`, in a temporary directory removed with it.
struct TempFile {
  ctxmap::testing::TempDir dir{"reasoning-config"};
  fs::path path = dir / "config.yaml";
  explicit TempFile(const std::string& text) { io::write_file_atomic(path, text); }
};

std::string indent(const std::string& text) {
  std::string out = "  ";
  for (char c : text) out += c == '\n' ? std::string("\n  ") : std::string(1, c);
  return out;
}

// The file as a user writes it: the bad value on line 2 + its line in the section.
TEST(ReasoningConfigFile, EveryBadValueNamesFileLineAndKey) {
  for (const Bad& b : bad_values()) {
    SCOPED_TRACE(b.yaml);
    const TempFile file("# pipeline\nreasoning:\n" + indent(b.yaml) + "\n");
    const int line = 3 + static_cast<int>(std::count(b.yaml.begin(), b.yaml.end(), '\n'));
    try {
      load_config(file.path.string());
      ADD_FAILURE() << "accepted";
    } catch (const core::Error& e) {
      EXPECT_EQ(e.location().file, file.path.string());
      EXPECT_EQ(e.location().line, line);
      EXPECT_EQ(e.location().field, "reasoning." + b.field);
      const std::string what = e.what();
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
      EXPECT_NE(what.find(file.path.string() + ":" + std::to_string(line)), std::string::npos)
          << what;
    }
  }
}

TEST(ReasoningConfigFile, BoundaryValuesAreAccepted) {
  const TempFile file(
      "reasoning:\n  max_in_flight: 1\n  deadline_s: 0.5\n  fail_fast_after: 1\n"
      "  retry:\n    max_attempts: 1\n    jitter: 1\n    initial_backoff_s: 0\n"
      "    max_backoff_s: 0\n  composite:\n    jpeg_quality: 100\n  views:\n    max_views: 1\n"
      "  backend:\n    backend: openai\n    base_url: http://127.0.0.1:8000/v1\n"
      "    timeout_s: 0.001\n    max_tokens_field: max_tokens\n");
  const PipelineConfig c = load_config(file.path.string());
  EXPECT_EQ(c.reasoning.max_in_flight, 1);
  EXPECT_EQ(c.reasoning.retry.jitter, 1.0);
  EXPECT_EQ(c.reasoning.backend.max_tokens_field, "max_tokens");
  EXPECT_NO_THROW(core::validate(c.reasoning, "reasoning"));
}

// A config built in code meets the same bounds through core::validate, which run_reason_stage
// calls first (tests/pipeline/reasoning_stage_test.cpp shows the stage does).
TEST(ReasoningConfigInCode, ValidateNamesTheSameKeys) {
  const std::vector<std::pair<std::function<void(ReasoningConfig&)>, std::string>> cases = {
      {[](ReasoningConfig& c) { c.max_in_flight = 0; }, "max_in_flight"},
      {[](ReasoningConfig& c) { c.deadline_s = 0; }, "deadline_s"},
      {[](ReasoningConfig& c) { c.fail_fast_after = 0; }, "fail_fast_after"},
      {[](ReasoningConfig& c) { c.retry.max_attempts = 0; }, "retry.max_attempts"},
      {[](ReasoningConfig& c) { c.retry.jitter = 1.5; }, "retry.jitter"},
      {[](ReasoningConfig& c) { c.retry.max_backoff_s = 0.1; }, "retry.max_backoff_s"},
      {[](ReasoningConfig& c) { c.composite.jpeg_quality = 101; }, "composite.jpeg_quality"},
      {[](ReasoningConfig& c) { c.composite.max_side = 0; }, "composite.max_side"},
      {[](ReasoningConfig& c) { c.views.max_views = 0; }, "views.max_views"},
      {[](ReasoningConfig& c) { c.backend.timeout_s = -1; }, "backend.timeout_s"},
      {[](ReasoningConfig& c) { c.backend.base_url = "file:///etc/passwd"; }, "backend.base_url"},
      {[](ReasoningConfig& c) { c.prompt = "verbose"; }, "prompt"},
  };
  EXPECT_NO_THROW(core::validate(ReasoningConfig{}, "reasoning"));
  for (const auto& [change, field] : cases) {
    SCOPED_TRACE(field);
    ReasoningConfig c;
    change(c);
    try {
      core::validate(c, "reasoning");
      ADD_FAILURE() << "accepted";
    } catch (const core::Error& e) {
      EXPECT_EQ(e.location().field, "reasoning." + field);
      EXPECT_TRUE(e.location().file.empty());
    }
  }
}

TEST(ReasoningConfigFile, DefaultsDocumentTheNewKeys) {
  const std::string text = core::describe_defaults(ReasoningConfig{});
  for (const char* key : {"deadline_s: 3600", "fail_fast_after: 3", "max_tokens_field: auto"})
    EXPECT_NE(text.find(key), std::string::npos) << key << "\n" << text;
}

}  // namespace
}  // namespace ctxmap::pipeline
