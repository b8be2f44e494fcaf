#include "commands.hpp"

namespace ctxmap::app {

void register_slam(CLI::App&) {}

}  // namespace ctxmap::app
