#include "ctxmap/io/scan_file.hpp"
