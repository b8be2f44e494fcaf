#include "ctxmap/pipeline/stage.hpp"

#include <fmt/format.h>

#include <chrono>
#include <iostream>
#include <map>

#include "ctxmap/io/atomic_write.hpp"
#include "ctxmap/io/recording_files.hpp"
#include "ctxmap/pipeline/file_hashes.hpp"
#include "ctxmap/reasoning/sha256.hpp"

namespace ctxmap::pipeline {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

using Hashes = std::map<std::string, std::string>;

Hashes input_hashes(const StageInputs& in, const StageRunOptions& o, FileHashes& files) {
  Hashes h;
  std::vector<fs::path> run_files = in.run_files;
  for (const auto& d : in.run_dirs) {
    const auto below = io::files_below(o.run_dir, d);
    run_files.insert(run_files.end(), below.begin(), below.end());
  }
  for (const auto& f : run_files) h["run:" + f.generic_string()] = files.hash(o.run_dir / f);
  for (const auto& f : in.recording_files)
    h["recording:" + f.generic_string()] = files.hash(o.recording_dir / f);
  for (const auto& f : in.resources) h["resource:" + f.generic_string()] = files.hash(f);
  return h;
}

std::vector<fs::path> output_paths(const Stage& stage, const fs::path& run) {
  std::vector<fs::path> out(stage.output_files.begin(), stage.output_files.end());
  for (const auto& d : stage.output_dirs) {
    const auto below = io::files_below(run, d);
    out.insert(out.end(), below.begin(), below.end());
  }
  return out;
}

Hashes output_hashes(const std::vector<fs::path>& outputs, const fs::path& run, FileHashes& files) {
  Hashes h;
  for (const auto& f : outputs) h[f.generic_string()] = files.hash(run / f);
  return h;
}

std::string fingerprint(const std::string& config_sha, const Hashes& inputs,
                        const std::string& upstream) {
  reasoning::Sha256 h;
  h.add(config_sha).add(json(inputs).dump()).add(upstream);
  return h.hex();
}

// The manifest's summary when the stage is up to date, nothing otherwise.
std::optional<json> up_to_date(const fs::path& manifest, const std::string& fp, const fs::path& run,
                               FileHashes& files) {
  std::error_code ec;
  if (!fs::is_regular_file(manifest, ec)) return std::nullopt;
  try {
    const json m = json::parse(io::read_file(manifest));
    if (m.value("format", "") != "ctxmap-stage" || m.value("format_version", 0) != 2 ||
        m.value("fingerprint", "") != fp)
      return std::nullopt;
    // Every output as it was written: a missing, truncated or edited artifact means redo.
    const auto outputs = m.at("outputs").get<Hashes>();
    if (outputs.empty()) return std::nullopt;
    for (const auto& [f, h] : outputs)
      if (files.hash(run / f) != h) return std::nullopt;
    return m.value("summary", json::object());
  } catch (const std::exception&) {
    return std::nullopt;  // an unreadable manifest is no proof of anything
  }
}

void remove_outputs(const Stage& stage, const fs::path& run) {
  std::error_code ec;
  for (const auto& f : stage.output_files) fs::remove(run / f, ec);
  for (const auto& d : stage.output_dirs) fs::remove_all(run / d, ec);
}

}  // namespace

std::vector<StageReport> run_stages(const std::vector<Stage>& stages,
                                    const StageRunOptions& options) {
  const fs::path& run = options.run_dir;
  fs::create_directories(run / "stages");
  FileHashes files(run / "stages" / "file_hashes.json");
  std::vector<StageReport> reports;
  std::string upstream = options.upstream;
  const std::size_t total = options.total != 0 ? options.total : stages.size();
  for (std::size_t k = 0; k < stages.size(); ++k) {
    const Stage& stage = stages[k];
    const std::string config_sha = reasoning::sha256_hex(stage.inputs.config);
    const Hashes inputs = input_hashes(stage.inputs, options, files);
    const std::string fp = fingerprint(config_sha, inputs, upstream);
    const fs::path manifest = run / "stages" / (stage.name + ".json");
    StageReport report;
    report.name = stage.name;
    const auto line = [&](const std::string& what) {
      if (!options.quiet)
        std::cout << fmt::format("[{}/{}] {:<8} {}\n", options.first_number + k, total, stage.name,
                                 what);
    };
    if (auto summary = up_to_date(manifest, fp, run, files)) {
      report.skipped = true;
      report.summary = std::move(*summary);
      line("unchanged, skipped");
    } else {
      // The old manifest goes first: a stage interrupted half-way must not look complete.
      std::error_code ec;
      fs::remove(manifest, ec);
      const auto t0 = std::chrono::steady_clock::now();
      StageOutcome outcome;
      try {
        outcome = stage.run();
      } catch (...) {
        remove_outputs(stage, run);
        files.save();
        throw;
      }
      report.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      report.summary = std::move(outcome.summary);
      report.incomplete = std::move(outcome.incomplete);
      if (report.incomplete.empty()) {
        const json m = {{"format", "ctxmap-stage"},
                        {"format_version", 2},
                        {"stage", stage.name},
                        {"fingerprint", fp},
                        {"upstream", upstream},
                        {"config_sha256", config_sha},
                        {"inputs", inputs},
                        {"outputs", output_hashes(output_paths(stage, run), run, files)},
                        {"wall_s", report.wall_s},
                        {"summary", report.summary}};
        io::write_file_atomic(manifest, m.dump(2) + "\n");
      }
      line(fmt::format("{:.2f} s  {}{}", report.wall_s, report.summary.dump(),
                       report.incomplete.empty() ? "" : "  INCOMPLETE: " + report.incomplete));
    }
    upstream = fp;
    report.fingerprint = fp;
    reports.push_back(std::move(report));
  }
  files.save();
  return reports;
}

}  // namespace ctxmap::pipeline
