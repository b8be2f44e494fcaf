#include "ctxmap/pipeline/study.hpp"

#include <fmt/format.h>

#include <cmath>

#include "ctxmap/core/error.hpp"
#include "ctxmap/io/atomic_write.hpp"
#include "ctxmap/pipeline/run.hpp"

namespace ctxmap::pipeline {

namespace fs = std::filesystem;

namespace {

StudyRow run_row(const std::string& name, const fs::path& recording, const fs::path& dir,
                 const PipelineConfig& config, const RunOptions& options) {
  RunOptions o = options;
  o.quiet = true;
  const auto reports = run_pipeline(recording, dir, config, o);
  // A row whose VLM answers are partly missing is still a row, but must say so.
  std::string label = name;
  for (const auto& r : reports)
    if (!r.incomplete.empty()) label = name + " (incomplete " + r.name + ": " + r.incomplete + ")";
  for (const auto& r : reports) {
    if (r.name != "eval") continue;
    const auto completeness = r.summary.value("completeness", nlohmann::json());
    return {label, 100.0 * r.summary.at("miou").get<double>(),
            100.0 * r.summary.at("macc").get<double>(), 100.0 * r.summary.at("pq").get<double>(),
            completeness.is_number() ? 100.0 * completeness.get<double>() : -1.0};
  }
  throw core::Error("study needs a recording with ground truth (no eval stage ran)",
                    {recording.string(), 0, ""});
}

// Changes of more than 2 points against the first row are flagged, as the paper discusses them.
std::string cell(double v, double base, bool first) {
  if (first || std::abs(v - base) <= 2.0) return fmt::format("{:.2f}", v);
  return fmt::format("{:.2f} {}", v, v > base ? "(+)" : "(-)");
}

std::string completeness_cell(const StudyRow& row, const StudyRow& first, bool is_first) {
  if (row.completeness < 0.0) return "-";
  if (first.completeness < 0.0) return fmt::format("{:.2f}", row.completeness);
  return cell(row.completeness, first.completeness, is_first);
}

std::string table(const std::vector<StudyRow>& rows, const std::string& head) {
  std::string md =
      "| " + head + " | mIoU | mAcc | PQ | Map completeness |\n|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < rows.size(); ++i)
    md += fmt::format(
        "| {} | {} | {} | {} | {} |\n", rows[i].name, cell(rows[i].miou, rows[0].miou, i == 0),
        cell(rows[i].macc, rows[0].macc, i == 0), cell(rows[i].pq, rows[0].pq, i == 0),
        completeness_cell(rows[i], rows[0], i == 0));
  return md;
}

// completeness is empty where the recording has no beam ids.
std::string csv(const std::vector<StudyRow>& rows) {
  std::string s = "row,miou,macc,pq,completeness\n";
  for (const auto& r : rows)
    s += fmt::format("\"{}\",{:.4f},{:.4f},{:.4f},{}\n", r.name, r.miou, r.macc, r.pq,
                     r.completeness < 0.0 ? std::string() : fmt::format("{:.4f}", r.completeness));
  return s;
}

}  // namespace

StudyResult run_study(const fs::path& recording, const fs::path& out, const PipelineConfig& config,
                      const std::vector<std::string>& vlm_backends) {
  StudyResult result;
  struct Variant {
    std::string name, dir;
    PipelineConfig config;
    RunOptions options;
  };
  std::vector<Variant> variants;
  auto add = [&](std::string name, std::string dir, auto&& change, RunOptions options = {}) {
    PipelineConfig c = config;
    change(c);
    variants.push_back({std::move(name), std::move(dir), c, options});
  };
  add("full pipeline", "full", [](PipelineConfig&) {});
  add("single-view", "single_view", [](PipelineConfig& c) { c.reasoning.views.views = "single"; });
  add("oracle segmentation", "oracle_segmentation",
      [](PipelineConfig& c) { c.perception.segmentation.backend = "oracle"; });
  add("oracle clustering", "oracle_clustering",
      [](PipelineConfig& c) { c.association.backend = "oracle"; });
  add("oracle VLM", "oracle_vlm",
      [](PipelineConfig& c) { c.reasoning.backend.backend = "oracle"; });
  add(
      "oracle fusion", "oracle_fusion", [](PipelineConfig&) {}, RunOptions{.oracle_fusion = true});
  add(
      "all oracles", "all_oracles",
      [](PipelineConfig& c) {
        c.perception.segmentation.backend = "oracle";
        c.association.backend = "oracle";
        c.reasoning.backend.backend = "oracle";
      },
      RunOptions{.oracle_fusion = true});
  for (const auto& v : variants)
    result.component.push_back(run_row(v.name, recording, out / v.dir, v.config, v.options));

  for (const auto& backend : vlm_backends)
    for (const std::string prompt : {"direct", "cot"}) {
      PipelineConfig c = config;
      c.reasoning.backend.backend = backend;
      c.reasoning.prompt = prompt;
      result.vlm.push_back(run_row(backend + " / " + prompt, recording,
                                   out / fmt::format("vlm_{}_{}", backend, prompt), c, {}));
    }

  std::string md =
      "# Study\n\nRecording: `" + recording.string() +
      "`. Values in percent; (+)/(-): more than 2 points above/below the first row.\n\n"
      "## Component analysis (paper's Table II)\n\n" +
      table(result.component, "configuration");
  if (!result.vlm.empty())
    md += "\n## VLM backends and prompts (paper's Table I)\n\n" +
          table(result.vlm, "backend / prompt");
  result.markdown = md;
  io::write_file_atomic(out / "study.md", md);
  io::write_file_atomic(out / "table2.csv", csv(result.component));
  if (!result.vlm.empty()) io::write_file_atomic(out / "table1.csv", csv(result.vlm));
  return result;
}

}  // namespace ctxmap::pipeline
