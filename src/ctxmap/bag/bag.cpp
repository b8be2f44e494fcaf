#include "ctxmap/bag/bag.hpp"

namespace ctxmap::bag {

std::string to_string(Storage storage) {
  switch (storage) {
    case Storage::kMcap:
      return "mcap";
    case Storage::kSqlite3:
      return "sqlite3";
    case Storage::kRos1:
      return "ros1";
  }
  return "";
}

}  // namespace ctxmap::bag
