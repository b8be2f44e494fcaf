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
  if (parts.ground_truth) {
    const auto gt = files_below(rec.dir(), layout::kGtDir);
    out.insert(out.end(), gt.begin(), gt.end());
  }
  return out;
}

std::vector<fs::path> files_below(const fs::path& base, const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  if (!fs::is_directory(base / dir, ec)) return out;
  for (const auto& e : fs::recursive_directory_iterator(base / dir))
    if (e.is_regular_file()) out.push_back(fs::relative(e.path(), base));
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace ctxmap::io
