#pragma once
// Where ctxmap's data files (prompt templates, the ontology, scenes) live at run time. An
// installed or copied binary must not depend on the checkout it was built from, so the data is
// found relative to the executable; the source tree is only a fallback for a binary that still
// runs from its own build tree (developers, tests).

#include <filesystem>
#include <optional>
#include <string_view>
#include <vector>

namespace ctxmap::core {

// Everything the search depends on, so tests can drive it without touching the process.
struct ResourceSearch {
  std::optional<std::filesystem::path> share_dir;  // $CTXMAP_SHARE_DIR, when set and non-empty
  std::filesystem::path executable;                // the running binary (/proc/self/exe)
  std::filesystem::path build_dir;                 // the build tree the binary was built in
  std::filesystem::path source_dir;                // the source tree that build came from
};

// The search of this process: the environment, /proc/self/exe and the compiled-in build and
// source directories.
ResourceSearch process_resource_search();

// The directories tried for resource `name`, in order. A set share_dir is the user's explicit
// choice and the only candidate; otherwise <exe dir>/../share/ctxmap/<name>, then
// <source_dir>/<name> when the executable lies inside build_dir.
std::vector<std::filesystem::path> resource_candidates(std::string_view name,
                                                       const ResourceSearch& search);

// The first candidate that is a directory; throws core::Error naming every path tried otherwise.
// (The config key reasoning.prompts_dir, which overrides all of this, is the caller's business.)
std::filesystem::path resource_dir(std::string_view name, const ResourceSearch& search);
std::filesystem::path resource_dir(std::string_view name);

}  // namespace ctxmap::core
