#include "ctxmap/slam/laser_frames.hpp"
