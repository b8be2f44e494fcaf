#include "ctxmap/viz/overview.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <optional>

#include "ctxmap/viz/colors.hpp"

namespace ctxmap::viz {

using core::Vec2;

namespace {

// Laser points of every scan_stride-th frame in the world: they define the extent of the picture.
std::vector<Vec2> world_points(const io::Recording& rec, const std::vector<core::Pose2>& poses,
                               int scan_stride) {
  std::vector<Vec2> points;
  const auto& calib = rec.calibration();
  for (std::size_t f = 0; f < rec.frames().size(); f += std::max(1, scan_stride)) {
    for (std::size_t l = 0; l < calib.lasers.size(); ++l) {
      const core::Scan scan = rec.load_scan(f, l);
      const core::Iso3 world_from_laser = poses[f].to_iso3() * calib.lasers[l].extrinsics.to_iso3();
      for (const auto& p : core::scan_points_laser(calib.lasers[l], scan.ranges)) {
        const core::Vec3 w = world_from_laser * p;
        points.emplace_back(w.x(), w.y());
      }
    }
  }
  return points;
}

// World metres to plan pixels. Image rows grow downwards while y grows to the left of x: y is
// flipped so the map reads like a plan.
struct Plan {
  Vec2 lo, hi;
  double s = 1.0;
  cv::Point px(const Vec2& p) const {
    return cv::Point(static_cast<int>(std::lround((p.x() - lo.x()) * s)),
                     static_cast<int>(std::lround((hi.y() - p.y()) * s)));
  }
  cv::Point2f pxf(const Vec2& p) const {
    return cv::Point2f(static_cast<float>((p.x() - lo.x()) * s),
                       static_cast<float>((hi.y() - p.y()) * s));
  }
};

Plan plan_around(const std::vector<Vec2>& points, const std::vector<core::Pose2>& poses,
                 const std::optional<io::GroundTruth>& gt, const OverviewOptions& opt) {
  Vec2 lo(1e300, 1e300), hi(-1e300, -1e300);
  auto extend = [&](const Vec2& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  for (const auto& p : points) extend(p);
  for (const auto& p : poses) extend(p.translation());
  if (gt)
    for (const auto& o : gt->objects)
      for (const auto& p : o.footprint) extend(p);
  if (lo.x() > hi.x()) lo = hi = Vec2::Zero();
  lo -= Vec2::Constant(opt.margin_m);
  hi += Vec2::Constant(opt.margin_m);
  return {lo, hi, opt.pixels_per_metre};
}

void draw_grid(cv::Mat& img, const Plan& plan) {
  // A 1 m grid helps read distances.
  for (double x = std::ceil(plan.lo.x()); x <= plan.hi.x(); x += 1.0)
    cv::line(img, plan.px({x, plan.lo.y()}), plan.px({x, plan.hi.y()}), cv::Scalar(238, 238, 238),
             1);
  for (double y = std::ceil(plan.lo.y()); y <= plan.hi.y(); y += 1.0)
    cv::line(img, plan.px({plan.lo.x(), y}), plan.px({plan.hi.x(), y}), cv::Scalar(238, 238, 238),
             1);
}

void draw_footprints(cv::Mat& img, const Plan& plan, const io::GroundTruth& gt) {
  for (const auto& o : gt.objects) {
    std::vector<cv::Point> poly;
    for (const auto& p : o.footprint) poly.push_back(plan.px(p));
    if (poly.size() < 3) continue;
    cv::Mat layer = img.clone();
    cv::fillConvexPoly(layer, poly, movability_color(o.movability), cv::LINE_AA);
    cv::addWeighted(layer, 0.35, img, 0.65, 0, img);
    cv::polylines(img, poly, true, movability_color(o.movability), 2, cv::LINE_AA);
  }
}

void draw_route(cv::Mat& img, const Plan& plan, const io::Recording& rec,
                const std::vector<core::Pose2>& poses) {
  std::vector<cv::Point> path;
  for (const auto& p : poses) path.push_back(plan.px(p.translation()));
  cv::polylines(img, path, false, cv::Scalar(60, 160, 60), 2, cv::LINE_AA);
  for (std::size_t i = 0; i < rec.frames().size(); ++i) {
    if (rec.frames()[i].image.empty()) continue;
    const core::Pose2& p = poses[i];
    const Vec2 tip = p.apply({0.35, 0.0});
    cv::arrowedLine(img, plan.px(p.translation()), plan.px(tip), cv::Scalar(0, 110, 0), 1,
                    cv::LINE_AA, 0, 0.4);
  }
}

void draw_labels(cv::Mat& img, const Plan& plan, const io::GroundTruth& gt) {
  for (const auto& o : gt.objects) {
    const Vec2 c(o.box_center.x(), o.box_center.y());
    const std::string text = o.class_name + " #" + std::to_string(o.id);
    int base = 0;
    const double scale = 0.45;
    const cv::Size ts = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &base);
    cv::Point at = plan.px(c) + cv::Point(-ts.width / 2, ts.height / 2);
    // Carried objects share their carrier's position: shift their label below it.
    if (o.carrier_id != 0) at.y += ts.height + 6;
    at.x = std::clamp(at.x, 3, std::max(3, img.cols - ts.width - 3));
    cv::rectangle(img, at + cv::Point(-2, base), at + cv::Point(ts.width + 2, -ts.height - 2),
                  cv::Scalar(255, 255, 255), cv::FILLED);
    cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(20, 20, 20), 1,
                cv::LINE_AA);
  }
}

// The legend in a column of its own, so it never hides part of the map.
cv::Mat with_legend(const cv::Mat& img, bool truth) {
  constexpr int kLegendWidth = 180;
  cv::Mat canvas(img.rows, img.cols + kLegendWidth, CV_8UC3, cv::Scalar(255, 255, 255));
  img.copyTo(canvas(cv::Rect(0, 0, img.cols, img.rows)));
  const int x0 = img.cols + 10;
  const std::pair<const char*, core::Movability> legend[] = {
      {"immovable", core::Movability::kImmovable},
      {"movable", core::Movability::kMovable},
      {"mobile", core::Movability::kMobile}};
  int y = 24;
  for (const auto& [name, m] : legend) {
    cv::rectangle(canvas, cv::Rect(x0, y - 12, 14, 14), movability_color(m), cv::FILLED);
    cv::putText(canvas, name, cv::Point(x0 + 20, y), cv::FONT_HERSHEY_SIMPLEX, 0.5,
                cv::Scalar(20, 20, 20), 1, cv::LINE_AA);
    y += 22;
  }
  cv::circle(canvas, cv::Point(x0 + 7, y - 5), 2, cv::Scalar(40, 40, 40), cv::FILLED);
  cv::putText(canvas, "laser points", cv::Point(x0 + 20, y), cv::FONT_HERSHEY_SIMPLEX, 0.5,
              cv::Scalar(20, 20, 20), 1, cv::LINE_AA);
  y += 22;
  cv::line(canvas, cv::Point(x0, y - 5), cv::Point(x0 + 14, y - 5), cv::Scalar(60, 160, 60), 2,
           cv::LINE_AA);
  cv::putText(canvas, "route, camera", cv::Point(x0 + 20, y), cv::FONT_HERSHEY_SIMPLEX, 0.5,
              cv::Scalar(20, 20, 20), 1, cv::LINE_AA);
  y += 30;
  cv::putText(canvas, truth ? "poses: ground truth" : "poses: odometry", cv::Point(x0, y),
              cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
  cv::putText(canvas, "grid: 1 m", cv::Point(x0, y + 20), cv::FONT_HERSHEY_SIMPLEX, 0.45,
              cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
  return canvas;
}

}  // namespace

cv::Mat render_overview(const io::Recording& rec, const OverviewOptions& opt) {
  const auto& gt = rec.ground_truth();
  const bool truth = gt && !gt->poses.empty();
  std::vector<core::Pose2> poses;
  for (std::size_t i = 0; i < rec.frames().size(); ++i)
    poses.push_back(truth ? gt->poses[i] : rec.frames()[i].odom);
  const std::vector<Vec2> points = world_points(rec, poses, opt.scan_stride);
  const Plan plan = plan_around(points, poses, gt, opt);
  const int width = static_cast<int>(std::ceil((plan.hi.x() - plan.lo.x()) * plan.s));
  const int height = static_cast<int>(std::ceil((plan.hi.y() - plan.lo.y()) * plan.s));
  cv::Mat img(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  draw_grid(img, plan);
  if (gt) draw_footprints(img, plan, *gt);
  for (const auto& p : points) cv::circle(img, plan.pxf(p), 1, cv::Scalar(40, 40, 40), cv::FILLED);
  draw_route(img, plan, rec, poses);
  if (gt) draw_labels(img, plan, *gt);
  return with_legend(img, truth);
}

}  // namespace ctxmap::viz
