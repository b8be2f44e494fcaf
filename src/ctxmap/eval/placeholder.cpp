#include "ctxmap/core/trajectory.hpp"
