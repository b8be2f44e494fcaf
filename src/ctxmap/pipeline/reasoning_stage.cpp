#include "ctxmap/pipeline/reasoning_stage.hpp"

#include <fmt/format.h>

#include <array>
#include <atomic>
#include <chrono>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>
#include <unordered_map>

#include "ctxmap/core/error.hpp"
#include "ctxmap/core/progress.hpp"
#include "ctxmap/core/resources.hpp"
#include "ctxmap/io/atomic_write.hpp"
#include "ctxmap/perception/mask_io.hpp"
#include "ctxmap/perception/mask_piece.hpp"
#include "ctxmap/pipeline/perception_stage.hpp"
#include "ctxmap/reasoning/answer_parser.hpp"
#include "ctxmap/reasoning/ontology.hpp"
#include "ctxmap/reasoning/prompt.hpp"
#include "ctxmap/reasoning/sha256.hpp"
#include "ctxmap/reasoning/vlm_cache.hpp"

namespace ctxmap::pipeline {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string stem(int index) {
  return fmt::format("{:06d}", index);
}

// Keyframe masks without their bitmaps (view selection and the cache key need boxes, areas and
// RLEs only: a cache hit then decodes and renders nothing), read once each and shared by the
// workers.
class MaskStore {
 public:
  explicit MaskStore(fs::path dir) : dir_(std::move(dir)) {}
  std::shared_ptr<const perception::FrameMasks> get(int frame) {
    {
      std::lock_guard lock(mutex_);
      if (auto it = frames_.find(frame); it != frames_.end()) return it->second;
    }
    auto masks = std::make_shared<const perception::FrameMasks>(
        perception::read_frame_masks(dir_ / (stem(frame) + ".json"), false));
    std::lock_guard lock(mutex_);
    return frames_.try_emplace(frame, std::move(masks)).first->second;
  }

 private:
  fs::path dir_;
  std::mutex mutex_;
  std::unordered_map<int, std::shared_ptr<const perception::FrameMasks>> frames_;
};

// A view's content address: the image file's bytes, the mask and how the composite is drawn
// determine the composite's pixels.
std::string view_address(const fs::path& image_file, const perception::Mask& m,
                         const perception::Rle& rle, const std::array<int, 2>& columns,
                         const reasoning::CompositeConfig& c) {
  reasoning::Sha256 h;
  h.add(io::read_file(image_file));
  h.add(fmt::format("{} {} {} {}", m.box.x, m.box.y, m.box.width, m.box.height));
  if (columns[0] >= 0)
    h.add(fmt::format("piece {} {} {}", columns[0], columns[1], c.piece_padding_px));
  std::string counts;
  for (std::uint32_t n : rle.counts) counts += std::to_string(n) + ",";
  h.add(counts);
  h.add(fmt::format("{} {} {} {} {}", c.max_side, c.jpeg_quality, c.crop_padding, c.mask_alpha,
                    c.outline_px));
  return h.hex();
}

// The mask as the view shows it: a piece of a mask (Observation::columns) only in its columns.
struct ShownMask {
  cv::Mat bitmap;
  cv::Rect box;
};

ShownMask shown_mask(const perception::Mask& m, const perception::Rle& rle,
                     const std::array<int, 2>& columns, int padding_px) {
  ShownMask whole{perception::decode_rle(rle), m.box};
  if (columns[0] < 0) return whole;
  ShownMask piece{whole.bitmap.clone(), {}};
  piece.box = perception::keep_columns(piece.bitmap, columns[0], columns[1], padding_px);
  return piece.box.area() > 0 ? piece : whole;  // nothing there: the whole mask
}

struct ViewUsed {
  int observation = 0, frame = 0, mask = 0;
};

struct ObjectRecord {
  int cluster = 0;
  std::vector<ViewUsed> views;
  reasoning::ParsedAnswer answer;
  std::string status;  // ok | unknown | failed
  std::string raw_text;
  std::string error;
  int tokens_in = 0, tokens_out = 0, attempts = 0;
  double latency_s = 0.0;
  bool cache_hit = false;
};

std::string prompts_dir_of(const ReasoningConfig& config) {
  return config.prompts_dir.empty() ? core::resource_dir("prompts").string() : config.prompts_dir;
}

// The ground truth as an answer, in the format a model would give it.
ObjectRecord oracle_answer(const io::Recording& rec, const association::Cluster& c,
                           const reasoning::Ontology& ontology) {
  ObjectRecord r;
  const auto& gt = rec.ground_truth();
  const io::GtObject* object = nullptr;
  if (gt)
    for (const auto& o : gt->objects)
      if (o.id == c.gt_instance) object = &o;
  if (!object) {
    r.status = "unknown";
    r.answer.reason = c.gt_instance == 0 ? "majority of the cluster is structure (walls, floor)"
                                         : "no ground-truth object for the cluster";
    return r;
  }
  const json raw = {{"object_class", object->class_name},
                    {"movability", std::string(core::to_string(object->movability))},
                    {"short_explanation", "ground truth (oracle)"}};
  r.raw_text = raw.dump();
  r.answer = reasoning::parse_answer(r.raw_text, ontology);
  r.status = std::string(reasoning::to_string(r.answer.status));
  return r;
}

json to_json(const ObjectRecord& r, const ReasoningConfig& config, const std::string& prompt_sha) {
  json views = json::array();
  for (const auto& v : r.views)
    views.push_back({{"observation", v.observation}, {"frame", v.frame}, {"mask", v.mask}});
  json props = json::object();
  for (const auto& [k, v] : r.answer.properties) props[k] = v;
  return {{"cluster", r.cluster},
          {"views", views},
          {"backend", config.backend.backend},
          {"model", config.backend.model},
          {"prompt", config.prompt},
          {"prompt_sha256", prompt_sha},
          {"object_class", r.answer.object_class},
          {"movability", std::string(core::to_string(r.answer.movability))},
          {"short_explanation", r.answer.explanation},
          {"properties", props},
          {"status", r.status},
          {"reason", r.answer.reason},
          {"error", r.error},
          {"raw_text", r.raw_text},
          {"tokens_in", r.tokens_in},
          {"tokens_out", r.tokens_out},
          {"latency_s", r.latency_s},
          {"attempts", r.attempts},
          {"cache_hit", r.cache_hit}};
}

}  // namespace

ReasonStageSummary run_reason_stage(const io::Recording& rec, const ReasoningConfig& config,
                                    const fs::path& run) {
  const auto start = std::chrono::steady_clock::now();
  if (config.max_in_flight < 1) throw core::Error("reasoning.max_in_flight must be at least 1");
  if (!fs::exists(run / "clusters.json"))
    throw core::Error("no clusters: run `ctxmap segment` and `ctxmap cluster` into it first",
                      {(run / "clusters.json").string(), 0, ""});
  const std::vector<association::Observation> observations =
      read_observations(run / "observations.json");
  const std::vector<association::Cluster> clusters = read_clusters(run / "clusters.json");
  const fs::path prompts = prompts_dir_of(config);
  const reasoning::Ontology ontology =
      reasoning::load_ontology((prompts / "ontology.yaml").string());
  const std::string prompt_template =
      reasoning::load_prompt_template((prompts / (config.prompt + "_json.txt")).string());
  const bool oracle = config.backend.backend == "oracle";
  if (oracle && !rec.ground_truth())
    throw core::Error("reasoning backend oracle needs a recording with ground truth");
  const std::unique_ptr<reasoning::VlmBackend> backend =
      oracle ? nullptr : reasoning::make_http_backend(config.backend);
  const reasoning::VlmCache cache(config.cache_dir == "none" ? fs::path()
                                  : config.cache_dir.empty() ? run / "cache" / "vlm"
                                                             : fs::path(config.cache_dir));

  std::unordered_map<int, std::size_t> row_of_frame;
  for (std::size_t i = 0; i < rec.frames().size(); ++i) row_of_frame[rec.frames()[i].index] = i;
  std::unordered_map<int, const association::Observation*> observation_of;
  for (const auto& o : observations) observation_of[o.id] = &o;
  MaskStore masks(run / "masks");

  std::vector<ObjectRecord> records(clusters.size());
  std::atomic<std::size_t> next{0};
  std::atomic<int> requests{0};
  std::mutex error_mutex;
  std::optional<core::Error> first_error;
  core::Progress progress("reason", clusters.size(), "objects");

  auto work = [&](std::size_t k) {
    const association::Cluster& c = clusters[k];
    ObjectRecord r;
    r.cluster = c.id;
    if (oracle) {
      r = oracle_answer(rec, c, ontology);
      r.cluster = c.id;
      records[k] = std::move(r);
      return;
    }
    // Candidates: every member view with its mask's size and where it was seen from.
    std::vector<reasoning::ViewCandidate> candidates;
    core::Vec2 centre = core::Vec2::Zero();
    std::size_t points = 0;
    for (int id : c.observations) {
      const auto it = observation_of.find(id);
      if (it == observation_of.end()) continue;
      for (const auto& p : it->second->points) centre += p, ++points;
    }
    if (points) centre /= static_cast<double>(points);
    for (int id : c.observations) {
      const auto it = observation_of.find(id);
      if (it == observation_of.end()) continue;
      const association::Observation& o = *it->second;
      const auto frame_masks = masks.get(o.frame);
      if (o.mask < 0 || o.mask >= static_cast<int>(frame_masks->masks.size())) continue;
      const perception::Mask& m = frame_masks->masks[static_cast<std::size_t>(o.mask)];
      reasoning::ViewCandidate v;
      v.observation = o.id;
      v.frame = o.frame;
      v.mask = o.mask;
      v.mask_area = m.area;  // pieces too: the mask's size says how close and clear the view is
      v.viewpoint = o.viewpoint.allFinite() ? o.viewpoint : centre;
      v.object_centre = centre;
      v.mask_score = m.score;
      candidates.push_back(v);
    }
    if (candidates.empty()) {
      r.status = "failed";
      r.error = "no usable view (masks missing)";
      records[k] = std::move(r);
      return;
    }
    reasoning::VlmRequest request;
    request.model = config.backend.model;
    request.timeout_s = config.backend.timeout_s;
    // The request's identity: the views' content addresses stand in for the rendered JPEGs, which
    // are only made when the cache has no answer.
    struct Selected {
      std::size_t row;
      std::shared_ptr<const perception::FrameMasks> frame;
      int mask;
      std::array<int, 2> columns;
    };
    std::vector<Selected> selected;
    std::string addresses;
    for (std::size_t i : reasoning::select_views(candidates, config.views)) {
      const auto& v = candidates[i];
      const auto row = row_of_frame.find(v.frame);
      if (row == row_of_frame.end() || rec.frames()[row->second].image.empty())
        throw core::Error(
            fmt::format("cluster {}: frame {} has no image in the recording", c.id, v.frame));
      auto frame = masks.get(v.frame);
      const auto m = static_cast<std::size_t>(v.mask);
      const std::array<int, 2> columns = observation_of.at(v.observation)->columns;
      addresses += view_address(rec.dir() / rec.frames()[row->second].image, frame->masks[m],
                                frame->rles[m], columns, config.composite);
      selected.push_back({row->second, std::move(frame), v.mask, columns});
      r.views.push_back({v.observation, v.frame, v.mask});
    }
    request.prompt =
        reasoning::render_prompt(prompt_template, ontology, static_cast<int>(selected.size()));
    if (config.backend.structured_output) request.schema = reasoning::answer_schema(ontology);
    reasoning::VlmRequest identity = request;
    identity.jpeg_images = {addresses};
    const std::string key =
        reasoning::cache_key(config.backend.backend, config.backend.base_url, identity);
    if (const auto hit = cache.get(key)) {
      r.cache_hit = true;
      r.raw_text = hit->reply.text;
      r.tokens_in = hit->reply.tokens_in;
      r.tokens_out = hit->reply.tokens_out;
      r.latency_s = hit->latency_s;
    } else {
      for (const Selected& v : selected) {
        const auto k = static_cast<std::size_t>(v.mask);
        const ShownMask shown = shown_mask(v.frame->masks[k], v.frame->rles[k], v.columns,
                                           config.composite.piece_padding_px);
        request.jpeg_images.push_back(
            reasoning::encode_jpeg(reasoning::render_composite(rec.load_image(v.row), shown.bitmap,
                                                               shown.box, config.composite),
                                   config.composite.jpeg_quality));
      }
      const reasoning::QueryOutcome q = reasoning::query_with_retries(
          *backend, request, config.retry, 0x9e3779b97f4a7c15ull ^ c.id);
      requests += q.attempts;
      r.attempts = q.attempts;
      r.latency_s = q.latency_s;
      if (!q.reply) {
        r.status = "failed";
        r.error = q.error;
        records[k] = std::move(r);
        return;
      }
      r.raw_text = q.reply->text;
      r.tokens_in = q.reply->tokens_in;
      r.tokens_out = q.reply->tokens_out;
      cache.put(key, config.backend.backend, config.backend.model, {*q.reply, q.latency_s});
    }
    r.answer = reasoning::parse_answer(r.raw_text, ontology);
    r.status = std::string(reasoning::to_string(r.answer.status));
    records[k] = std::move(r);
  };

  // Requests wait on the network, not the CPU: one thread per request in flight.
  const int threads =
      std::min<int>(config.max_in_flight, std::max<std::size_t>(clusters.size(), 1));
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t)
    pool.emplace_back([&] {
      for (std::size_t k; (k = next++) < clusters.size();) {
        try {
          work(k);
        } catch (const core::Error& e) {
          std::lock_guard lock(error_mutex);
          if (!first_error) first_error = e;
          next = clusters.size();  // input errors are the run's, not the object's: stop
        } catch (const std::exception& e) {
          // Anything else (OpenCV on a damaged image, allocation) must not escape a thread.
          std::lock_guard lock(error_mutex);
          if (!first_error)
            first_error = core::Error(fmt::format("cluster {}: {}", clusters[k].id, e.what()));
          next = clusters.size();
        }
        progress.tick();
      }
    });
  for (auto& t : pool) t.join();
  progress.finish();
  if (first_error) throw *first_error;

  const std::string prompt_sha = reasoning::sha256_hex(prompt_template);
  std::string lines;
  ReasonStageSummary s;
  for (const auto& r : records) {
    lines += to_json(r, config, prompt_sha).dump() + "\n";
    ++s.objects;
    s.answered += r.status == "ok";
    s.unknown += r.status == "unknown";
    s.failed += r.status == "failed";
    s.cache_hits += r.cache_hit;
    if (!r.cache_hit) s.tokens_in += r.tokens_in, s.tokens_out += r.tokens_out;
  }
  s.requests = requests;
  io::write_file_atomic(run / "reasoning.jsonl", lines);
  s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const json summary = {{"format", "ctxmap-reasoning-summary"},
                        {"format_version", 1},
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
  io::write_file_atomic(run / "reasoning_summary.json", summary.dump(2) + "\n");
  return s;
}

}  // namespace ctxmap::pipeline
