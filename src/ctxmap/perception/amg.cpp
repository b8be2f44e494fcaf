#include "ctxmap/perception/amg.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <numeric>
#include <opencv2/imgproc.hpp>
#include <string>
#include <utility>

#include "ctxmap/core/error.hpp"

namespace ctxmap::perception {

AmgStats& AmgStats::operator+=(const AmgStats& o) {
  encodes += o.encodes;
  decodes += o.decodes;
  masks_decoded += o.masks_decoded;
  after_iou += o.after_iou;
  after_stability += o.after_stability;
  after_crop_edge += o.after_crop_edge;
  after_nms += o.after_nms;
  masks += o.masks;
  return *this;
}

namespace {

// The reference compares float32 logits, IoU predictions and stability scores with Python floats,
// which PyTorch rounds to float32 first; rounding the same way keeps borderline values on the
// side the reference puts them.
float f32(double v) {
  return static_cast<float>(v);
}

std::string size_text(cv::Size s) {
  return std::to_string(s.width) + "x" + std::to_string(s.height);
}

// Pixels of `m` above `threshold`; `scratch` is reused so that a batch of masks allocates once.
int count_above(const cv::Mat& m, float threshold, cv::Mat& scratch) {
  cv::compare(m, cv::Scalar(threshold), scratch, cv::CMP_GT);
  return cv::countNonZero(scratch);
}

double stability(const cv::Mat& logits, double mask_threshold, double offset, cv::Mat& scratch) {
  if (logits.empty()) return 0.0;
  const int inner = count_above(logits, f32(mask_threshold + offset), scratch);
  const int outer = count_above(logits, f32(mask_threshold - offset), scratch);
  return outer == 0 ? 0.0 : static_cast<double>(inner) / outer;
}

// A decoded mask that passed the filters, kept as its bounding box's contents only: full-size
// bitmaps of all survivors of a 1,024-prompt grid can take gigabytes.
struct Candidate {
  cv::Mat roi;             // CV_8UC1, 0 / 255, the mask inside its box; empty for an empty mask
  cv::Vec4i box;           // x0, y0, x1, y1 (inclusive) in image pixels
  float iou = 0.0f;        // the model's prediction
  cv::Rect crop;           // the crop it was decoded in
  std::size_t prompt = 0;  // index of its prompt, to restore prompt order in masks_from_prompts
};

std::vector<Candidate> keep_only(std::vector<Candidate>& candidates, const std::vector<int>& keep) {
  std::vector<Candidate> kept;
  kept.reserve(keep.size());
  for (const int i : keep) kept.push_back(std::move(candidates[static_cast<std::size_t>(i)]));
  return kept;
}

// Box NMS over candidates scored by their predicted IoU, in the order NMS keeps them.
std::vector<Candidate> nms_by_iou(std::vector<Candidate>& candidates, double threshold) {
  std::vector<cv::Vec4i> boxes;
  std::vector<double> scores;
  boxes.reserve(candidates.size());
  scores.reserve(candidates.size());
  for (const Candidate& c : candidates) {
    boxes.push_back(c.box);
    scores.push_back(c.iou);
  }
  return keep_only(candidates, box_nms(boxes, scores, threshold));
}

void check_image(const cv::Mat& bgr) {
  if (bgr.empty() || bgr.type() != CV_8UC3)
    throw core::Error(
        "amg: the image must be a non-empty 8-bit 3-channel BGR image (CV_8UC3), got " +
        size_text(bgr.size()) + " of type " + std::to_string(bgr.type()));
}

std::unique_ptr<PromptableModel::Embedding> encode(const PromptableModel& model,
                                                   const cv::Mat& image, AmgStats& stats) {
  auto embedding = model.encode(image);
  if (!embedding) throw core::Error("amg: the promptable model returned no embedding");
  ++stats.encodes;
  return embedding;
}

// Filters 1-4 of the reference (predicted IoU, stability, binarisation and box, crop edge) on the
// answers to one decode call; survivors are appended to `out`. prompt_ids: the prompt index of
// each answer.
void filter_answers(const std::vector<PromptMasks>& answers,
                    const std::vector<std::size_t>& prompt_ids, const cv::Rect& crop,
                    cv::Size image, const AmgConfig& config, std::vector<Candidate>& out,
                    AmgStats& stats, cv::Mat& scratch) {
  if (answers.size() != prompt_ids.size())
    throw core::Error("amg: the promptable model answered " + std::to_string(answers.size()) +
                      " of " + std::to_string(prompt_ids.size()) + " prompts");
  const float iou_thresh = f32(config.pred_iou_thresh);
  const float stability_thresh = f32(config.stability_score_thresh);
  const float mask_thresh = f32(config.mask_threshold);
  const cv::Vec4i shift(crop.x, crop.y, crop.x, crop.y);
  for (std::size_t i = 0; i < answers.size(); ++i) {
    const PromptMasks& answer = answers[i];
    if (answer.logits.size() != answer.iou_predictions.size())
      throw core::Error("amg: the promptable model gave " + std::to_string(answer.logits.size()) +
                        " masks but " + std::to_string(answer.iou_predictions.size()) +
                        " IoU predictions");
    for (std::size_t k = 0; k < answer.logits.size(); ++k) {
      const cv::Mat& logits = answer.logits[k];
      if (logits.type() != CV_32FC1 || logits.size() != crop.size())
        throw core::Error("amg: mask logits must be CV_32FC1 at the encoded image's size " +
                          size_text(crop.size()) + ", got " + size_text(logits.size()) +
                          " of type " + std::to_string(logits.type()));
      ++stats.masks_decoded;
      const float iou = answer.iou_predictions[k];
      if (config.pred_iou_thresh > 0.0 && !(iou > iou_thresh)) continue;
      ++stats.after_iou;
      if (config.stability_score_thresh > 0.0) {
        const float s =
            f32(stability(logits, config.mask_threshold, config.stability_score_offset, scratch));
        if (!(s >= stability_thresh)) continue;
      }
      ++stats.after_stability;
      cv::compare(logits, cv::Scalar(mask_thresh), scratch, cv::CMP_GT);
      const cv::Rect rect = cv::boundingRect(scratch);
      // The reference shifts every box by the crop origin, the all-zero box of an empty mask too,
      // so an empty mask in an inner crop sits on that crop's corner and is dropped below.
      const cv::Vec4i box = (rect.area() > 0 ? cv::Vec4i(rect.x, rect.y, rect.x + rect.width - 1,
                                                         rect.y + rect.height - 1)
                                             : cv::Vec4i(0, 0, 0, 0)) +
                            shift;
      if (box_near_crop_edge(box, crop, image)) continue;
      ++stats.after_crop_edge;
      Candidate c;
      if (rect.area() > 0) c.roi = scratch(rect).clone();
      c.box = box;
      c.iou = iou;
      c.crop = crop;
      c.prompt = prompt_ids[i];
      out.push_back(std::move(c));
    }
  }
}

Mask to_mask(const Candidate& c, cv::Size image) {
  Mask m;
  m.bitmap = cv::Mat::zeros(image, CV_8UC1);
  if (!c.roi.empty()) {
    m.box = cv::Rect(c.box[0], c.box[1], c.roi.cols, c.roi.rows);
    c.roi.copyTo(m.bitmap(m.box));
    m.area = cv::countNonZero(c.roi);
  }
  m.score = std::clamp(static_cast<double>(c.iou), 0.0, 1.0);
  m.gt_instance = -1;
  return m;
}

// The reference's postprocess_small_regions: holes, then islands, removed from every mask; NMS
// over the cleaned boxes scored 1 for an untouched mask and 0 for a changed one, so a mask that
// needed cleaning gives way to an overlapping one that did not.
std::vector<Mask> remove_small_regions_and_nms(std::vector<Mask> masks, int min_area,
                                               double nms_thresh) {
  if (masks.empty()) return masks;
  std::vector<cv::Mat> cleaned(masks.size());
  std::vector<cv::Vec4i> boxes(masks.size());
  std::vector<double> scores(masks.size());
  for (std::size_t i = 0; i < masks.size(); ++i) {
    cv::Mat bitmap = masks[i].bitmap.clone();
    const bool holes = remove_small_regions(bitmap, min_area, true);
    const bool islands = remove_small_regions(bitmap, min_area, false);
    const bool changed = holes || islands;
    scores[i] = changed ? 0.0 : 1.0;
    boxes[i] = mask_box_xyxy(bitmap);
    if (changed) cleaned[i] = std::move(bitmap);
  }
  std::vector<Mask> out;
  for (const int k : box_nms(boxes, scores, nms_thresh)) {
    const auto i = static_cast<std::size_t>(k);
    Mask m = std::move(masks[i]);
    if (!cleaned[i].empty()) {
      m.bitmap = std::move(cleaned[i]);
      m.box = cv::boundingRect(m.bitmap);
      m.area = cv::countNonZero(m.bitmap);
    }
    out.push_back(std::move(m));
  }
  return out;
}

std::vector<Mask> finish(std::vector<Candidate>& candidates, cv::Size image,
                         const AmgConfig& config) {
  std::vector<Mask> masks;
  masks.reserve(candidates.size());
  for (const Candidate& c : candidates) masks.push_back(to_mask(c, image));
  candidates.clear();
  if (config.min_mask_region_area > 0)
    // The reference runs this NMS at the larger of the two NMS thresholds.
    masks = remove_small_regions_and_nms(std::move(masks), config.min_mask_region_area,
                                         std::max(config.box_nms_thresh, config.crop_nms_thresh));
  return masks;
}

// One crop of the reference's _process_crop: the crop encoded on its own, the layer's grid scaled
// to the crop's size, decoded in batches, then box NMS within the crop.
void process_crop(const PromptableModel& model, const cv::Mat& bgr, const cv::Rect& crop,
                  const std::vector<core::Vec2>& grid, const AmgConfig& config,
                  std::vector<Candidate>& out, AmgStats& stats) {
  if (grid.empty() || crop.area() <= 0) return;
  const bool whole = crop == cv::Rect(0, 0, bgr.cols, bgr.rows);
  // A view into the image would hand the model a non-continuous matrix.
  const cv::Mat image = whole ? bgr : bgr(crop).clone();
  const auto embedding = encode(model, image, stats);
  std::vector<Candidate> candidates;
  cv::Mat scratch;
  const auto batch = std::min(static_cast<std::size_t>(config.points_per_batch),
                              std::max<std::size_t>(1, model.max_prompts_per_decode(crop.size())));
  for (std::size_t start = 0; start < grid.size(); start += batch) {
    const std::size_t end = std::min(grid.size(), start + batch);
    std::vector<Prompt> prompts;
    std::vector<std::size_t> ids;
    prompts.reserve(end - start);
    for (std::size_t i = start; i < end; ++i) {
      Prompt p;
      p.points = {core::Vec2(grid[i].x() * crop.width, grid[i].y() * crop.height)};
      p.labels = {1};
      prompts.push_back(std::move(p));
      ids.push_back(i);
    }
    const std::vector<PromptMasks> answers = model.decode(*embedding, prompts, true);
    stats.decodes += static_cast<int>(prompts.size());
    filter_answers(answers, ids, crop, bgr.size(), config, candidates, stats, scratch);
  }
  for (Candidate& c : nms_by_iou(candidates, config.box_nms_thresh)) out.push_back(std::move(c));
}

}  // namespace

std::vector<core::Vec2> point_grid(int n_per_side) {
  std::vector<core::Vec2> points;
  if (n_per_side <= 0) return points;
  const int n = n_per_side;
  const double start = 1.0 / (2.0 * n);
  const double stop = 1.0 - start;
  // numpy.linspace's arithmetic (start + i * step, the last value exactly stop), so the prompts
  // match the reference's to the bit.
  const double step = n > 1 ? (stop - start) / (n - 1) : 0.0;
  std::vector<double> side(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) side[static_cast<std::size_t>(i)] = start + i * step;
  if (n > 1) side.back() = stop;
  points.reserve(side.size() * side.size());
  for (const double y : side)
    for (const double x : side) points.emplace_back(x, y);
  return points;
}

std::vector<CropBox> crop_boxes(cv::Size image, int n_layers, double overlap_ratio) {
  if (image.width <= 0 || image.height <= 0)
    throw core::Error("crop_boxes: the image must not be empty, got " + size_text(image));
  if (n_layers < 0) throw core::Error("crop_boxes: n_layers must be >= 0");
  const int short_side = std::min(image.width, image.height);
  std::vector<CropBox> boxes{{cv::Rect(0, 0, image.width, image.height), 0}};
  for (int layer = 1; layer <= n_layers; ++layer) {
    if (layer > 30 || (1 << layer) > short_side)
      throw core::Error("crop_boxes: " + std::to_string(n_layers) + " crop layers cut a " +
                        size_text(image) + " image into crops narrower than a pixel");
    const int n = 1 << layer;
    const int overlap = static_cast<int>(overlap_ratio * short_side * (2.0 / n));
    const auto crop_len = [&](int len) {
      return static_cast<int>(std::ceil(static_cast<double>(overlap * (n - 1) + len) / n));
    };
    const int crop_w = crop_len(image.width);
    const int crop_h = crop_len(image.height);
    for (int i = 0; i < n; ++i) {
      const int x0 = (crop_w - overlap) * i;
      const int x1 = std::min(x0 + crop_w, image.width);
      for (int j = 0; j < n; ++j) {
        const int y0 = (crop_h - overlap) * j;
        const int y1 = std::min(y0 + crop_h, image.height);
        boxes.push_back({cv::Rect(x0, y0, std::max(0, x1 - x0), std::max(0, y1 - y0)), layer});
      }
    }
  }
  return boxes;
}

double stability_score(const cv::Mat& logits, double mask_threshold, double offset) {
  if (!logits.empty() && logits.channels() != 1)
    throw core::Error("stability_score: the logits must have one channel");
  cv::Mat scratch;
  return stability(logits, mask_threshold, offset, scratch);
}

cv::Vec4i mask_box_xyxy(const cv::Mat& binary) {
  if (binary.empty()) return {0, 0, 0, 0};
  if (binary.type() != CV_8UC1) throw core::Error("mask_box_xyxy: the mask must be CV_8UC1");
  const cv::Rect r = cv::boundingRect(binary);
  if (r.area() <= 0) return {0, 0, 0, 0};
  return {r.x, r.y, r.x + r.width - 1, r.y + r.height - 1};
}

double box_iou_xyxy(const cv::Vec4i& a, const cv::Vec4i& b) {
  const double area_a = static_cast<double>(a[2] - a[0]) * (a[3] - a[1]);
  const double area_b = static_cast<double>(b[2] - b[0]) * (b[3] - b[1]);
  const double w = std::max(0, std::min(a[2], b[2]) - std::max(a[0], b[0]));
  const double h = std::max(0, std::min(a[3], b[3]) - std::max(a[1], b[1]));
  const double inter = w * h;
  const double uni = area_a + area_b - inter;
  return uni > 0.0 ? inter / uni : 0.0;
}

std::vector<int> box_nms(const std::vector<cv::Vec4i>& boxes, const std::vector<double>& scores,
                         double iou_threshold) {
  if (boxes.size() != scores.size())
    throw core::Error("box_nms: " + std::to_string(boxes.size()) + " boxes but " +
                      std::to_string(scores.size()) + " scores");
  // A NaN score would break the sort's ordering; it ranks last.
  std::vector<double> key(scores);
  for (double& s : key)
    if (std::isnan(s)) s = -std::numeric_limits<double>::infinity();
  std::vector<int> order(boxes.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return key[static_cast<std::size_t>(a)] > key[static_cast<std::size_t>(b)];
  });
  std::vector<int> kept;
  for (const int i : order) {
    const cv::Vec4i& box = boxes[static_cast<std::size_t>(i)];
    const bool suppressed = std::any_of(kept.begin(), kept.end(), [&](int k) {
      return box_iou_xyxy(box, boxes[static_cast<std::size_t>(k)]) > iou_threshold;
    });
    if (!suppressed) kept.push_back(i);
  }
  return kept;
}

bool box_near_crop_edge(const cv::Vec4i& box, const cv::Rect& crop, cv::Size image) {
  // Crop and image boxes end exclusively (x0 + width) while mask boxes end inclusively; the
  // reference compares them as they are, and so do we.
  constexpr int atol = 20;
  const cv::Vec4i crop_xyxy(crop.x, crop.y, crop.x + crop.width, crop.y + crop.height);
  const cv::Vec4i image_xyxy(0, 0, image.width, image.height);
  for (int k = 0; k < 4; ++k) {
    const bool near_crop = std::abs(box[k] - crop_xyxy[k]) <= atol;
    const bool near_image = std::abs(box[k] - image_xyxy[k]) <= atol;
    if (near_crop && !near_image) return true;
  }
  return false;
}

bool remove_small_regions(cv::Mat& binary, int area_threshold, bool holes) {
  if (binary.empty()) return false;
  if (binary.type() != CV_8UC1) throw core::Error("remove_small_regions: the mask must be CV_8UC1");
  cv::Mat working;
  cv::compare(binary, 0, working, holes ? cv::CMP_EQ : cv::CMP_NE);
  cv::Mat labels;
  cv::Mat region_stats;
  cv::Mat centroids;
  const int n =
      cv::connectedComponentsWithStats(working, labels, region_stats, centroids, 8, CV_32S);
  std::vector<bool> small(static_cast<std::size_t>(n), false);
  bool any_small = false;
  for (int l = 1; l < n; ++l) {
    if (region_stats.at<int>(l, cv::CC_STAT_AREA) < area_threshold) {
      small[static_cast<std::size_t>(l)] = true;
      any_small = true;
    }
  }
  if (!any_small) return false;
  // inside[l]: whether pixels of component l end up in the mask. In holes mode component 0 (the
  // background of the inverted mask) is the mask itself, and every small component of the
  // inverse is filled, one touching the image border too, as in the reference.
  std::vector<std::uint8_t> inside(static_cast<std::size_t>(n), 0);
  if (holes) {
    inside[0] = 255;
    for (int l = 1; l < n; ++l)
      if (small[static_cast<std::size_t>(l)]) inside[static_cast<std::size_t>(l)] = 255;
  } else {
    bool any_kept = false;
    for (int l = 1; l < n; ++l) {
      if (!small[static_cast<std::size_t>(l)]) {
        inside[static_cast<std::size_t>(l)] = 255;
        any_kept = true;
      }
    }
    if (!any_kept) {
      int largest = 1;
      for (int l = 2; l < n; ++l)
        if (region_stats.at<int>(l, cv::CC_STAT_AREA) >
            region_stats.at<int>(largest, cv::CC_STAT_AREA))
          largest = l;
      inside[static_cast<std::size_t>(largest)] = 255;
    }
  }
  for (int y = 0; y < binary.rows; ++y) {
    const int* label = labels.ptr<int>(y);
    std::uint8_t* out = binary.ptr<std::uint8_t>(y);
    for (int x = 0; x < binary.cols; ++x) out[x] = inside[static_cast<std::size_t>(label[x])];
  }
  // Reported as changed even when every island is small and the only one is kept as it was:
  // the reference does the same, and the small-region NMS then treats the mask as changed.
  return true;
}

std::vector<Mask> generate_masks(const PromptableModel& model, const cv::Mat& bgr,
                                 const AmgConfig& config, AmgStats* stats) {
  core::validate(config, "amg");
  check_image(bgr);
  AmgStats st;
  const std::vector<CropBox> crops =
      crop_boxes(bgr.size(), config.crop_n_layers, config.crop_overlap_ratio);
  std::vector<std::vector<core::Vec2>> grids;
  for (int layer = 0; layer <= config.crop_n_layers; ++layer)
    grids.push_back(point_grid(static_cast<int>(
        config.points_per_side / std::pow(config.crop_n_points_downscale_factor, layer))));

  std::vector<Candidate> candidates;
  for (const CropBox& crop : crops)
    process_crop(model, bgr, crop.box, grids[static_cast<std::size_t>(crop.layer)], config,
                 candidates, st);
  if (crops.size() > 1) {
    // Across crops the mask of the smaller crop wins: it was decoded at a finer resolution.
    std::vector<cv::Vec4i> boxes;
    std::vector<double> scores;
    for (const Candidate& c : candidates) {
      boxes.push_back(c.box);
      scores.push_back(1.0 / (static_cast<double>(c.crop.width) * c.crop.height));
    }
    candidates = keep_only(candidates, box_nms(boxes, scores, config.crop_nms_thresh));
  }
  st.after_nms = static_cast<int>(candidates.size());
  std::vector<Mask> masks = finish(candidates, bgr.size(), config);
  st.masks = static_cast<int>(masks.size());
  if (stats) *stats = st;
  return masks;
}

std::vector<Mask> masks_from_prompts(const PromptableModel& model, const cv::Mat& bgr,
                                     const std::vector<Prompt>& prompts, const AmgConfig& config,
                                     AmgStats* stats) {
  core::validate(config, "amg");
  check_image(bgr);
  for (std::size_t i = 0; i < prompts.size(); ++i) {
    const Prompt& p = prompts[i];
    if (p.points.size() != p.labels.size() || (p.points.empty() && !p.box))
      throw core::Error("amg: prompt " + std::to_string(i) +
                        " needs one label per point and at least one point or a box");
  }
  AmgStats st;
  std::vector<Mask> masks;
  if (!prompts.empty()) {
    const cv::Rect whole(0, 0, bgr.cols, bgr.rows);
    const auto embedding = encode(model, bgr, st);
    std::vector<Candidate> candidates;
    cv::Mat scratch;
    const auto batch = std::min(static_cast<std::size_t>(config.points_per_batch),
                                std::max<std::size_t>(1, model.max_prompts_per_decode(bgr.size())));
    // A box leaves the model no ambiguity to resolve, so it gets the single best mask.
    for (const bool multimask : {true, false}) {
      std::vector<std::size_t> kind;
      for (std::size_t i = 0; i < prompts.size(); ++i)
        if (prompts[i].box.has_value() != multimask) kind.push_back(i);
      for (std::size_t start = 0; start < kind.size(); start += batch) {
        const std::size_t end = std::min(kind.size(), start + batch);
        const std::vector<std::size_t> ids(kind.begin() + static_cast<std::ptrdiff_t>(start),
                                           kind.begin() + static_cast<std::ptrdiff_t>(end));
        std::vector<Prompt> chunk;
        chunk.reserve(ids.size());
        for (const std::size_t i : ids) chunk.push_back(prompts[i]);
        const std::vector<PromptMasks> answers = model.decode(*embedding, chunk, multimask);
        st.decodes += static_cast<int>(chunk.size());
        filter_answers(answers, ids, whole, bgr.size(), config, candidates, st, scratch);
      }
    }
    // Decoding by kind reorders the prompts; back in prompt order, NMS breaks ties as it would
    // had they been decoded in one pass.
    std::stable_sort(candidates.begin(), candidates.end(),
                     [](const Candidate& a, const Candidate& b) { return a.prompt < b.prompt; });
    candidates = nms_by_iou(candidates, config.box_nms_thresh);
    st.after_nms = static_cast<int>(candidates.size());
    masks = finish(candidates, bgr.size(), config);
  }
  st.masks = static_cast<int>(masks.size());
  if (stats) *stats = st;
  return masks;
}

}  // namespace ctxmap::perception
