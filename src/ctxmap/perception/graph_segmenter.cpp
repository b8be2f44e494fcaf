#include "ctxmap/perception/graph_segmenter.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <opencv2/ximgproc/segmentation.hpp>
#include <optional>
#include <tuple>

#include "ctxmap/core/error.hpp"
#include "ctxmap/core/union_find.hpp"

namespace ctxmap::perception {

namespace {

// Lab distance that maps to contrast 0.5 in the score (a clearly visible colour difference).
constexpr double kContrastHalf = 20.0;
// Passes over the adjacency edges: a merge can bring a region's mean within reach of a neighbour
// rejected earlier; a few passes catch that without an unbounded loop.
constexpr int kMergePasses = 4;

struct Region {
  std::array<double, 3> sum{};  // Lab
  double count = 0;
  std::array<double, 3> mean() const { return {sum[0] / count, sum[1] / count, sum[2] / count}; }
};

double lab_distance(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

std::uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b);
}

// Label pairs of 4-neighbours with differing labels, with how many pixel pairs they share.
std::vector<std::pair<std::uint64_t, int>> adjacency(const cv::Mat& labels) {
  std::vector<std::uint64_t> keys;
  for (int y = 0; y < labels.rows; ++y) {
    const int* row = labels.ptr<int>(y);
    const int* below = y + 1 < labels.rows ? labels.ptr<int>(y + 1) : nullptr;
    for (int x = 0; x < labels.cols; ++x) {
      if (x + 1 < labels.cols && row[x] != row[x + 1]) keys.push_back(edge_key(row[x], row[x + 1]));
      if (below && row[x] != below[x]) keys.push_back(edge_key(row[x], below[x]));
    }
  }
  // Sorting (rather than a hash map) keeps the order, and with it the merging, deterministic.
  std::sort(keys.begin(), keys.end());
  std::vector<std::pair<std::uint64_t, int>> out;
  for (std::size_t i = 0; i < keys.size();) {
    std::size_t j = i;
    while (j < keys.size() && keys[j] == keys[i]) ++j;
    out.emplace_back(keys[i], static_cast<int>(j - i));
    i = j;
  }
  return out;
}

int first_of(std::uint64_t key) {
  return static_cast<int>(key >> 32);
}
int second_of(std::uint64_t key) {
  return static_cast<int>(key & 0xffffffffu);
}

// Step 1. The graph pass dominates the cost and works as well on a smaller image: object-sized
// regions are what the merging builds anyway. Labels come back to full size, so the colour
// statistics and the masks keep full resolution.
cv::Mat graph_labels(const cv::Mat& bgr_image, const SegmenterConfig& c) {
  cv::Mat labels;
  const double scale = c.graph_scale;
  const bool shrink = scale < 1.0;
  cv::Mat input = bgr_image;
  if (shrink) cv::resize(bgr_image, input, cv::Size(), scale, scale, cv::INTER_AREA);
  auto gs = cv::ximgproc::segmentation::createGraphSegmentation(
      c.graph_sigma * scale, static_cast<float>(c.graph_k * scale * scale),
      std::max(1, static_cast<int>(std::lround(c.graph_min_size * scale * scale))));
  gs->processImage(input, labels);
  if (shrink) cv::resize(labels, labels, bgr_image.size(), 0, 0, cv::INTER_NEAREST);
  return labels;
}

// The Lab colour sums of the n labels.
std::vector<Region> lab_regions(const cv::Mat& bgr_image, const cv::Mat& labels, int n) {
  cv::Mat lab;
  bgr_image.convertTo(lab, CV_32FC3, 1.0 / 255.0);  // float Lab: L 0..100, not squeezed to 8 bit
  cv::cvtColor(lab, lab, cv::COLOR_BGR2Lab);
  std::vector<Region> regions(n);
  for (int y = 0; y < labels.rows; ++y) {
    const int* l = labels.ptr<int>(y);
    const cv::Vec3f* p = lab.ptr<cv::Vec3f>(y);
    for (int x = 0; x < labels.cols; ++x) {
      Region& r = regions[l[x]];
      for (int k = 0; k < 3; ++k) r.sum[k] += p[x][k];
      r.count += 1;
    }
  }
  return regions;
}

// Step 2. Greedy merging, most similar pairs first; each set's colour sums gather at its root.
void merge_regions(const cv::Mat& labels, std::vector<Region>& regions, double max_distance,
                   core::UnionFind& sets) {
  std::vector<std::tuple<double, std::uint64_t>> edges;
  for (const auto& [key, len] : adjacency(labels))
    edges.emplace_back(lab_distance(regions[first_of(key)].mean(), regions[second_of(key)].mean()),
                       key);
  std::sort(edges.begin(), edges.end());
  for (int pass = 0; pass < kMergePasses; ++pass) {
    bool merged = false;
    for (const auto& [d0, key] : edges) {
      const std::size_t a = sets.find(static_cast<std::size_t>(first_of(key)));
      const std::size_t b = sets.find(static_cast<std::size_t>(second_of(key)));
      if (a == b) continue;
      if (lab_distance(regions[a].mean(), regions[b].mean()) > max_distance) continue;
      sets.unite(a, b);
      const std::size_t root = sets.find(a), other = root == a ? b : a;
      for (int k = 0; k < 3; ++k) regions[root].sum[k] += regions[other].sum[k];
      regions[root].count += regions[other].count;
      merged = true;
    }
    if (!merged) break;
  }
}

// Relabels `labels` to compact final ids (ordered by each set's smallest label) and returns the
// final regions' colour sums.
std::vector<Region> compact_labels(cv::Mat& labels, const std::vector<Region>& regions,
                                   core::UnionFind& sets) {
  const int n = static_cast<int>(regions.size());
  std::vector<int> final_id(n, -1), root_id(n, -1);
  int m = 0;
  for (int i = 0; i < n; ++i) {
    const std::size_t r = sets.find(static_cast<std::size_t>(i));
    if (root_id[r] < 0) root_id[r] = m++;
    final_id[i] = root_id[r];
  }
  for (int y = 0; y < labels.rows; ++y) {
    int* l = labels.ptr<int>(y);
    for (int x = 0; x < labels.cols; ++x) l[x] = final_id[l[x]];
  }
  std::vector<Region> merged(m);
  for (int i = 0; i < n; ++i)
    if (sets.find(static_cast<std::size_t>(i)) == static_cast<std::size_t>(i))
      merged[root_id[i]] = regions[i];
  return merged;
}

// Per final region: area, outline pixels (a 4-neighbour differs or lies outside), how many of
// those lie on the image border, bounding box, and the contrast sums (boundary-length-weighted
// colour distance to the neighbours).
struct RegionStats {
  std::vector<int> area, outline, on_border;
  std::vector<cv::Rect> boxes;
  std::vector<double> contrast_sum, contrast_len;
};

void outline_stats(const cv::Mat& labels, RegionStats& s) {
  const int w = labels.cols, h = labels.rows;
  const std::size_t m = s.area.size();
  std::vector<int> x0(m, w), y0(m, h), x1(m, -1), y1(m, -1);
  for (int y = 0; y < h; ++y) {
    const int* l = labels.ptr<int>(y);
    const int* up = y > 0 ? labels.ptr<int>(y - 1) : nullptr;
    const int* down = y + 1 < h ? labels.ptr<int>(y + 1) : nullptr;
    for (int x = 0; x < w; ++x) {
      const int id = l[x];
      ++s.area[id];
      const bool border = x == 0 || y == 0 || x == w - 1 || y == h - 1;
      if (border) {
        ++s.outline[id];
        ++s.on_border[id];
      } else if (l[x - 1] != id || l[x + 1] != id || up[x] != id || down[x] != id) {
        ++s.outline[id];
      }
      x0[id] = std::min(x0[id], x);
      x1[id] = std::max(x1[id], x);
      y0[id] = std::min(y0[id], y);
      y1[id] = std::max(y1[id], y);
    }
  }
  for (std::size_t i = 0; i < m; ++i)
    s.boxes[i] = cv::Rect(x0[i], y0[i], x1[i] - x0[i] + 1, y1[i] - y0[i] + 1);
}

RegionStats region_stats(const cv::Mat& labels, const std::vector<Region>& merged) {
  const std::size_t m = merged.size();
  RegionStats s{std::vector<int>(m, 0),   std::vector<int>(m, 0),    std::vector<int>(m, 0),
                std::vector<cv::Rect>(m), std::vector<double>(m, 0), std::vector<double>(m, 0)};
  outline_stats(labels, s);
  for (const auto& [key, len] : adjacency(labels)) {
    const int a = first_of(key), b = second_of(key);
    const double d = lab_distance(merged[a].mean(), merged[b].mean());
    s.contrast_sum[a] += d * len;
    s.contrast_sum[b] += d * len;
    s.contrast_len[a] += len;
    s.contrast_len[b] += len;
  }
  return s;
}

// Steps 3 and 4 for final region i: its mask, or nothing when it is structure or noise.
std::optional<Mask> region_mask(const cv::Mat& labels, int i, const RegionStats& s,
                                const cv::Mat& kernel, const SegmenterConfig& c) {
  const int w = labels.cols, h = labels.rows;
  const double max_area = c.max_area_fraction * static_cast<double>(w) * h;
  if (s.area[i] < c.min_area || s.area[i] > max_area) return std::nullopt;
  if (s.outline[i] > 0 && s.on_border[i] > c.max_border_fraction * s.outline[i])
    return std::nullopt;
  // Work in the box grown by the closing radius: closing can only add pixels within it.
  const cv::Rect roi = (s.boxes[i] + cv::Size(2 * c.close_radius, 2 * c.close_radius) -
                        cv::Point(c.close_radius, c.close_radius)) &
                       cv::Rect(0, 0, w, h);
  cv::Mat local;
  cv::compare(labels(roi), i, local, cv::CMP_EQ);
  if (!kernel.empty()) cv::morphologyEx(local, local, cv::MORPH_CLOSE, kernel);
  const int a = cv::countNonZero(local);
  if (a < c.min_area) return std::nullopt;
  Mask mask;
  mask.bitmap = cv::Mat::zeros(h, w, CV_8UC1);
  local.copyTo(mask.bitmap(roi));
  mask.box = cv::boundingRect(local) + roi.tl();
  mask.area = a;
  const double compact =
      std::min(1.0, 4.0 * std::numbers::pi * s.area[i] / (double(s.outline[i]) * s.outline[i]));
  const double d = s.contrast_len[i] > 0 ? s.contrast_sum[i] / s.contrast_len[i] : 0.0;
  mask.score = 0.5 * compact + 0.5 * d / (d + kContrastHalf);
  return mask;
}

}  // namespace

std::vector<Mask> GraphSegmenter::segment(const cv::Mat& bgr_image, const cv::Mat& /*gt*/) const {
  if (bgr_image.empty()) throw core::Error("graph segmenter: the image is empty");
  if (bgr_image.type() != CV_8UC3)
    throw core::Error("graph segmenter: expected an 8-bit BGR image (8UC3)");
  const SegmenterConfig& c = config_;
  cv::Mat labels = graph_labels(bgr_image, c);
  double max_label = 0;
  cv::minMaxLoc(labels, nullptr, &max_label);
  const int n = static_cast<int>(max_label) + 1;
  std::vector<Region> regions = lab_regions(bgr_image, labels, n);
  core::UnionFind sets(static_cast<std::size_t>(n));
  merge_regions(labels, regions, c.merge_color_distance, sets);
  const std::vector<Region> merged = compact_labels(labels, regions, sets);
  const RegionStats stats = region_stats(labels, merged);

  const cv::Mat kernel =
      c.close_radius > 0 ? cv::getStructuringElement(
                               cv::MORPH_ELLIPSE, {2 * c.close_radius + 1, 2 * c.close_radius + 1})
                         : cv::Mat();
  std::vector<Mask> masks;
  for (int i = 0; i < static_cast<int>(merged.size()); ++i)
    if (auto mask = region_mask(labels, i, stats, kernel, c)) masks.push_back(std::move(*mask));
  std::stable_sort(masks.begin(), masks.end(), [](const Mask& a, const Mask& b) {
    if (a.score != b.score) return a.score > b.score;
    return std::tie(a.box.y, a.box.x) < std::tie(b.box.y, b.box.x);
  });
  return masks;
}

}  // namespace ctxmap::perception
