#pragma once
// reasoning.jsonl: one record per object cluster, what the reasoning stage concluded about it and
// how (views, backend, prompt, raw reply, cost). One JSON object per line, keys sorted, in cluster
// order:
//   {attempts, backend, cache_hit, cluster, error, latency_s, model, movability, object_class,
//    prompt, prompt_sha256, properties: {name: value}, raw_text, reason, short_explanation,
//    status: ok|unknown|failed, tokens_in, tokens_out, views: [{frame, mask, observation}]}
// The lines carry no version of their own (so files of earlier runs stay byte-identical);
// kRecordsFormatVersion is the version of this layout, recorded in reasoning_summary.json.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ctxmap/reasoning/answer_parser.hpp"

namespace ctxmap::reasoning {

inline constexpr int kRecordsFormatVersion = 1;

// ok: a usable answer; unknown: a reply, but not a usable answer (or the oracle knows no object);
// failed: no reply (transport, provider, deadline, fail-fast or an error in the worker).
enum class RecordStatus { kOk, kUnknown, kFailed };

std::string_view to_string(RecordStatus s);
std::optional<RecordStatus> parse_record_status(std::string_view text);
RecordStatus record_status(AnswerStatus s);

struct ViewUsed {
  int observation = 0, frame = 0, mask = 0;
};

struct ObjectRecord {
  int cluster = 0;
  std::vector<ViewUsed> views;
  std::string backend, model, prompt, prompt_sha256;
  ParsedAnswer answer;
  RecordStatus status = RecordStatus::kFailed;
  std::string raw_text;
  std::string error;
  int tokens_in = 0, tokens_out = 0, attempts = 0;
  double latency_s = 0.0;
  bool cache_hit = false;
};

nlohmann::json to_json(const ObjectRecord& r);
// Throws (nlohmann or core::Error) on a missing or mistyped field or an unknown status.
ObjectRecord record_from_json(const nlohmann::json& j);

// Atomic: a temporary file, then a rename, so a reader never sees half a file.
void write_records(const std::filesystem::path& path, const std::vector<ObjectRecord>& records);
// Throws core::Error naming the file and the line of the first malformed record.
std::vector<ObjectRecord> read_records(const std::filesystem::path& path);

}  // namespace ctxmap::reasoning
