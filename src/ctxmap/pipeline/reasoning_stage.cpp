#include "ctxmap/pipeline/reasoning_stage.hpp"

#include <fmt/format.h>

#include <atomic>
#include <chrono>
#include <iostream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>

#include "ctxmap/association/cluster_io.hpp"
#include "ctxmap/association/observation_io.hpp"
#include "ctxmap/core/error.hpp"
#include "ctxmap/core/progress.hpp"
#include "ctxmap/core/resources.hpp"
#include "ctxmap/core/worker_pool.hpp"
#include "ctxmap/io/atomic_write.hpp"
#include "ctxmap/pipeline/perception_stage.hpp"
#include "ctxmap/reasoning/answer_parser.hpp"
#include "ctxmap/reasoning/noisy_answers.hpp"
#include "ctxmap/reasoning/object_views.hpp"
#include "ctxmap/reasoning/ontology.hpp"
#include "ctxmap/reasoning/prompt.hpp"
#include "ctxmap/reasoning/record_io.hpp"
#include "ctxmap/reasoning/sha256.hpp"
#include "ctxmap/reasoning/truth_answers.hpp"
#include "ctxmap/reasoning/vlm_cache.hpp"

namespace ctxmap::pipeline {

namespace fs = std::filesystem;
using nlohmann::json;
using reasoning::ObjectRecord;
using reasoning::RecordStatus;

namespace {

fs::path template_path(const ReasoningConfig& config) {
  return prompts_dir_of(config) / (config.prompt + "_json.txt");
}

fs::path cache_dir_of(const ReasoningConfig& config, const fs::path& run) {
  if (config.cache_dir == "none") return {};
  return config.cache_dir.empty() ? run / "cache" / "vlm" : fs::path(config.cache_dir);
}

// Warnings of the workers, printed after the run: the first few, then how many more.
class Warnings {
 public:
  void add(std::string line) {
    std::lock_guard lock(mutex_);
    lines_.push_back(std::move(line));
  }
  void print() const {
    constexpr std::size_t kShown = 5;
    for (std::size_t i = 0; i < std::min(kShown, lines_.size()); ++i)
      std::cerr << "ctxmap: warning: reason: " << lines_[i] << '\n';
    if (lines_.size() > kShown)
      std::cerr << "ctxmap: warning: reason: ... and " << lines_.size() - kShown << " more\n";
  }

 private:
  std::mutex mutex_;
  std::vector<std::string> lines_;
};

// What every worker shares: the run's inputs, the backend, the cache and the gate.
struct StageContext {
  StageContext(const io::Recording& r, const ReasoningConfig& c, const ReasonStageSeams& s,
               fs::path cache_dir)
      : rec(r), config(c), seams(s), cache(std::move(cache_dir)) {}
  const io::Recording& rec;
  const ReasoningConfig& config;
  const ReasonStageSeams& seams;
  reasoning::Ontology ontology;
  std::string prompt_template;
  std::string prompt_sha;
  reasoning::AnswerForm form = reasoning::AnswerForm::kAnswerOnly;
  std::unique_ptr<reasoning::VlmBackend> backend;  // null for the stand-ins (oracle, noisy)
  cv::Mat floor_range;                             // the stand-ins': truth_answers.hpp
  reasoning::VlmCache cache;
  std::optional<reasoning::ObjectViews> views;
  std::optional<reasoning::RequestGate> gate;
  std::atomic<int> requests{0};
  Warnings warnings;
};

ObjectRecord blank_record(const association::Cluster& c, const StageContext& ctx) {
  ObjectRecord r;
  r.cluster = c.id;
  r.backend = ctx.config.backend.backend;
  r.model = ctx.config.backend.model;
  r.prompt = ctx.config.prompt;
  r.prompt_sha256 = ctx.prompt_sha;
  return r;
}

void set_answer(ObjectRecord& r, const reasoning::ParsedAnswer& answer) {
  r.answer = answer;
  r.status = reasoning::record_status(answer.status);
}

// The stand-ins' answer: what the ground truth holds under the masks of the views the query would
// show (truth_answers.hpp), changed as noisy_answers.hpp says for the noisy backend, and written
// and parsed as a model's reply.
void truth_answer_record(ObjectRecord& r, const association::Cluster& c, StageContext& ctx) {
  const ReasoningConfig& config = ctx.config;
  const std::vector<reasoning::ViewCandidate> candidates = ctx.views->candidates(c);
  if (candidates.empty()) {
    r.status = RecordStatus::kUnknown;
    r.answer.reason = "no usable view (masks missing)";
    return;
  }
  const auto selected = ctx.views->select(c, candidates, config.views, config.composite);
  std::vector<reasoning::ShownTruth> shown;
  std::string addresses;
  for (const auto& v : selected) {
    r.views.push_back(v.used);
    addresses += v.address;
    reasoning::ShownTruth t;
    t.gt_ids = ctx.rec.load_gt_mask(v.row);
    t.shown = ctx.views->shown_mask(v, config.composite);
    const association::Observation& o = ctx.views->observation(v.used.observation);
    if (o.viewpoint.allFinite())
      for (const auto& p : o.points)
        t.object_range = std::min(t.object_range, (p - o.viewpoint).norm());
    shown.push_back(std::move(t));
  }
  const reasoning::ShownContent content = reasoning::shown_content(shown, ctx.floor_range);
  if (content.views == 0) {
    r.status = RecordStatus::kUnknown;
    r.answer.reason = "no ground-truth mask under the views shown";
    return;
  }
  const io::GroundTruth& truth = *ctx.rec.ground_truth();
  reasoning::TruthAnswer answer = reasoning::truth_answer(content, truth);
  std::string explanation =
      fmt::format("ground truth under the masks of the {} views shown ({:.0f} %)", content.views,
                  100.0 * content.share);
  if (config.backend.backend == "noisy") {
    answer = reasoning::noisy_answer(answer, truth, ctx.ontology, config.noisy, addresses);
    explanation = "noisy stand-in: " + explanation;
  }
  r.raw_text = reasoning::reply_text(answer, explanation);
  set_answer(r, reasoning::parse_answer(r.raw_text, ctx.ontology));
}

// One object's query before any image is rendered, and its identity: the views' content
// addresses stand in for the JPEGs in the cache key, so a cache hit renders nothing.
struct Query {
  reasoning::VlmRequest request;
  std::vector<reasoning::ObjectViews::Selected> selected;
  std::string key;
};

Query make_query(const association::Cluster& c,
                 const std::vector<reasoning::ViewCandidate>& candidates, StageContext& ctx) {
  const ReasoningConfig& config = ctx.config;
  Query q;
  q.selected = ctx.views->select(c, candidates, config.views, config.composite);
  q.request.model = config.backend.model;
  q.request.timeout_s = config.backend.timeout_s;
  q.request.prompt = reasoning::render_prompt(ctx.prompt_template, ctx.ontology,
                                              static_cast<int>(q.selected.size()), ctx.form);
  if (config.backend.structured_output)
    q.request.schema = reasoning::answer_schema(ctx.ontology, ctx.form);
  reasoning::VlmRequest identity = q.request;
  std::string addresses;
  for (const auto& v : q.selected) addresses += v.address;
  identity.jpeg_images = {addresses};
  q.key = reasoning::cache_key(config.backend.backend, config.backend.base_url, identity);
  return q;
}

// A cached answer when the cache holds a well-formed one (entries of unusable replies, which
// older versions stored, count as misses); otherwise the request, sent with retries through the
// gate, and a well-formed answer cached. A failed cache write keeps the answer and warns.
void query_or_cache(ObjectRecord& r, Query& q, const association::Cluster& c, StageContext& ctx) {
  if (const auto hit = ctx.cache.get(q.key)) {
    const reasoning::ParsedAnswer answer = reasoning::parse_answer(hit->reply.text, ctx.ontology);
    if (answer.status == reasoning::AnswerStatus::kOk) {
      r.cache_hit = true;
      r.raw_text = hit->reply.text;
      r.tokens_in = hit->reply.tokens_in;
      r.tokens_out = hit->reply.tokens_out;
      r.latency_s = hit->latency_s;
      set_answer(r, answer);
      return;
    }
  }
  q.request.jpeg_images = ctx.views->render(q.selected, ctx.config.composite);
  const reasoning::QueryOutcome out =
      reasoning::query_with_retries(*ctx.backend, q.request, ctx.config.retry,
                                    0x9e3779b97f4a7c15ull ^ c.id, ctx.seams.sleep, &*ctx.gate);
  ctx.requests += out.attempts;
  r.attempts = out.attempts;
  r.latency_s = out.latency_s;
  if (!out.reply) {
    r.status = RecordStatus::kFailed;
    r.error = out.error;
    return;
  }
  r.raw_text = out.reply->text;
  r.tokens_in = out.reply->tokens_in;
  r.tokens_out = out.reply->tokens_out;
  set_answer(r, reasoning::parse_answer(r.raw_text, ctx.ontology));
  if (r.status != RecordStatus::kOk) return;
  try {
    ctx.cache.put(q.key, ctx.config.backend.backend, ctx.config.backend.model,
                  {*out.reply, out.latency_s});
  } catch (const std::exception& e) {
    ctx.warnings.add(
        fmt::format("cluster {}: the answer is kept but not cached: {}", c.id, e.what()));
  }
}

ObjectRecord reason_object(const association::Cluster& c, StageContext& ctx) {
  ObjectRecord r = blank_record(c, ctx);
  if (!ctx.backend) {
    truth_answer_record(r, c, ctx);
    return r;
  }
  if (const auto no = ctx.gate->refusal()) {
    r.error = *no;  // status failed: nothing more is sent
    return r;
  }
  const std::vector<reasoning::ViewCandidate> candidates = ctx.views->candidates(c);
  if (candidates.empty()) {
    r.error = "no usable view (masks missing)";
    return r;
  }
  Query q = make_query(c, candidates, ctx);
  for (const auto& v : q.selected) r.views.push_back(v.used);
  query_or_cache(r, q, c, ctx);
  return r;
}

ReasonStageSummary summarize(const std::vector<ObjectRecord>& records) {
  ReasonStageSummary s;
  for (const auto& r : records) {
    ++s.objects;
    s.answered += r.status == RecordStatus::kOk;
    s.unknown += r.status == RecordStatus::kUnknown;
    s.failed += r.status == RecordStatus::kFailed;
    s.cache_hits += r.cache_hit;
    if (!r.cache_hit) s.tokens_in += r.tokens_in, s.tokens_out += r.tokens_out;
  }
  return s;
}

void write_summary(const fs::path& path, const ReasonStageSummary& s,
                   const ReasoningConfig& config) {
  const json summary = {{"format", "ctxmap-reasoning-summary"},
                        {"format_version", reasoning::kRecordsFormatVersion},
                        {"backend", config.backend.backend},
                        {"model", config.backend.model},
                        {"prompt", config.prompt},
                        {"views", config.views.views},
                        {"objects", s.objects},
                        {"answered", s.answered},
                        {"unknown", s.unknown},
                        {"failed", s.failed},
                        {"cache_hits", s.cache_hits},
                        {"requests", s.requests},
                        {"tokens_in", s.tokens_in},
                        {"tokens_out", s.tokens_out},
                        {"wall_s", s.wall_s}};
  io::write_file_atomic(path, summary.dump(2) + "\n");
}

// Reads the prompt and ontology and builds the backend: everything that can fail before the
// first request does so here.
void prepare(StageContext& ctx) {
  const ReasoningConfig& config = ctx.config;
  ctx.ontology = reasoning::load_ontology((prompts_dir_of(config) / "ontology.yaml").string());
  ctx.prompt_template = reasoning::load_prompt_template(template_path(config).string());
  ctx.prompt_sha = reasoning::sha256_hex(ctx.prompt_template);
  ctx.form = reasoning::answer_form(config.prompt);
  if (reasoning::answers_from_truth(config.backend)) {
    const auto& gt = ctx.rec.ground_truth();
    if (!gt || !gt->has_masks)
      throw core::Error("reasoning backend " + config.backend.backend +
                        " answers from the ground-truth masks of the views it shows, which this "
                        "recording has none of");
    ctx.floor_range = reasoning::floor_range_image(ctx.rec.calibration());
    return;
  }
  const std::string key_warning = reasoning::check_api_key(config.backend);
  if (!key_warning.empty()) std::cerr << "ctxmap: warning: reason: " << key_warning << '\n';
  ctx.backend = reasoning::make_http_backend(config.backend);
  ctx.gate.emplace(
      reasoning::GateConfig{config.fail_fast_after, config.deadline_s,
                            config.backend.base_url.empty()
                                ? "the " + config.backend.backend + " default endpoint"
                                : config.backend.base_url,
                            reasoning::api_key_env_of(config.backend), key_warning.empty()},
      ctx.seams.clock);
}

}  // namespace

fs::path prompts_dir_of(const ReasoningConfig& config) {
  return config.prompts_dir.empty() ? core::resource_dir("prompts") : fs::path(config.prompts_dir);
}

std::vector<fs::path> reason_stage_resources(const ReasoningConfig& config) {
  return {template_path(config), prompts_dir_of(config) / "ontology.yaml"};
}

ReasonStageSummary run_reason_stage(const io::Recording& rec, const ReasoningConfig& config,
                                    const fs::path& run, const ReasonStageSeams& seams) {
  const auto start = std::chrono::steady_clock::now();
  core::validate(config, "reasoning");
  if (!fs::exists(run / "clusters.json"))
    throw core::Error("no clusters: run `ctxmap segment` and `ctxmap cluster` into it first",
                      {(run / "clusters.json").string(), 0, ""});
  const std::vector<association::Observation> observations =
      association::read_observations(run / "observations.json");
  const std::vector<association::Cluster> clusters =
      association::read_clusters(run / "clusters.json");
  StageContext ctx(rec, config, seams, cache_dir_of(config, run));
  prepare(ctx);
  ctx.views.emplace(rec, observations, run / "masks");

  std::vector<ObjectRecord> records(clusters.size());
  core::Progress progress("reason", clusters.size(), "objects");
  // Requests wait on the network, not the CPU: one thread per request in flight.
  core::run_bounded(
      clusters.size(), config.max_in_flight,
      [&](std::size_t k) {
        records[k] = reason_object(clusters[k], ctx);
        progress.tick();
      },
      [&](std::size_t k, std::exception_ptr e) {
        // Anything a worker throws (a damaged mask file, OpenCV on a broken image, allocation)
        // is this object's failure, not the run's.
        ObjectRecord r = blank_record(clusters[k], ctx);
        try {
          std::rethrow_exception(e);
        } catch (const std::exception& x) {
          r.error = x.what();
        } catch (...) {
          r.error = "unknown exception";
        }
        ctx.warnings.add(fmt::format("cluster {}: {}", clusters[k].id, r.error));
        records[k] = std::move(r);
        progress.tick();
      });
  progress.finish();
  ctx.warnings.print();

  reasoning::write_records(run / "reasoning.jsonl", records);
  ReasonStageSummary s = summarize(records);
  s.requests = ctx.requests;
  if (ctx.gate) s.stop_reason = ctx.gate->stop_reason();
  s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  write_summary(run / "reasoning_summary.json", s, config);
  return s;
}

}  // namespace ctxmap::pipeline
