#pragma once
// Stage 4 of the pipeline (paper, section V): one VLM query per object cluster, with composite
// views of its observations, the prompt and the movability ontology; robust answer parsing; a
// content-addressed cache; a bounded pool of requests in flight with retries.
//
// Run-directory artifacts:
//   reasoning.jsonl          one line per cluster (see docs/reasoning.md): cluster, views used,
//                            backend, model, prompt, answer fields, raw text, status, tokens,
//                            latency, attempts, cache hit, error
//   reasoning_summary.json   objects, answered, unknown, failed, cache hits, requests, tokens,
//                            wall time
//   cache/vlm/               the answer cache (unless reasoning.cache_dir says elsewhere)

#include <filesystem>
#include <string>

#include "ctxmap/io/recording.hpp"
#include "ctxmap/reasoning/backend_factory.hpp"
#include "ctxmap/reasoning/composite.hpp"
#include "ctxmap/reasoning/retry.hpp"
#include "ctxmap/reasoning/view_selection.hpp"

namespace ctxmap::pipeline {

struct ReasoningConfig {
  reasoning::BackendConfig backend;
  std::string prompt = "direct";
  std::string
      prompts_dir;  // empty: core::resource_dir("prompts") (<exe dir>/../share/ctxmap/prompts, ...)
  int max_in_flight = 4;
  std::string cache_dir;  // empty: <run>/cache/vlm; "none": no cache
  reasoning::RetryConfig retry;
  reasoning::ViewSelectionConfig views;
  reasoning::CompositeConfig composite;
};

template <class V>
void visit_fields(V& v, ReasoningConfig& c) {
  v.section("backend", c.backend, "which VLM answers, and where");
  v.choice("prompt", c.prompt, {"direct", "cot"},
           "direct: answer in JSON at once (prompts/direct_json.txt); cot: perception, multi-view "
           "aggregation and reasoning before the JSON (prompts/cot_json.txt)");
  v.field("prompts_dir", c.prompts_dir,
          "directory with direct_json.txt, cot_json.txt and ontology.yaml; empty: prompts/ under "
          "$CTXMAP_SHARE_DIR, else <exe dir>/../share/ctxmap (from a build tree: the source's)");
  v.field("max_in_flight", c.max_in_flight, "requests at the VLM at the same time");
  v.field("cache_dir", c.cache_dir,
          "answer cache directory; empty: <run>/cache/vlm; none: no cache");
  v.section("retry", c.retry, "retries of failed requests");
  v.section("views", c.views, "which observations of a cluster the VLM sees");
  v.section("composite", c.composite, "the composite image of one view");
}

struct ReasonStageSummary {
  int objects = 0;
  int answered = 0;  // status ok
  int unknown = 0;   // answered, but not in a usable form
  int failed = 0;    // no answer after the retries
  int cache_hits = 0;
  int requests = 0;  // HTTP attempts, retries included
  long tokens_in = 0;
  long tokens_out = 0;
  double wall_s = 0.0;
};

// Reads run/clusters.json, run/observations.json and run/masks/, writes the artifacts above.
// The recording provides images (and, for the oracle backend, ground truth).
ReasonStageSummary run_reason_stage(const io::Recording& recording, const ReasoningConfig& config,
                                    const std::filesystem::path& run);

}  // namespace ctxmap::pipeline
