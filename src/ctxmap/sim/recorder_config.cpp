// Keeps ctxmap_sim a library with at least one object until the simulator's sources land.
#include "ctxmap/sim/recorder_config.hpp"
