#include "ctxmap/eval/semantic_metrics.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <map>
#include <set>
#include <unordered_map>
#include <utility>

#include "ctxmap/core/error.hpp"

namespace ctxmap::eval {

std::string normalize_class(std::string_view name) {
  return core::normalize_class(name);
}

namespace {

constexpr core::Movability kMovabilityClasses[] = {
    core::Movability::kImmovable, core::Movability::kMovable, core::Movability::kMobile};

bool names_nothing(const std::string& normalized) {
  return normalized.empty() || normalized == fusion::kUnlabeled || normalized == "unknown";
}

// The ground-truth classes present and how predicted names map onto them.
class ClassTable {
 public:
  ClassTable(const std::vector<GtPointLabel>& truth, const std::vector<io::GtObject>& objects) {
    std::set<std::string> present;
    for (const auto& t : truth)
      if (!t.void_point) present.insert(normalize_class(t.class_name));
    names_.assign(present.begin(), present.end());
    accepted_.resize(names_.size());
    for (std::size_t c = 0; c < names_.size(); ++c) accepted_[c].insert(names_[c]);
    for (const auto& o : objects) {
      const int c = index_of(normalize_class(o.class_name));
      if (c < 0) continue;
      for (const auto& a : o.aliases)
        accepted_[static_cast<std::size_t>(c)].insert(normalize_class(a));
    }
  }

  const std::vector<std::string>& names() const { return names_; }
  int index_of(const std::string& normalized) const {
    const auto it = std::lower_bound(names_.begin(), names_.end(), normalized);
    return it != names_.end() && *it == normalized ? static_cast<int>(it - names_.begin()) : -1;
  }
  bool matches(const std::string& predicted, int c) const {
    return !names_nothing(predicted) && accepted_[static_cast<std::size_t>(c)].contains(predicted);
  }
  // The one class a (wrong) predicted name is charged to; -1 for none.
  int resolve(const std::string& predicted) const {
    if (names_nothing(predicted)) return -1;
    if (const int c = index_of(predicted); c >= 0) return c;
    for (std::size_t c = 0; c < names_.size(); ++c)
      if (accepted_[c].contains(predicted)) return static_cast<int>(c);
    return -1;
  }

 private:
  std::vector<std::string> names_;               // sorted
  std::vector<std::set<std::string>> accepted_;  // name and aliases, per class
};

struct PredSegment {
  long points = 0;                    // all of them, void included
  long valid = 0;                     // on valid truth
  std::map<std::string, long> names;  // normalised class name -> points
  bool matched = false;
};

double mean(const std::vector<double>& v) {
  if (v.empty()) return 0.0;
  double s = 0.0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

struct GtSegment {
  int cls = -1;
  long points = 0;
};

// What one pass over the points gathers besides the per-class point counts.
struct PointTally {
  std::set<std::string> absent;
  long mov_points[4] = {0, 0, 0, 0}, mov_right[4] = {0, 0, 0, 0};
  std::map<int, GtSegment> gt_segments;
  std::map<int, PredSegment> pred_segments;
  std::map<std::pair<int, int>, long> overlap;  // (predicted, ground-truth instance) -> points
};

// The point pass: per-class TP/FN/FP into m.classes, valid and void counts, and the tally.
PointTally tally_points(const std::vector<fusion::SemanticPoint>& predicted,
                        const std::vector<GtPointLabel>& truth, const ClassTable& table,
                        SemanticMetrics& m) {
  // Fusion writes few distinct names, so normalise each once.
  std::unordered_map<std::string, std::string> normalized_cache;
  auto normalized = [&](const std::string& raw) -> const std::string& {
    auto it = normalized_cache.find(raw);
    if (it == normalized_cache.end())
      it = normalized_cache.emplace(raw, normalize_class(raw)).first;
    return it->second;
  };
  PointTally t;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const auto& p = predicted[i];
    const auto& g = truth[i];
    const std::string& name = normalized(p.class_name);
    if (table.resolve(name) < 0 && !names_nothing(name)) t.absent.insert(name);
    PredSegment* seg = nullptr;
    if (p.instance > 0) {
      seg = &t.pred_segments[p.instance];
      ++seg->points;
      ++seg->names[name];
    }
    if (g.void_point) {
      ++m.void_points;
      continue;
    }
    ++m.valid_points;
    const int c = table.index_of(normalize_class(g.class_name));
    ClassRow& row = m.classes[static_cast<std::size_t>(c)];
    ++row.gt_points;
    if (table.matches(name, c)) {
      ++row.tp;
    } else {
      ++row.fn;
      if (const int other = table.resolve(name); other >= 0)
        ++m.classes[static_cast<std::size_t>(other)].fp;
    }
    const auto mv = static_cast<int>(g.movability);
    if (mv >= 1 && mv <= 3) {
      ++t.mov_points[mv];
      if (p.movability == g.movability) ++t.mov_right[mv];
    }
    GtSegment& gs = t.gt_segments[g.instance];
    gs.cls = c;
    ++gs.points;
    if (seg) {
      ++seg->valid;
      ++t.overlap[{p.instance, g.instance}];
    }
  }
  return t;
}

// Per class: the matched segments' IoU sum and the segment TP, FP, FN counts.
struct SegmentCounts {
  std::vector<double> iou_sum;
  std::vector<long> tp, fp, fn;
};

// PQ's matching. Also counts m.void_segments_ignored and each class's gt_segments.
SegmentCounts match_segments(PointTally& t, const ClassTable& table, SemanticMetrics& m) {
  // A predicted segment's class is the name most of its points carry (ties: first in name order).
  std::map<int, std::string> pred_class;
  for (const auto& [id, seg] : t.pred_segments) {
    const auto best =
        std::max_element(seg.names.begin(), seg.names.end(),
                         [](const auto& a, const auto& b) { return a.second < b.second; });
    pred_class[id] = best->first;
  }
  const std::size_t n_classes = m.classes.size();
  SegmentCounts s{std::vector<double>(n_classes, 0.0), std::vector<long>(n_classes, 0),
                  std::vector<long>(n_classes, 0), std::vector<long>(n_classes, 0)};
  std::set<int> gt_matched;
  for (const auto& [key, inter] : t.overlap) {
    const auto& [pid, gid] = key;
    PredSegment& p = t.pred_segments[pid];
    const GtSegment& g = t.gt_segments[gid];
    const long uni = p.valid + g.points - inter;
    // Integers keep "exactly 0.5 is no match" exact.
    if (2 * inter <= uni || !table.matches(pred_class[pid], g.cls)) continue;
    p.matched = true;
    gt_matched.insert(gid);
    const auto c = static_cast<std::size_t>(g.cls);
    s.iou_sum[c] += static_cast<double>(inter) / static_cast<double>(uni);
    ++s.tp[c];
  }
  for (const auto& [pid, p] : t.pred_segments) {
    if (p.matched) continue;
    if (2 * (p.points - p.valid) > p.points) {
      ++m.void_segments_ignored;
      continue;
    }
    if (const int c = table.resolve(pred_class[pid]); c >= 0) ++s.fp[static_cast<std::size_t>(c)];
  }
  for (const auto& [gid, g] : t.gt_segments) {
    ++m.classes[static_cast<std::size_t>(g.cls)].gt_segments;
    if (!gt_matched.contains(gid)) ++s.fn[static_cast<std::size_t>(g.cls)];
  }
  return s;
}

// Each class's IoU, PQ, SQ, RQ, and their means.
void class_scores(const SegmentCounts& s, SemanticMetrics& m) {
  std::vector<double> ious, pqs, sqs, rqs;
  for (std::size_t c = 0; c < m.classes.size(); ++c) {
    ClassRow& row = m.classes[c];
    const long denom_points = row.tp + row.fp + row.fn;
    row.iou =
        denom_points > 0 ? static_cast<double>(row.tp) / static_cast<double>(denom_points) : 0.0;
    row.matched = static_cast<int>(s.tp[c]);
    row.pred_segments = static_cast<int>(s.tp[c] + s.fp[c]);
    const double denom =
        static_cast<double>(s.tp[c]) + 0.5 * static_cast<double>(s.fp[c] + s.fn[c]);
    row.pq = denom > 0.0 ? s.iou_sum[c] / denom : 0.0;
    row.rq = denom > 0.0 ? static_cast<double>(s.tp[c]) / denom : 0.0;
    row.sq = s.tp[c] > 0 ? s.iou_sum[c] / static_cast<double>(s.tp[c]) : 0.0;
    ious.push_back(row.iou);
    pqs.push_back(row.pq);
    sqs.push_back(row.sq);
    rqs.push_back(row.rq);
  }
  m.miou = mean(ious);
  m.pq = mean(pqs);
  m.sq = mean(sqs);
  m.rq = mean(rqs);
}

void movability_scores(const PointTally& t, SemanticMetrics& m) {
  std::vector<double> accs;
  for (const auto mv : kMovabilityClasses) {
    const auto k = static_cast<int>(mv);
    if (t.mov_points[k] == 0) continue;
    const double acc = static_cast<double>(t.mov_right[k]) / static_cast<double>(t.mov_points[k]);
    m.movability.push_back({mv, acc, t.mov_points[k]});
    accs.push_back(acc);
  }
  m.macc = mean(accs);
}

}  // namespace

SemanticMetrics evaluate_semantic_map(const std::vector<fusion::SemanticPoint>& predicted,
                                      const std::vector<GtPointLabel>& truth,
                                      const std::vector<io::GtObject>& objects) {
  if (predicted.size() != truth.size())
    throw core::Error("semantic metrics: " + std::to_string(predicted.size()) +
                      " predicted points but " + std::to_string(truth.size()) +
                      " ground-truth labels");
  const ClassTable table(truth, objects);
  SemanticMetrics m;
  m.classes.resize(table.names().size());
  for (std::size_t c = 0; c < m.classes.size(); ++c) m.classes[c].name = table.names()[c];
  PointTally tally = tally_points(predicted, truth, table, m);
  class_scores(match_segments(tally, table, m), m);
  movability_scores(tally, m);
  m.predicted_classes_absent_from_gt.assign(tally.absent.begin(), tally.absent.end());
  return m;
}

std::vector<fusion::SemanticPoint> truth_as_points(
    const std::vector<fusion::SemanticPoint>& predicted, const std::vector<GtPointLabel>& truth) {
  std::vector<fusion::SemanticPoint> out(predicted.size());
  for (std::size_t i = 0; i < predicted.size(); ++i) {
    out[i].p = predicted[i].p;
    if (truth[i].void_point) continue;
    out[i].class_name = truth[i].class_name;
    out[i].instance = truth[i].instance;
    out[i].movability = truth[i].movability;
  }
  return out;
}

std::set<int> wrong_instances(const std::vector<fusion::SemanticPoint>& predicted,
                              const std::vector<GtPointLabel>& truth,
                              const std::vector<io::GtObject>& objects) {
  std::map<int, std::map<std::string, int>> classes_of;
  std::map<int, std::string> predicted_class;
  for (std::size_t i = 0; i < predicted.size(); ++i) {
    if (predicted[i].instance <= 0) continue;
    predicted_class[predicted[i].instance] = predicted[i].class_name;
    ++classes_of[predicted[i].instance][truth[i].void_point ? std::string() : truth[i].class_name];
  }
  std::map<std::string, std::vector<std::string>> aliases;
  for (const auto& o : objects) aliases[normalize_class(o.class_name)] = o.aliases;
  std::set<int> wrong;
  for (const auto& [instance, votes] : classes_of) {
    std::string majority;
    int best = 0;
    for (const auto& [c, n] : votes)
      if (n > best) majority = c, best = n;
    if (majority.empty()) continue;
    const std::string pred = normalize_class(predicted_class[instance]);
    bool ok = pred == normalize_class(majority);
    for (const auto& a : aliases[normalize_class(majority)]) ok = ok || pred == normalize_class(a);
    if (!ok) wrong.insert(instance);
  }
  return wrong;
}

nlohmann::json to_json(const SemanticMetrics& m) {
  nlohmann::json j;
  j["miou"] = m.miou;
  j["macc"] = m.macc;
  j["pq"] = m.pq;
  j["sq"] = m.sq;
  j["rq"] = m.rq;
  j["valid_points"] = m.valid_points;
  j["void_points"] = m.void_points;
  j["void_segments_ignored"] = m.void_segments_ignored;
  j["classes"] = nlohmann::json::array();
  for (const auto& c : m.classes)
    j["classes"].push_back({{"name", c.name},
                            {"iou", c.iou},
                            {"tp", c.tp},
                            {"fp", c.fp},
                            {"fn", c.fn},
                            {"pq", c.pq},
                            {"sq", c.sq},
                            {"rq", c.rq},
                            {"gt_points", c.gt_points},
                            {"gt_segments", c.gt_segments},
                            {"pred_segments", c.pred_segments},
                            {"matched", c.matched}});
  j["movability"] = nlohmann::json::array();
  for (const auto& r : m.movability)
    j["movability"].push_back({{"class", std::string(core::to_string(r.movability))},
                               {"accuracy", r.accuracy},
                               {"points", r.points}});
  j["predicted_classes_absent_from_gt"] = m.predicted_classes_absent_from_gt;
  return j;
}

std::string to_markdown(const SemanticMetrics& m) {
  auto pct = [](double v) { return fmt::format("{:.2f}", 100.0 * v); };
  std::string s;
  s += "| mIoU | mAcc | PQ | SQ | RQ |\n|---:|---:|---:|---:|---:|\n";
  s += fmt::format("| {} | {} | {} | {} | {} |\n\n", pct(m.miou), pct(m.macc), pct(m.pq), pct(m.sq),
                   pct(m.rq));
  s += fmt::format("{} valid points, {} void points (ignored).\n\n", m.valid_points, m.void_points);
  s += "| Class | IoU | TP | FP | FN | PQ | SQ | RQ | GT points | GT segments | Predicted segments "
       "| Matched |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& c : m.classes)
    s += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", c.name,
                     pct(c.iou), c.tp, c.fp, c.fn, pct(c.pq), pct(c.sq), pct(c.rq), c.gt_points,
                     c.gt_segments, c.pred_segments, c.matched);
  s += "\n| Movability | Accuracy | Points |\n|---|---:|---:|\n";
  for (const auto& r : m.movability)
    s +=
        fmt::format("| {} | {} | {} |\n", core::to_string(r.movability), pct(r.accuracy), r.points);
  if (!m.predicted_classes_absent_from_gt.empty()) {
    s += "\nPredicted classes absent from the ground truth (*):";
    for (const auto& name : m.predicted_classes_absent_from_gt) s += " " + name + "*";
    s += "\n";
  }
  return s;
}

}  // namespace ctxmap::eval
