#include "ctxmap/io/carmen.hpp"
