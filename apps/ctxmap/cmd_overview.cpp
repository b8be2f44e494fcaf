#include <iostream>
#include <opencv2/imgcodecs.hpp>

#include "commands.hpp"
#include "ctxmap/core/error.hpp"
#include "ctxmap/io/atomic_write.hpp"
#include "ctxmap/io/recording.hpp"
#include "ctxmap/viz/frame_view.hpp"
#include "ctxmap/viz/overview.hpp"

namespace ctxmap::app {

void register_overview(CLI::App& app) {
  struct Args {
    std::string recording, out;
    double ppm = 40.0;
    int frame = -1;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("overview", "Draw a top-down picture of a recording (PNG)");
  cmd->add_option("--recording", args->recording, "recording directory")->required();
  cmd->add_option("--out", args->out, "PNG file to write")->required();
  cmd->add_option("--pixels-per-metre", args->ppm, "scale")->capture_default_str();
  cmd->add_option("--frame", args->frame,
                  "instead: one frame's image, ground-truth mask and projected laser points");
  cmd->callback([args] {
    const io::Recording rec = io::Recording::open(args->recording);
    viz::OverviewOptions opt;
    opt.pixels_per_metre = args->ppm;
    if (args->frame >= static_cast<int>(rec.frames().size()))
      throw core::Error("--frame " + std::to_string(args->frame) + " is past the last frame (" +
                        std::to_string(rec.frames().size() - 1) + ")");
    const cv::Mat img = args->frame >= 0 ? viz::render_frame_view(rec, args->frame)
                                         : viz::render_overview(rec, opt);
    std::vector<std::uint8_t> png;
    if (!cv::imencode(".png", img, png)) throw core::Error("cannot encode PNG", {args->out, 0, ""});
    io::write_file_atomic(args->out, std::string(png.begin(), png.end()));
    std::cout << "overview: wrote " << args->out << '\n';
  });
}

}  // namespace ctxmap::app
