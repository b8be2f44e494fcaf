#include <fmt/format.h>

#include <iostream>

#include "commands.hpp"
#include "ctxmap/bag/bag.hpp"
#include "ctxmap/bag/bag_info.hpp"
#include "ctxmap/bag/import.hpp"
#include "ctxmap/io/atomic_write.hpp"
#include "ctxmap/pipeline/config.hpp"

namespace ctxmap::app {
namespace {

bag::ImportConfig import_config(const std::string& config_file) {
  if (config_file.empty()) return {};
  return pipeline::load_config(config_file).importer;
}

}  // namespace

void register_bag(CLI::App& app) {
  auto* bag_cmd = app.add_subcommand("bag", "Inspect ROS bags (MCAP, rosbag2 sqlite3, ROS 1)");
  bag_cmd->require_subcommand(1);
  auto path = std::make_shared<std::string>();
  auto config = std::make_shared<std::string>();
  auto* info = bag_cmd->add_subcommand(
      "info", "What a bag holds (like ros2 bag info) and which topics ctxmap would use");
  info->add_option("BAG", *path, "the .mcap / .bag file or rosbag2 directory")->required();
  info->add_option("--config", *config, "pipeline config whose import: section picks topics");
  info->callback([path, config] {
    auto reader = bag::open_bag(*path);
    std::cout << bag::bag_info_text(reader->summary(), reader->warnings(), import_config(*config));
  });
}

void register_import(CLI::App& app) {
  auto bag_path = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto config = std::make_shared<std::string>();
  auto force = std::make_shared<bool>(false);
  auto* cmd = app.add_subcommand(
      "import", "Turn a ROS bag into a recording (report printed and written beside it)");
  cmd->add_option("--bag", *bag_path, "the .mcap / .bag file or rosbag2 directory")->required();
  cmd->add_option("--out", *out, "recording directory to create")->required();
  cmd->add_option("--config", *config, "pipeline config (its import: section)");
  cmd->add_flag("--force", *force, "replace an existing recording");
  cmd->callback([=] {
    const bag::ImportConfig c = import_config(*config);
    auto reader = bag::open_bag(*bag_path);
    const bag::ImportReport report = bag::import_bag(*reader, *out, c, *force);
    std::cout << report.text();
    const auto report_path = bag::import_report_path(*out);
    io::write_file_atomic(report_path, report.json().dump(2) + "\n");
    std::cout << "  report: " << report_path.string() << "\n";
  });
}

}  // namespace ctxmap::app
