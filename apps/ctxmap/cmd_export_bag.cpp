#include <fmt/format.h>

#include <iostream>

#include "commands.hpp"
#include "ctxmap/bag/export.hpp"
#include "ctxmap/io/recording.hpp"

namespace ctxmap::app {

void add_bag_options(CLI::App& cmd, BagOptionArgs& args, const std::string& prefix) {
  cmd.add_option("--storage", args.storage,
                 "bag storage: mcap (one .mcap file) or sqlite3 (a "
                 "rosbag2 directory)")
      ->capture_default_str();
  cmd.add_option("--compression", args.compression,
                 prefix + "none, zstd or lz4 (MCAP chunks); sqlite3: none or zstd (per message)")
      ->capture_default_str();
  cmd.add_option("--images", args.images,
                 prefix +
                     "jpeg: the recording's image files unchanged as sensor_msgs/CompressedImage; "
                     "raw: decoded sensor_msgs/Image bgr8")
      ->capture_default_str();
}

bag::ExportOptions BagOptionArgs::parse() const {
  bag::ExportOptions options;
  options.storage = bag::export_storage_from_string(storage);
  options.compression = bag::export_compression_from_string(compression);
  options.jpeg_images = bag::jpeg_images_from_string(images);
  bag::validate(options);
  return options;
}

std::uintmax_t bag_bytes(const std::filesystem::path& out) {
  std::uintmax_t total = 0;
  for (const auto& f : bag::bag_files(out)) total += std::filesystem::file_size(f);
  return total;
}

void register_export_bag(CLI::App& app) {
  struct Args {
    std::string recording, out;
    BagOptionArgs bag;
    bool force = false;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "export-bag",
      "Write a recording as a ROS 2 bag (MCAP or sqlite3) for Foxglove, RViz and ros2 bag play:\n"
      "/tf_static, /tf, /odom, /<laser>/scan, camera images and /camera/camera_info, and ground\n"
      "truth on /ground_truth/* (docs/ros2.md, Export)");
  cmd->add_option("--recording", args->recording, "recording directory")->required();
  cmd->add_option("--out", args->out, "bag to create: a .mcap file, or a directory for sqlite3")
      ->required();
  add_bag_options(*cmd, args->bag, "");
  cmd->add_flag("--force", args->force, "replace an existing bag");
  cmd->callback([args] {
    const bag::ExportOptions options = args->bag.parse();
    const io::Recording rec = io::Recording::open(args->recording);
    bag::export_bag(rec, args->out, options, args->force);
    std::cout << fmt::format(
        "export-bag: wrote {} ({}, compression {}, images {}): {} frames, {} "
        "bytes\n",
        args->out, args->bag.storage, args->bag.compression, args->bag.images, rec.frames().size(),
        bag_bytes(args->out));
  });
}

}  // namespace ctxmap::app
