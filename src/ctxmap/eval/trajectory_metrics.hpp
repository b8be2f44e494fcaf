#pragma once
// Accuracy of an estimated planar trajectory: the relation metric of Kuemmerle et al. 2009 ("On
// measuring the accuracy of SLAM algorithms"), absolute trajectory error (ATE) after a rigid
// alignment, and relative pose error (RPE). Formulas and conventions:
// docs/trajectory-evaluation.md.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "ctxmap/core/geometry.hpp"
#include "ctxmap/core/trajectory.hpp"

namespace ctxmap::eval {

// One ground-truth relation: the motion from the pose at t1 to the pose at t2, in the frame of
// the pose at t1 (seconds, on the trajectory's clock).
struct Relation {
  double t1 = 0.0, t2 = 0.0;
  core::Pose2 delta;
};

// Reads `t1 t2 dx dy dz roll pitch yaw` lines ('#' comments and blank lines allowed); time_offset
// is subtracted from t1 and t2. dz, roll and pitch are ignored. Errors name file, line and field.
std::vector<Relation> read_relations(const std::filesystem::path& path, double time_offset = 0.0);

// A trajectory prepared for lookup by time: sorted by stamp (stable), exact duplicates (same
// stamp and pose) dropped, and of several different poses at one stamp only the first in file
// order kept, because interpolation needs strictly increasing stamps.
class TimedTrajectory {
 public:
  explicit TimedTrajectory(core::Trajectory trajectory);

  // Linear in x, y and shortest-arc in theta between the two poses bracketing t; empty outside
  // [first stamp, last stamp] (or when fewer than one pose remains).
  std::optional<core::Pose2> at_ns(std::int64_t stamp_ns) const;
  std::optional<core::Pose2> at(double t_s) const;

  const core::Trajectory& poses() const { return poses_; }
  std::size_t reordered() const { return reordered_; }  // input poses whose stamp went back
  std::size_t duplicates_dropped() const { return duplicates_; }
  std::size_t conflicts_dropped() const { return conflicts_; }  // same stamp, different pose

 private:
  core::Trajectory poses_;
  std::size_t reordered_ = 0;
  std::size_t duplicates_ = 0;
  std::size_t conflicts_ = 0;
};

struct RelationMetrics {
  std::size_t used = 0;
  std::size_t skipped = 0;  // t1 or t2 outside the estimate's time span
  // Absolute translational [m] and rotational [rad] error, and their squares; population std.
  double trans_mean = 0.0, trans_std = 0.0;
  double rot_mean = 0.0, rot_std = 0.0;
  double trans2_mean = 0.0, trans2_std = 0.0;
  double rot2_mean = 0.0, rot2_std = 0.0;
};

// For each relation: error = relative(delta, relative(pose(t1), pose(t2))); translational error
// is the norm of its translation, rotational the magnitude of its normalised angle.
RelationMetrics evaluate_relations(const TimedTrajectory& estimate,
                                   const std::vector<Relation>& relations);

enum class Matching { kAuto, kIndex, kTime };

// Estimate and reference poses paired for ATE/RPE, in reference order.
struct MatchedPoses {
  std::vector<core::Pose2> estimate;
  std::vector<core::Pose2> reference;
  std::string matched_by;     // "index" or "time"
  std::size_t unmatched = 0;  // reference poses with no estimate (missing index, outside span)
};

// kAuto pairs by index when both trajectories hold the same set of unique indices, else by time
// (the estimate interpolated at each reference stamp). kIndex pairs every reference index that
// the estimate also has.
MatchedPoses match_poses(const core::Trajectory& estimate, const core::Trajectory& reference,
                         Matching matching = Matching::kAuto);

// The rigid motion T (rotation + translation, no scale) minimising sum |T * e_i - r_i|^2 over the
// positions: closed-form least squares (Horn/Umeyama in 2D).
core::Pose2 align_rigid_2d(const std::vector<core::Vec2>& estimate,
                           const std::vector<core::Vec2>& reference);

struct AteMetrics {
  std::size_t matched = 0;
  std::size_t unmatched = 0;
  std::string matched_by;
  core::Pose2 alignment;  // applied to the estimate: aligned = alignment * estimate
  double rmse = 0.0, mean = 0.0, median = 0.0, max = 0.0;  // position error [m]
  double heading_rmse = 0.0;                               // [rad]
};

AteMetrics evaluate_ate(const MatchedPoses& matched);

struct RpeOptions {
  // Pairs (i, j) with j the first pose after i whose travelled reference path from i reaches
  // delta_m; when delta_frames > 0, j = i + delta_frames instead.
  double delta_m = 1.0;
  int delta_frames = 0;
};

struct RpeMetrics {
  std::size_t pairs = 0;
  std::string delta;        // "1 m" or "5 frames"
  double trans_rmse = 0.0;  // [m]
  double rot_rmse = 0.0;    // [rad]
};

// Error of pair (i, j) = relative(relative(ref_i, ref_j), relative(est_i, est_j)).
RpeMetrics evaluate_rpe(const MatchedPoses& matched, const RpeOptions& options = {});

struct TrajectoryEvaluation {
  std::optional<RelationMetrics> relations;
  std::optional<AteMetrics> ate;
  std::optional<RpeMetrics> rpe;
  std::vector<std::string> notes;  // e.g. how many poses were reordered or dropped
};

struct EvaluationOptions {
  Matching matching = Matching::kAuto;
  RpeOptions rpe;
};

// Everything that the inputs allow: relation metrics when relations are given, ATE and RPE when a
// reference is given; notes record time reordering and dropped duplicates of the estimate.
// Throws core::Error when nothing can be scored (no relation inside the estimate's span, no
// matched pose).
TrajectoryEvaluation evaluate_trajectory(const core::Trajectory& estimate,
                                         const std::optional<core::Trajectory>& reference,
                                         const std::optional<std::vector<Relation>>& relations,
                                         const EvaluationOptions& options = {});

// A few lines for a terminal (angles in degrees), and the same numbers as a JSON document (SI
// units, radians, plus degrees where a person reads them).
std::string to_text(const TrajectoryEvaluation& evaluation);
std::string to_json(const TrajectoryEvaluation& evaluation);

}  // namespace ctxmap::eval
