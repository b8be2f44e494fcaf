#include "ctxmap/reasoning/record_io.hpp"

#include <sstream>

#include "ctxmap/core/error.hpp"
#include "ctxmap/io/atomic_write.hpp"

namespace ctxmap::reasoning {

using nlohmann::json;

std::string_view to_string(RecordStatus s) {
  switch (s) {
    case RecordStatus::kOk:
      return "ok";
    case RecordStatus::kUnknown:
      return "unknown";
    case RecordStatus::kFailed:
      return "failed";
  }
  return "failed";
}

std::optional<RecordStatus> parse_record_status(std::string_view text) {
  for (RecordStatus s : {RecordStatus::kOk, RecordStatus::kUnknown, RecordStatus::kFailed})
    if (text == to_string(s)) return s;
  return std::nullopt;
}

RecordStatus record_status(AnswerStatus s) {
  return s == AnswerStatus::kOk ? RecordStatus::kOk : RecordStatus::kUnknown;
}

json to_json(const ObjectRecord& r) {
  json views = json::array();
  for (const auto& v : r.views)
    views.push_back({{"observation", v.observation}, {"frame", v.frame}, {"mask", v.mask}});
  json props = json::object();
  for (const auto& [k, v] : r.answer.properties) props[k] = v;
  return {{"cluster", r.cluster},
          {"views", views},
          {"backend", r.backend},
          {"model", r.model},
          {"prompt", r.prompt},
          {"prompt_sha256", r.prompt_sha256},
          {"object_class", r.answer.object_class},
          {"movability", std::string(core::to_string(r.answer.movability))},
          {"short_explanation", r.answer.explanation},
          {"properties", props},
          {"status", std::string(to_string(r.status))},
          {"reason", r.answer.reason},
          {"error", r.error},
          {"raw_text", r.raw_text},
          {"tokens_in", r.tokens_in},
          {"tokens_out", r.tokens_out},
          {"latency_s", r.latency_s},
          {"attempts", r.attempts},
          {"cache_hit", r.cache_hit}};
}

ObjectRecord record_from_json(const json& j) {
  if (!j.is_object()) throw core::Error("a record must be a JSON object");
  ObjectRecord r;
  r.cluster = j.at("cluster").get<int>();
  for (const auto& v : j.at("views"))
    r.views.push_back(
        {v.at("observation").get<int>(), v.at("frame").get<int>(), v.at("mask").get<int>()});
  r.backend = j.at("backend").get<std::string>();
  r.model = j.at("model").get<std::string>();
  r.prompt = j.at("prompt").get<std::string>();
  r.prompt_sha256 = j.at("prompt_sha256").get<std::string>();
  r.answer.object_class = j.at("object_class").get<std::string>();
  const std::string movability = j.at("movability").get<std::string>();
  const auto m = core::parse_movability(movability);
  if (!m) throw core::Error("unknown movability '" + movability + "'", {"", 0, "movability"});
  r.answer.movability = *m;
  r.answer.explanation = j.at("short_explanation").get<std::string>();
  for (const auto& [k, v] : j.at("properties").items())
    r.answer.properties[k] = v.get<std::string>();
  const std::string status = j.at("status").get<std::string>();
  const auto s = parse_record_status(status);
  if (!s)
    throw core::Error("unknown status '" + status + "' (expected ok, unknown or failed)",
                      {"", 0, "status"});
  r.status = *s;
  r.answer.status = *s == RecordStatus::kOk ? AnswerStatus::kOk : AnswerStatus::kUnknown;
  r.answer.reason = j.at("reason").get<std::string>();
  r.error = j.at("error").get<std::string>();
  r.raw_text = j.at("raw_text").get<std::string>();
  r.tokens_in = j.at("tokens_in").get<int>();
  r.tokens_out = j.at("tokens_out").get<int>();
  r.latency_s = j.at("latency_s").get<double>();
  r.attempts = j.at("attempts").get<int>();
  r.cache_hit = j.at("cache_hit").get<bool>();
  return r;
}

void write_records(const std::filesystem::path& path, const std::vector<ObjectRecord>& records) {
  std::string lines;
  for (const auto& r : records) lines += to_json(r).dump() + "\n";
  io::write_file_atomic(path, lines);
}

std::vector<ObjectRecord> read_records(const std::filesystem::path& path) {
  std::vector<ObjectRecord> out;
  std::istringstream in(io::read_file(path));
  int line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    if (line.empty()) continue;
    try {
      out.push_back(record_from_json(json::parse(line)));
    } catch (const core::Error& e) {
      throw core::Error("malformed reasoning record: " + e.message(),
                        {path.string(), line_no, e.location().field});
    } catch (const std::exception& e) {
      throw core::Error(std::string("malformed reasoning record: ") + e.what(),
                        {path.string(), line_no, ""});
    }
  }
  return out;
}

}  // namespace ctxmap::reasoning
