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
//   cache/vlm/               the answer cache (unless reasoning.cache_dir says elsewhere); only
//                            well-formed answers are kept, so a re-run asks again for the objects
//                            that ended failed or unknown from an unusable reply
//
// Nothing that goes wrong with one object ends the run: a failed query, an exception in its
// worker (a damaged mask file, an image that does not decode) or a failed cache write becomes that
// object's record (status failed, or the answer kept with a warning) and the others go on. The
// deadline (deadline_s) and fail-fast (fail_fast_after) end the remaining objects as failed.

#include <filesystem>
#include <string>
#include <vector>

#include "ctxmap/io/recording.hpp"
#include "ctxmap/reasoning/backend_factory.hpp"
#include "ctxmap/reasoning/composite.hpp"
#include "ctxmap/reasoning/noisy_answers.hpp"
#include "ctxmap/reasoning/request_gate.hpp"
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
  double deadline_s = 3600;
  int fail_fast_after = 3;
  reasoning::RetryConfig retry;
  reasoning::ViewSelectionConfig views;
  reasoning::CompositeConfig composite;
  reasoning::NoisyConfig noisy;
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
  v.field("max_in_flight", c.max_in_flight, "requests at the VLM at the same time",
          core::at_least(1));
  v.field("cache_dir", c.cache_dir,
          "answer cache directory; empty: <run>/cache/vlm; none: no cache. Only well-formed "
          "answers are cached: failed and unusable replies are asked again by the next run");
  v.field("deadline_s", c.deadline_s,
          "the whole stage's time limit [s]; objects not answered by then end failed (a re-run "
          "asks them again)",
          core::above(0.0));
  v.field("fail_fast_after", c.fail_fast_after,
          "stop sending after this many consecutive authentication (HTTP 401/403) or connection "
          "failures; the remaining objects end failed with one error saying what to fix",
          core::in_range(1, 1000));
  v.section("retry", c.retry, "retries of failed requests");
  v.section("views", c.views, "which observations of a cluster the VLM sees");
  v.section("composite", c.composite, "the composite image of one view");
  v.section("noisy", c.noisy,
            "backend noisy: the oracle's answers changed at these rates, as real models' differ "
            "from the truth (docs/reasoning.md)");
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
  // Why the stage stopped sending (fail-fast, deadline): one line saying what to fix; empty when
  // it did not. A caller exits non-zero when failed > 0 and shows this line when it is set.
  std::string stop_reason;
};

// Time seams for tests: how the retries sleep, and the clock of the deadline (monotonic seconds).
// Empty: real sleeping and std::chrono::steady_clock.
struct ReasonStageSeams {
  reasoning::SleepFn sleep;
  reasoning::ClockFn clock;
};

// Reads run/clusters.json, run/observations.json and run/masks/, writes the artifacts above.
// The recording provides images (and, for the oracle and noisy backends, ground truth). Throws
// core::Error before any request for an invalid config (core::validate, "reasoning.<key>"), missing
// inputs, an unreadable prompt template or ontology, and an explicitly named API key variable that
// is unset.
ReasonStageSummary run_reason_stage(const io::Recording& recording, const ReasoningConfig& config,
                                    const std::filesystem::path& run,
                                    const ReasonStageSeams& seams = {});

// Every file outside the run directory the stage reads: the chosen prompt template and the
// ontology (a resume must re-run the stage when one of them changes).
std::vector<std::filesystem::path> reason_stage_resources(const ReasoningConfig& config);

// The prompts directory the config selects: prompts_dir, or the source tree's prompts/.
std::filesystem::path prompts_dir_of(const ReasoningConfig& config);

}  // namespace ctxmap::pipeline
