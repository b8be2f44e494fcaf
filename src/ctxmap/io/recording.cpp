#include "ctxmap/io/recording.hpp"
