#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "ctxmap/core/config_fields.hpp"
#include "ctxmap/io/atomic_write.hpp"
#include "ctxmap/io/recording.hpp"
#include "ctxmap/pipeline/completeness.hpp"
#include "ctxmap/pipeline/config.hpp"

namespace ctxmap::app {

namespace {

struct CompletenessArgs {
  std::string recording, run, config, out;
};

}  // namespace

void register_completeness(CLI::App& app) {
  auto args = std::make_shared<CompletenessArgs>();
  auto* cmd = app.add_subcommand(
      "completeness",
      "Map completeness of a run's point map GM (and of one built from the true poses): the "
      "share of each object's beam-hit cells that hold a map point (docs/map-completeness.md)");
  cmd->add_option("--recording", args->recording,
                  "recording with ground truth (gt/poses.csv, gt/beams)")
      ->required();
  cmd->add_option("--run", args->run, "run directory (poses.csv, gm_points.csv)")->required();
  cmd->add_option("--config", args->config,
                  "pipeline configuration (section map for the true-pose map, eval for the cells)");
  cmd->add_option("--out", args->out, "JSON output (default RUN/map_completeness.json)");
  cmd->callback([args] {
    const auto start = std::chrono::steady_clock::now();
    const pipeline::PipelineConfig config =
        args->config.empty() ? pipeline::PipelineConfig{} : pipeline::load_config(args->config);
    core::validate(config.eval, "eval");
    const io::Recording rec = io::Recording::open(args->recording);
    const auto report = pipeline::map_completeness(
        rec, args->run, config.map,
        {.cell_m = config.eval.completeness_cell, .min_hits = config.eval.completeness_min_hits});
    const std::filesystem::path out =
        args->out.empty() ? std::filesystem::path(args->run) / "map_completeness.json"
                          : std::filesystem::path(args->out);
    nlohmann::json j = {{"format", "ctxmap-map-completeness"},
                        {"format_version", 1},
                        {"recording", args->recording},
                        {"run", args->run},
                        {"cell_m", config.eval.completeness_cell},
                        {"min_hits", config.eval.completeness_min_hits},
                        {"ate_rmse", report.ate.rmse},
                        {"ate_max", report.ate.max}};
    j["map_completeness"] = pipeline::to_json(report);
    io::write_file_atomic(out, j.dump(2) + "\n");
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::cout << pipeline::to_text(report)
              << fmt::format("completeness: wrote {} ({:.1f} s)\n", out.string(), wall);
  });
}

}  // namespace ctxmap::app
