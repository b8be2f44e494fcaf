#include <CLI/CLI.hpp>
#include <iostream>

#include "ctxmap/core/error.hpp"
#include "ctxmap/pipeline/config.hpp"

int main(int argc, char** argv) {
  CLI::App app{"ctxmap: contextual semantic maps from laser, camera and odometry recordings"};
  app.require_subcommand(1);
  auto* config = app.add_subcommand("config", "Inspect the pipeline configuration");
  config->require_subcommand(1);
  config->add_subcommand("defaults", "Print every parameter with its default and meaning")
      ->callback([] { std::cout << ctxmap::pipeline::config_defaults_yaml(); });
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "ctxmap: error: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
