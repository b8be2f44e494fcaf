#include "ctxmap/association/observation.hpp"
