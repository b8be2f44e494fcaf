#pragma once
// The stages a run redid (not skipped), in order: what the resume tests compare.
#include <string>
#include <vector>

#include "ctxmap/pipeline/stage.hpp"

namespace ctxmap::pipeline {

inline std::vector<std::string> redone(const std::vector<StageReport>& reports) {
  std::vector<std::string> out;
  for (const auto& r : reports)
    if (!r.skipped) out.push_back(r.name);
  return out;
}

}  // namespace ctxmap::pipeline
