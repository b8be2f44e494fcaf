#include "ctxmap/eval/trajectory_metrics.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <set>
#include <string_view>

#include "ctxmap/core/error.hpp"
#include "ctxmap/io/atomic_write.hpp"
#include "ctxmap/io/csv.hpp"
#include "ctxmap/io/text_fields.hpp"

namespace ctxmap::eval {

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

struct MeanStd {
  double mean = 0.0, std = 0.0;
};

// Population standard deviation, as the published Intel/ACES numbers are computed over all
// relations rather than estimated for a larger population.
MeanStd mean_std(const std::vector<double>& v) {
  MeanStd r;
  if (v.empty()) return r;
  for (double x : v) r.mean += x;
  r.mean /= static_cast<double>(v.size());
  double ss = 0.0;
  for (double x : v) ss += (x - r.mean) * (x - r.mean);
  r.std = std::sqrt(ss / static_cast<double>(v.size()));
  return r;
}

double rms(const std::vector<double>& v) {
  if (v.empty()) return 0.0;
  double ss = 0.0;
  for (double x : v) ss += x * x;
  return std::sqrt(ss / static_cast<double>(v.size()));
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + mid, v.end());
  if (v.size() % 2 == 1) return v[mid];
  const double upper = v[mid];
  return 0.5 * (upper + *std::max_element(v.begin(), v.begin() + mid));
}

std::optional<std::int64_t> seconds_to_ns(double t_s) {
  // Beyond ~292 years the nanosecond stamp overflows; such a time can only be corrupt input.
  if (!std::isfinite(t_s) || std::abs(t_s) > 9.2e9) return std::nullopt;
  return std::llround(t_s * 1e9);
}

}  // namespace

std::vector<Relation> read_relations(const std::filesystem::path& path, double time_offset) {
  static const char* const names[] = {"t1", "t2", "dx", "dy", "dz", "roll", "pitch", "yaw"};
  const std::string file = path.string();
  const std::string text = io::read_file(path);
  std::vector<Relation> out;
  io::for_each_token_line(text, [&](int line_no, const std::vector<std::string_view>& tokens) {
    if (tokens.size() != 8)
      throw core::Error(
          fmt::format("expected 8 fields 't1 t2 dx dy dz roll pitch yaw', found {}", tokens.size()),
          {file, line_no, ""});
    double v[8];
    for (int k = 0; k < 8; ++k) {
      const auto d = io::parse_double(tokens[k]);
      if (!d || !std::isfinite(*d))
        throw core::Error("expected a finite number, got " + io::quoted_token(tokens[k]),
                          {file, line_no, names[k]});
      v[k] = *d;
    }
    out.push_back({v[0] - time_offset, v[1] - time_offset, {v[2], v[3], v[7]}});
  });
  return out;
}

TimedTrajectory::TimedTrajectory(core::Trajectory trajectory) {
  for (std::size_t i = 1; i < trajectory.size(); ++i)
    if (trajectory[i].stamp_ns < trajectory[i - 1].stamp_ns) ++reordered_;
  std::stable_sort(trajectory.begin(), trajectory.end(),
                   [](const auto& a, const auto& b) { return a.stamp_ns < b.stamp_ns; });
  poses_.reserve(trajectory.size());
  for (const auto& p : trajectory) {
    if (!poses_.empty() && poses_.back().stamp_ns == p.stamp_ns) {
      // Interpolation needs strictly increasing stamps. A repeated identical pose is a harmless
      // logging artefact; two different poses at one instant cannot both be right, and keeping
      // the first in file order at least makes the choice reproducible.
      if (poses_.back().pose == p.pose)
        ++duplicates_;
      else
        ++conflicts_;
      continue;
    }
    poses_.push_back(p);
  }
}

std::optional<core::Pose2> TimedTrajectory::at_ns(std::int64_t stamp_ns) const {
  if (poses_.empty() || stamp_ns < poses_.front().stamp_ns || stamp_ns > poses_.back().stamp_ns)
    return std::nullopt;
  auto b = std::upper_bound(poses_.begin(), poses_.end(), stamp_ns,
                            [](std::int64_t t, const auto& p) { return t < p.stamp_ns; });
  if (b == poses_.end()) return poses_.back().pose;  // exactly the last stamp
  const auto a = b - 1;
  const double f =
      static_cast<double>(stamp_ns - a->stamp_ns) / static_cast<double>(b->stamp_ns - a->stamp_ns);
  return core::interpolate(a->pose, b->pose, f);
}

std::optional<core::Pose2> TimedTrajectory::at(double t_s) const {
  const auto ns = seconds_to_ns(t_s);
  if (!ns) return std::nullopt;
  return at_ns(*ns);
}

RelationMetrics evaluate_relations(const TimedTrajectory& estimate,
                                   const std::vector<Relation>& relations) {
  RelationMetrics m;
  std::vector<double> trans, rot, trans2, rot2;
  for (const auto& r : relations) {
    const auto p1 = estimate.at(r.t1);
    const auto p2 = estimate.at(r.t2);
    if (!p1 || !p2) {
      ++m.skipped;
      continue;
    }
    const core::Pose2 e = core::relative(r.delta, core::relative(*p1, *p2));
    const double t = std::hypot(e.x, e.y);
    const double a = std::abs(core::normalize_angle(e.theta));
    trans.push_back(t);
    rot.push_back(a);
    trans2.push_back(t * t);
    rot2.push_back(a * a);
  }
  m.used = trans.size();
  const auto t = mean_std(trans), r = mean_std(rot), t2 = mean_std(trans2), r2 = mean_std(rot2);
  m.trans_mean = t.mean;
  m.trans_std = t.std;
  m.rot_mean = r.mean;
  m.rot_std = r.std;
  m.trans2_mean = t2.mean;
  m.trans2_std = t2.std;
  m.rot2_mean = r2.mean;
  m.rot2_std = r2.std;
  return m;
}

MatchedPoses match_poses(const core::Trajectory& estimate, const core::Trajectory& reference,
                         Matching matching) {
  if (matching == Matching::kAuto) {
    std::set<int> ei, ri;
    for (const auto& p : estimate) ei.insert(p.index);
    for (const auto& p : reference) ri.insert(p.index);
    const bool unique = ei.size() == estimate.size() && ri.size() == reference.size();
    matching = unique && ei == ri ? Matching::kIndex : Matching::kTime;
  }
  MatchedPoses m;
  if (matching == Matching::kIndex) {
    m.matched_by = "index";
    std::map<int, core::Pose2> by_index;
    for (const auto& p : estimate) by_index.emplace(p.index, p.pose);  // first one wins
    for (const auto& r : reference) {
      const auto it = by_index.find(r.index);
      if (it == by_index.end()) {
        ++m.unmatched;
        continue;
      }
      m.estimate.push_back(it->second);
      m.reference.push_back(r.pose);
    }
  } else {
    m.matched_by = "time";
    const TimedTrajectory timed(estimate);
    for (const auto& r : reference) {
      const auto e = timed.at_ns(r.stamp_ns);
      if (!e) {
        ++m.unmatched;
        continue;
      }
      m.estimate.push_back(*e);
      m.reference.push_back(r.pose);
    }
  }
  return m;
}

core::Pose2 align_rigid_2d(const std::vector<core::Vec2>& estimate,
                           const std::vector<core::Vec2>& reference) {
  if (estimate.size() != reference.size() || estimate.empty())
    throw core::Error("rigid alignment needs the same, non-zero number of points on both sides");
  core::Vec2 ce = core::Vec2::Zero(), cr = core::Vec2::Zero();
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    ce += estimate[i];
    cr += reference[i];
  }
  ce /= static_cast<double>(estimate.size());
  cr /= static_cast<double>(reference.size());
  // In 2D the SVD of the cross-covariance reduces to one angle: the rotation that maximises
  // sum r_i . R e_i is atan2 of the summed cross and dot products of the centred points.
  double dot = 0.0, cross = 0.0;
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    const core::Vec2 e = estimate[i] - ce, r = reference[i] - cr;
    dot += e.x() * r.x() + e.y() * r.y();
    cross += e.x() * r.y() - e.y() * r.x();
  }
  const double theta = std::atan2(cross, dot);
  const double c = std::cos(theta), s = std::sin(theta);
  const core::Vec2 t = cr - core::Vec2(c * ce.x() - s * ce.y(), s * ce.x() + c * ce.y());
  return {t.x(), t.y(), theta};
}

AteMetrics evaluate_ate(const MatchedPoses& matched) {
  if (matched.estimate.empty()) throw core::Error("ATE: no estimate pose matches the reference");
  AteMetrics a;
  a.matched = matched.estimate.size();
  a.unmatched = matched.unmatched;
  a.matched_by = matched.matched_by;
  std::vector<core::Vec2> e, r;
  for (std::size_t i = 0; i < a.matched; ++i) {
    e.push_back(matched.estimate[i].translation());
    r.push_back(matched.reference[i].translation());
  }
  a.alignment = align_rigid_2d(e, r);
  std::vector<double> err, heading;
  for (std::size_t i = 0; i < a.matched; ++i) {
    const core::Pose2 aligned = a.alignment * matched.estimate[i];
    err.push_back((aligned.translation() - r[i]).norm());
    heading.push_back(core::normalize_angle(aligned.theta - matched.reference[i].theta));
  }
  a.rmse = rms(err);
  a.mean = mean_std(err).mean;
  a.median = median(err);
  a.max = *std::max_element(err.begin(), err.end());
  a.heading_rmse = rms(heading);
  return a;
}

RpeMetrics evaluate_rpe(const MatchedPoses& matched, const RpeOptions& options) {
  RpeMetrics m;
  const auto& ref = matched.reference;
  const auto& est = matched.estimate;
  std::vector<double> trans, rot;
  auto add = [&](std::size_t i, std::size_t j) {
    const core::Pose2 e =
        core::relative(core::relative(ref[i], ref[j]), core::relative(est[i], est[j]));
    trans.push_back(std::hypot(e.x, e.y));
    rot.push_back(core::normalize_angle(e.theta));
  };
  if (options.delta_frames > 0) {
    m.delta = fmt::format("{} frames", options.delta_frames);
    const auto step = static_cast<std::size_t>(options.delta_frames);
    for (std::size_t i = 0; i + step < ref.size(); ++i) add(i, i + step);
  } else {
    if (!(options.delta_m > 0.0)) throw core::Error("RPE: delta must be positive");
    m.delta = fmt::format("{} m", options.delta_m);
    std::vector<double> path(ref.size(), 0.0);
    for (std::size_t k = 1; k < ref.size(); ++k)
      path[k] = path[k - 1] + (ref[k].translation() - ref[k - 1].translation()).norm();
    std::size_t j = 0;
    for (std::size_t i = 0; i < ref.size(); ++i) {
      j = std::max(j, i + 1);
      while (j < ref.size() && path[j] - path[i] < options.delta_m) ++j;
      if (j >= ref.size()) break;
      add(i, j);
    }
  }
  m.pairs = trans.size();
  m.trans_rmse = rms(trans);
  m.rot_rmse = rms(rot);
  return m;
}

TrajectoryEvaluation evaluate_trajectory(const core::Trajectory& estimate,
                                         const std::optional<core::Trajectory>& reference,
                                         const std::optional<std::vector<Relation>>& relations,
                                         const EvaluationOptions& options) {
  TrajectoryEvaluation ev;
  const TimedTrajectory timed(estimate);
  if (timed.reordered() > 0)
    ev.notes.push_back(
        fmt::format("estimate: {} poses had a stamp before the previous one; sorted "
                    "by time for interpolation",
                    timed.reordered()));
  if (timed.duplicates_dropped() > 0)
    ev.notes.push_back(
        fmt::format("estimate: dropped {} exact duplicate poses", timed.duplicates_dropped()));
  if (timed.conflicts_dropped() > 0)
    ev.notes.push_back(
        fmt::format("estimate: dropped {} poses sharing a stamp with a different "
                    "pose (kept the first)",
                    timed.conflicts_dropped()));
  if (relations) {
    ev.relations = evaluate_relations(timed, *relations);
    if (ev.relations->used == 0)
      throw core::Error(
          fmt::format("relations: none of the {} relations falls inside the "
                      "estimate's time span (wrong --time-offset?)",
                      relations->size()));
  }
  if (reference) {
    const MatchedPoses matched = match_poses(estimate, *reference, options.matching);
    ev.ate = evaluate_ate(matched);
    ev.rpe = evaluate_rpe(matched, options.rpe);
  }
  return ev;
}

std::string to_text(const TrajectoryEvaluation& ev) {
  std::string out;
  if (const auto& r = ev.relations) {
    out += fmt::format("relations: {} used, {} skipped (outside the estimate's time span)\n",
                       r->used, r->skipped);
    out += fmt::format(
        "  translation: mean {:.4f} m, std {:.4f} m; squared: mean {:.5f} m^2, "
        "std {:.5f} m^2\n",
        r->trans_mean, r->trans_std, r->trans2_mean, r->trans2_std);
    out += fmt::format(
        "  rotation:    mean {:.3f} deg, std {:.3f} deg; squared: mean {:.3f} "
        "deg^2, std {:.3f} deg^2\n",
        r->rot_mean * kDeg, r->rot_std * kDeg, r->rot2_mean * kDeg * kDeg,
        r->rot2_std * kDeg * kDeg);
  }
  if (const auto& a = ev.ate) {
    out += fmt::format("ATE: {} poses matched by {} ({} unmatched)\n", a->matched, a->matched_by,
                       a->unmatched);
    out += fmt::format("  position: rmse {:.4f} m, mean {:.4f} m, median {:.4f} m, max {:.4f} m\n",
                       a->rmse, a->mean, a->median, a->max);
    out += fmt::format("  heading:  rmse {:.3f} deg\n", a->heading_rmse * kDeg);
    out += fmt::format("  alignment: x {:.4f} m, y {:.4f} m, theta {:.3f} deg\n", a->alignment.x,
                       a->alignment.y, a->alignment.theta * kDeg);
  }
  if (const auto& p = ev.rpe) {
    out += fmt::format(
        "RPE over {}: {} pairs, translation rmse {:.4f} m, rotation rmse {:.3f} "
        "deg\n",
        p->delta, p->pairs, p->trans_rmse, p->rot_rmse * kDeg);
  }
  for (const auto& n : ev.notes) out += "note: " + n + "\n";
  return out;
}

std::string to_json(const TrajectoryEvaluation& ev) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  if (const auto& r = ev.relations) {
    j["relations"] = {{"used", r->used},
                      {"skipped", r->skipped},
                      {"trans_mean_m", r->trans_mean},
                      {"trans_std_m", r->trans_std},
                      {"trans2_mean_m2", r->trans2_mean},
                      {"trans2_std_m2", r->trans2_std},
                      {"rot_mean_rad", r->rot_mean},
                      {"rot_std_rad", r->rot_std},
                      {"rot2_mean_rad2", r->rot2_mean},
                      {"rot2_std_rad2", r->rot2_std},
                      {"rot_mean_deg", r->rot_mean * kDeg},
                      {"rot_std_deg", r->rot_std * kDeg}};
  }
  if (const auto& a = ev.ate) {
    j["ate"] = {{"matched", a->matched},
                {"unmatched", a->unmatched},
                {"matched_by", a->matched_by},
                {"rmse_m", a->rmse},
                {"mean_m", a->mean},
                {"median_m", a->median},
                {"max_m", a->max},
                {"heading_rmse_rad", a->heading_rmse},
                {"heading_rmse_deg", a->heading_rmse * kDeg},
                {"alignment",
                 {{"x", a->alignment.x}, {"y", a->alignment.y}, {"theta", a->alignment.theta}}}};
  }
  if (const auto& p = ev.rpe) {
    j["rpe"] = {{"delta", p->delta},
                {"pairs", p->pairs},
                {"trans_rmse_m", p->trans_rmse},
                {"rot_rmse_rad", p->rot_rmse},
                {"rot_rmse_deg", p->rot_rmse * kDeg}};
  }
  j["notes"] = ev.notes;
  return j.dump(2) + "\n";
}

}  // namespace ctxmap::eval
