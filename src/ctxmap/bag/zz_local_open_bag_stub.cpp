// LOCAL ONLY, never committed: open_bag until the lead wires it.
#include <fstream>
#include "ctxmap/bag/bag.hpp"
#include "ctxmap/bag/ros1_bag.hpp"
#include "ctxmap/core/error.hpp"
namespace ctxmap::bag {
std::unique_ptr<BagReader> open_bag(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  char head[12] = {};
  f.read(head, 12);
  if (std::string(head, 12) == "#ROSBAG V2.0") return open_ros1_bag(path);
  throw core::Error("open_bag: not wired yet", {path.string(), 0, ""});
}
}  // namespace ctxmap::bag
