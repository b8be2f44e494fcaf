#include "ctxmap/perception/laser_points.hpp"
