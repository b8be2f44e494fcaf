#include <fmt/format.h>

#include <iostream>

#include "commands.hpp"
#include "ctxmap/core/progress.hpp"
#include "ctxmap/io/recording.hpp"
#include "ctxmap/io/recording_check.hpp"

namespace ctxmap::app {

void register_check(CLI::App& app) {
  auto dir = std::make_shared<std::string>();
  auto* cmd = app.add_subcommand("check",
                                 "Validate a recording (every table, and every scan, image and "
                                 "mask read and decoded) and print what it holds");
  cmd->add_option("--recording", *dir, "recording directory")->required();
  cmd->callback([dir] {
    const io::Recording rec = io::Recording::open(*dir);
    // What the stages will read, read now: a recording that passes check does not fail later.
    core::Progress progress("check", rec.frames().size(), "frames");
    const io::RecordingCheckSummary data =
        io::verify_recording_data(rec, [&](std::size_t, std::size_t) { progress.tick(); });
    progress.finish();
    const auto& frames = rec.frames();
    int images = 0;
    for (const auto& f : frames) images += !f.image.empty();
    const double span =
        frames.empty() ? 0.0 : (frames.back().stamp_ns - frames.front().stamp_ns) * 1e-9;
    std::cout << fmt::format("{}: recording '{}' (format {}), {} frames over {:.1f} s, {} images\n",
                             *dir, rec.info().name, rec.info().format_version, frames.size(), span,
                             images);
    const auto& cam = rec.calibration().camera;
    std::cout << fmt::format("  camera {}: {}x{}, fx {:.1f} fy {:.1f}\n",
                             rec.calibration().camera_name, cam.width, cam.height, cam.fx, cam.fy);
    for (const auto& l : rec.calibration().lasers)
      std::cout << fmt::format("  laser {}: {} beams, {:.1f}..{:.1f} deg, range {:.2f}..{:.1f} m\n",
                               l.name, l.beam_count(), l.angle_min * 57.29577951308232,
                               l.angle_max * 57.29577951308232, l.range_min, l.range_max);
    if (const auto& gt = rec.ground_truth())
      std::cout << fmt::format("  ground truth: {} poses, {} objects, masks {}, beam ids {}\n",
                               gt->poses.size(), gt->objects.size(), gt->has_masks ? "yes" : "no",
                               gt->has_beams ? "yes" : "no");
    else
      std::cout << "  ground truth: none\n";
    std::cout << fmt::format("  read: {} scans, {} images, {} masks, {} beam-id files\n",
                             data.scans, data.images, data.masks, data.beam_files);
  });
}

}  // namespace ctxmap::app
