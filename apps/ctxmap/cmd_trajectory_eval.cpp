#include "commands.hpp"

namespace ctxmap::app {

void register_trajectory_eval(CLI::App&) {}

}  // namespace ctxmap::app
