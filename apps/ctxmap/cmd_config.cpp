#include <iostream>

#include "commands.hpp"
#include "ctxmap/pipeline/config.hpp"
#include "ctxmap/sim/scene.hpp"

namespace ctxmap::app {

void register_config(CLI::App& app) {
  auto* config = app.add_subcommand("config", "Inspect the pipeline configuration");
  config->require_subcommand(1);
  config->add_subcommand("defaults", "Print every parameter with its default and meaning")
      ->callback([] { std::cout << pipeline::config_defaults_yaml(); });
  config->add_subcommand("scene", "Print every scene-file field with its default and meaning")
      ->callback([] {
        std::cout << "# ctxmap scene file (docs/scenes.md): every field with its default.\n"
                  << core::describe_defaults(sim::Scene{});
      });
  auto* check =
      config->add_subcommand("check", "Validate a configuration file (unknown keys fail)");
  auto file = std::make_shared<std::string>();
  check->add_option("file", *file, "YAML configuration")->required();
  check->callback([file] {
    pipeline::load_config(*file);
    std::cout << *file << ": ok\n";
  });
}

}  // namespace ctxmap::app
