#include "ctxmap/core/resources.hpp"

#include <fmt/format.h>

#include <cstdlib>
#include <system_error>

#include "ctxmap/core/error.hpp"

// Set on this file only (CMakeLists.txt), so no other object depends on where the checkout is.
#ifndef CTXMAP_BUILD_DIR
#error "CTXMAP_BUILD_DIR must name the build tree"
#endif
#ifndef CTXMAP_SOURCE_TREE
#error "CTXMAP_SOURCE_TREE must name the source tree"
#endif

namespace ctxmap::core {

namespace fs = std::filesystem;

namespace {

// Resolves symlinks where the path exists, so a prefix comparison is not fooled by them.
fs::path normal(const fs::path& p) {
  std::error_code ec;
  fs::path out = fs::weakly_canonical(p, ec);
  return (ec ? p : out).lexically_normal();
}

bool inside(const fs::path& file, const fs::path& dir) {
  if (file.empty() || dir.empty()) return false;
  const fs::path f = normal(file), d = normal(dir);
  auto fi = f.begin();
  for (auto di = d.begin(); di != d.end(); ++di, ++fi) {
    if (di->empty()) continue;  // the trailing "" of a path that ends in a separator
    if (fi == f.end() || *fi != *di) return false;
  }
  return true;
}

}  // namespace

ResourceSearch process_resource_search() {
  ResourceSearch s;
  if (const char* env = std::getenv("CTXMAP_SHARE_DIR"); env && *env) s.share_dir = fs::path(env);
  std::error_code ec;
  s.executable = fs::read_symlink("/proc/self/exe", ec);
  if (ec) s.executable.clear();
  s.build_dir = CTXMAP_BUILD_DIR;
  s.source_dir = CTXMAP_SOURCE_TREE;
  return s;
}

std::vector<fs::path> resource_candidates(std::string_view name, const ResourceSearch& search) {
  if (search.share_dir) return {*search.share_dir / name};
  std::vector<fs::path> out;
  if (!search.executable.empty())
    out.push_back(
        (search.executable.parent_path() / ".." / "share" / "ctxmap" / name).lexically_normal());
  if (!search.source_dir.empty() && inside(search.executable, search.build_dir))
    out.push_back(search.source_dir / name);
  return out;
}

fs::path resource_dir(std::string_view name, const ResourceSearch& search) {
  const auto candidates = resource_candidates(name, search);
  std::string tried;
  for (const auto& c : candidates) {
    std::error_code ec;
    if (fs::is_directory(c, ec)) return c;
    tried += (tried.empty() ? "" : ", ") + c.string();
  }
  const std::string hint =
      search.share_dir ? "CTXMAP_SHARE_DIR is set; unset it or point it at <prefix>/share/ctxmap"
                       : "install ctxmap (cmake --install) or set CTXMAP_SHARE_DIR";
  throw Error(fmt::format("cannot find ctxmap's {} directory (tried: {}); {}", name,
                          tried.empty() ? "nothing" : tried, hint));
}

fs::path resource_dir(std::string_view name) {
  return resource_dir(name, process_resource_search());
}

}  // namespace ctxmap::core
