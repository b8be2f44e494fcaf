#pragma once
// Each subcommand registers itself on the root app; main() only wires them and reports errors.

#include <CLI/CLI.hpp>

namespace ctxmap::app {

void register_config(CLI::App& app);
void register_simulate(CLI::App& app);
void register_check(CLI::App& app);
void register_overview(CLI::App& app);
void register_slam(CLI::App& app);
void register_trajectory_eval(CLI::App& app);
void register_perception(CLI::App& app);
void register_reason(CLI::App& app);
void register_run(CLI::App& app);
void register_bag(CLI::App& app);     // bag info
void register_import(CLI::App& app);  // import --bag

}  // namespace ctxmap::app
