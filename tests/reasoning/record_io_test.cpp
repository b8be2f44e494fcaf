// reasoning.jsonl: the writer and reader agree byte for byte, the status is a closed set, and a
// malformed line is reported with its file and line.
#include "ctxmap/reasoning/record_io.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "ctxmap/core/error.hpp"
#include "ctxmap/io/atomic_write.hpp"
#include "temp_dir.hpp"

namespace ctxmap::reasoning {
namespace {

namespace fs = std::filesystem;

using ctxmap::testing::TempDir;

std::vector<ObjectRecord> sample() {
  ObjectRecord ok;
  ok.cluster = 3;
  ok.views = {{12, 40, 2}, {15, 44, 0}};
  ok.backend = "openai";
  ok.model = "gpt-test";
  ok.prompt = "cot";
  ok.prompt_sha256 = std::string(64, 'a');
  ok.answer.object_class = "pallet jack";
  ok.answer.movability = core::Movability::kMovable;
  ok.answer.explanation = "forks and a handle; \"quoted\"\nsecond line";
  ok.answer.properties = {{"functional_state", "idle"}};
  ok.answer.status = AnswerStatus::kOk;
  ok.answer.reason = "no 'x' string";
  ok.status = RecordStatus::kOk;
  ok.raw_text = R"({"reasoning": "…", "object_class": "pallet jack"})";
  ok.tokens_in = 1234;
  ok.tokens_out = 56;
  ok.attempts = 2;
  ok.latency_s = 1.0 / 3.0;
  ok.cache_hit = false;

  ObjectRecord unknown;
  unknown.cluster = 4;
  unknown.backend = "oracle";
  unknown.status = RecordStatus::kUnknown;
  unknown.answer.reason = "majority of the cluster is structure (walls, floor)";
  unknown.cache_hit = true;

  ObjectRecord failed;
  failed.cluster = 9;
  failed.backend = "gemini";
  failed.status = RecordStatus::kFailed;
  failed.error = "after 4 attempts: gemini: HTTP 503";
  failed.attempts = 4;
  return {ok, unknown, failed};
}

TEST(RecordIo, RoundTripIsByteIdentical) {
  TempDir dir("record-io");
  const auto records = sample();
  write_records(dir.path() / "reasoning.jsonl", records);
  const std::string bytes = io::read_file(dir.path() / "reasoning.jsonl");
  const auto back = read_records(dir.path() / "reasoning.jsonl");
  ASSERT_EQ(back.size(), records.size());
  EXPECT_EQ(back[0].cluster, 3);
  EXPECT_EQ(back[0].views.size(), 2u);
  EXPECT_EQ(back[0].views[1].frame, 44);
  EXPECT_EQ(back[0].answer.object_class, "pallet jack");
  EXPECT_EQ(back[0].answer.movability, core::Movability::kMovable);
  EXPECT_EQ(back[0].answer.explanation, records[0].answer.explanation);
  EXPECT_EQ(back[0].answer.properties.at("functional_state"), "idle");
  EXPECT_EQ(back[0].latency_s, 1.0 / 3.0);
  EXPECT_EQ(back[0].status, RecordStatus::kOk);
  EXPECT_EQ(back[1].status, RecordStatus::kUnknown);
  EXPECT_EQ(back[1].answer.object_class, core::kUnknownClass);
  EXPECT_TRUE(back[1].cache_hit);
  EXPECT_EQ(back[2].status, RecordStatus::kFailed);
  EXPECT_EQ(back[2].error, records[2].error);
  write_records(dir.path() / "again.jsonl", back);
  EXPECT_EQ(io::read_file(dir.path() / "again.jsonl"), bytes);
  // One line per record, keys sorted (the layout earlier runs wrote).
  EXPECT_EQ(std::count(bytes.begin(), bytes.end(), '\n'), 3);
  EXPECT_EQ(bytes.rfind("{\"attempts\":2,\"backend\":\"openai\",\"cache_hit\":false,", 0), 0u)
      << bytes.substr(0, 80);
}

TEST(RecordIo, StatusNamesAreAClosedSet) {
  for (RecordStatus s : {RecordStatus::kOk, RecordStatus::kUnknown, RecordStatus::kFailed})
    EXPECT_EQ(parse_record_status(to_string(s)), s);
  EXPECT_EQ(to_string(RecordStatus::kFailed), "failed");
  EXPECT_FALSE(parse_record_status("OK"));
  EXPECT_FALSE(parse_record_status(""));
  EXPECT_EQ(record_status(AnswerStatus::kOk), RecordStatus::kOk);
  EXPECT_EQ(record_status(AnswerStatus::kUnknown), RecordStatus::kUnknown);
}

// Line 3 is broken in each way; the error names the file, the line and (where known) the field.
TEST(RecordIo, MalformedLinesNameFileAndLine) {
  TempDir dir("record-io");
  const fs::path path = dir.path() / "reasoning.jsonl";
  write_records(path, sample());
  const std::string good = io::read_file(path);
  const std::string first_two = good.substr(0, good.find('\n', good.find('\n') + 1) + 1);
  const auto third = nlohmann::json::parse(good.substr(first_two.size()));
  struct Case {
    std::string line, field, text;
  };
  auto with = [&](const char* key, nlohmann::json value) {
    auto j = third;
    j[key] = std::move(value);
    return j.dump();
  };
  auto without = [&](const char* key) {
    auto j = third;
    j.erase(key);
    return j.dump();
  };
  const std::vector<Case> cases = {
      {"{\"cluster\": 1", "", "malformed"},
      {with("status", "done"), "status", "unknown status 'done'"},
      {with("movability", "flying"), "movability", "unknown movability"},
      {with("cluster", "nine"), "", "malformed"},
      {without("raw_text"), "", "raw_text"},
      {"[1, 2]", "", "malformed"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.line);
    io::write_file_atomic(path, first_two + c.line + "\n");
    try {
      read_records(path);
      ADD_FAILURE() << "no error";
    } catch (const core::Error& e) {
      EXPECT_EQ(e.location().file, path.string());
      EXPECT_EQ(e.location().line, 3);
      EXPECT_EQ(e.location().field, c.field);
      EXPECT_NE(std::string(e.what()).find(c.text), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(read_records(dir.path() / "missing.jsonl"), core::Error);
}

// The write is atomic: where it cannot write it fails and leaves nothing behind; a rewrite
// replaces the old file whole and leaves no temporary file.
TEST(RecordIo, WriteIsAtomic) {
  TempDir dir("record-io");
  io::write_file_atomic(dir.path() / "blocker", "a file, not a directory");
  EXPECT_THROW(write_records(dir.path() / "blocker" / "reasoning.jsonl", sample()), core::Error);
  write_records(dir.path() / "reasoning.jsonl", sample());
  write_records(dir.path() / "reasoning.jsonl", {sample()[2]});
  EXPECT_EQ(read_records(dir.path() / "reasoning.jsonl").size(), 1u);
  int files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir.path())) ++files;
  EXPECT_EQ(files, 2);  // blocker and reasoning.jsonl
}

}  // namespace
}  // namespace ctxmap::reasoning
