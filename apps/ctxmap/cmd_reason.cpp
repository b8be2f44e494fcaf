#include <fmt/format.h>

#include <chrono>
#include <cstdlib>
#include <iostream>
#include <opencv2/imgproc.hpp>

#include "commands.hpp"
#include "ctxmap/core/error.hpp"
#include "ctxmap/io/recording.hpp"
#include "ctxmap/pipeline/config.hpp"
#include "ctxmap/pipeline/reasoning_stage.hpp"
#include "ctxmap/reasoning/answer_parser.hpp"
#include "ctxmap/reasoning/ontology.hpp"
#include "ctxmap/reasoning/prompt.hpp"

namespace ctxmap::app {

namespace {

struct BackendFlags {
  std::string backend, model, base_url, api_key_env;
};

void add_backend_flags(CLI::App* cmd, BackendFlags& f) {
  cmd->add_option("--backend", f.backend,
                  "openai | gemini | oracle | noisy (default: the config's)")
      ->check(CLI::IsMember({"openai", "gemini", "oracle", "noisy"}));
  cmd->add_option("--model", f.model, "model name, e.g. gpt-4o or gemini-2.0-flash");
  cmd->add_option("--base-url", f.base_url,
                  "API base URL (OpenAI-compatible servers: vLLM, llama.cpp, Ollama's /v1)");
  cmd->add_option("--api-key-env", f.api_key_env,
                  "environment variable holding the API key (the key itself is never a flag)");
}

void apply(const BackendFlags& f, reasoning::BackendConfig& b) {
  if (!f.backend.empty()) b.backend = f.backend;
  if (!f.model.empty()) b.model = f.model;
  if (!f.base_url.empty()) b.base_url = f.base_url;
  if (!f.api_key_env.empty()) b.api_key_env = f.api_key_env;
}

struct Args {
  std::string recording, run, config, prompt, views;
  BackendFlags backend;
};

pipeline::PipelineConfig config_of(const Args& args) {
  pipeline::PipelineConfig config =
      args.config.empty() ? pipeline::PipelineConfig{} : pipeline::load_config(args.config);
  apply(args.backend, config.reasoning.backend);
  if (!args.prompt.empty()) config.reasoning.prompt = args.prompt;
  if (!args.views.empty()) config.reasoning.views.views = args.views;
  return config;
}

void reason(const Args& args) {
  const pipeline::PipelineConfig config = config_of(args);
  const io::Recording rec = io::Recording::open(args.recording);
  const auto s = pipeline::run_reason_stage(rec, config.reasoning, args.run);
  std::cout << fmt::format(
      "reason: {} objects: {} answered, {} unknown, {} failed; {} cache hits, {} requests, "
      "{} tokens in, {} out; {:.1f} s\n",
      s.objects, s.answered, s.unknown, s.failed, s.cache_hits, s.requests, s.tokens_in,
      s.tokens_out, s.wall_s);
  // reasoning.jsonl holds the failed records; a re-run asks for them again.
  if (s.failed > 0)
    throw core::Error(
        s.stop_reason.empty()
            ? fmt::format("{} of {} objects failed: see their error in reasoning.jsonl, and "
                          "re-run to ask them again",
                          s.failed, s.objects)
            : fmt::format("{} ({} of {} objects failed)", s.stop_reason, s.failed, s.objects));
}

// A picture anyone can name: an orange box on a grey floor, in the green mask of a view.
reasoning::VlmRequest check_request(const pipeline::ReasoningConfig& rc,
                                    const reasoning::Ontology& ontology) {
  const auto form = reasoning::answer_form(rc.prompt);
  cv::Mat image(240, 320, CV_8UC3, cv::Scalar(150, 150, 150));
  cv::rectangle(image, {110, 80}, {210, 170}, cv::Scalar(60, 120, 200), cv::FILLED);
  cv::Mat mask = cv::Mat::zeros(image.size(), CV_8UC1);
  cv::rectangle(mask, {110, 80}, {210, 170}, cv::Scalar(255), cv::FILLED);
  reasoning::VlmRequest request;
  request.model = rc.backend.model;
  request.timeout_s = rc.backend.timeout_s;
  request.jpeg_images.push_back(reasoning::encode_jpeg(
      reasoning::render_composite(image, mask, cv::Rect(110, 80, 101, 91), rc.composite),
      rc.composite.jpeg_quality));
  request.prompt = reasoning::render_prompt(
      reasoning::load_prompt_template(pipeline::reason_stage_resources(rc).front().string()),
      ontology, 1, form);
  if (rc.backend.structured_output) request.schema = reasoning::answer_schema(ontology, form);
  return request;
}

void vlm_check(const Args& args) {
  const pipeline::PipelineConfig config = config_of(args);
  const auto& rc = config.reasoning;
  if (reasoning::answers_from_truth(rc.backend))
    throw core::Error("vlm-check talks to a model: pass --backend openai|gemini (and --model)");
  core::validate(rc, "reasoning");
  const auto ontology =
      reasoning::load_ontology((pipeline::prompts_dir_of(rc) / "ontology.yaml").string());
  const reasoning::VlmRequest request = check_request(rc, ontology);
  const std::string key_warning = reasoning::check_api_key(rc.backend);
  if (!key_warning.empty()) std::cerr << "ctxmap: warning: vlm-check: " << key_warning << '\n';
  const auto backend = reasoning::make_http_backend(rc.backend);
  const auto q = reasoning::query_with_retries(*backend, request, rc.retry, 1);
  if (!q.reply)
    throw core::Error(
        fmt::format("vlm-check: {} {} failed: {}", rc.backend.backend, rc.backend.model, q.error));
  const auto answer = reasoning::parse_answer(q.reply->text, ontology);
  std::cout << fmt::format("vlm-check: {} {} answered in {:.1f} s ({} tokens in, {} out)\n",
                           rc.backend.backend, rc.backend.model, q.latency_s, q.reply->tokens_in,
                           q.reply->tokens_out);
  std::cout << "  raw: " << q.reply->text << "\n";
  std::cout << fmt::format("  parsed: class '{}', movability {}, status {}{}\n",
                           answer.object_class, core::to_string(answer.movability),
                           reasoning::to_string(answer.status),
                           answer.reason.empty() ? "" : " (" + answer.reason + ")");
  if (answer.status != reasoning::AnswerStatus::kOk)
    throw core::Error("vlm-check: the endpoint answered, but not in the requested format");
}

}  // namespace

void register_reason(CLI::App& app) {
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "reason",
      "Ask a VLM for each object's class and movability (one multi-view query per cluster)");
  cmd->add_option("--recording", args->recording, "recording directory (images, ground truth)")
      ->required();
  cmd->add_option("--run", args->run,
                  "run directory (reads clusters.json, observations.json, masks/)")
      ->required();
  cmd->add_option("--config", args->config, "pipeline configuration (section reasoning)");
  add_backend_flags(cmd, args->backend);
  cmd->add_option("--prompt", args->prompt, "direct | cot")
      ->check(CLI::IsMember({"direct", "cot"}));
  cmd->add_option("--views", args->views, "multi | single")
      ->check(CLI::IsMember({"multi", "single"}));
  cmd->callback([args] { reason(*args); });

  auto cargs = std::make_shared<Args>();
  auto* check = app.add_subcommand(
      "vlm-check", "One small request to confirm an endpoint works and answers in the format");
  check->add_option("--config", cargs->config, "pipeline configuration (section reasoning)");
  add_backend_flags(check, cargs->backend);
  check->callback([cargs] { vlm_check(*cargs); });
}

}  // namespace ctxmap::app
