#include "ctxmap/io/recording_files.hpp"

#include <algorithm>
#include <set>

#include "ctxmap/io/recording_layout.hpp"

namespace ctxmap::io {

namespace fs = std::filesystem;

std::vector<fs::path> recording_files(const Recording& rec, const RecordingParts& parts) {
  std::vector<fs::path> out = {layout::kRecordingYaml, layout::kFramesCsv};
  std::set<fs::path> named;  // a converter may name one file in several rows
  for (const auto& f : rec.frames()) {
    if (parts.images && !f.image.empty()) named.insert(f.image);
    if (parts.scans)
      for (const auto& s : f.scans)
        if (!s.empty()) named.insert(s);
  }
  out.insert(out.end(), named.begin(), named.end());
  std::error_code ec;
  const fs::path gt = rec.dir() / layout::kGtDir;
  if (parts.ground_truth && fs::is_directory(gt, ec)) {
    std::vector<fs::path> below;
    for (const auto& e : fs::recursive_directory_iterator(gt))
      if (e.is_regular_file()) below.push_back(fs::relative(e.path(), rec.dir()));
    std::sort(below.begin(), below.end());
    out.insert(out.end(), below.begin(), below.end());
  }
  return out;
}

}  // namespace ctxmap::io
