#pragma once
// What SLAM consumes, independent of where it came from (a ctxmap recording with any number of
// lasers, or a CARMEN log): per scan time, the odometry pose and every valid beam endpoint in the
// robot frame together with the position of the laser that measured it.
//
// A frame stores one float range per beam; where a beam starts and in which direction it points
// is the laser's BeamGeometry, shared by every frame of that laser. Endpoints are computed when
// they are read. A long recording holds tens of thousands of frames of a thousand beams at once
// (SLAM, then the map), and 4 bytes per beam instead of a 40-byte endpoint is what keeps that in
// memory (issue 14: 18,000 frames took 0.8 GB as endpoints).

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <memory>
#include <utility>
#include <vector>

#include "ctxmap/core/geometry.hpp"

namespace ctxmap::slam {

struct BeamEndpoint {
  core::Vec2 point;   // endpoint in base_link (projected onto the plane)
  core::Vec2 origin;  // the laser's position in base_link: where the beam starts
  int laser = 0;
  int beam = 0;
};

// How the beams of one laser map ranges to base_link: beam i measured at range r ends at
// linear * (r * unit_i) + translation and starts at origin; direction_i is its unit direction in
// base_link (for beams with no return). For a laser mounted with rotation R and position t,
// linear is R's upper-left 2 x 2 block and unit_i = (cos a_i, sin a_i): the planar part of
// R * (r cos a_i, r sin a_i, 0) + t, computed in the same order, so points do not change by a bit
// against transforming each endpoint in 3D. The beam table is shared too: a log whose laser
// mounting moves by rounding errors from record to record still holds its beams once.
class BeamGeometry {
 public:
  struct Beam {
    core::Vec2 unit;
    core::Vec2 direction;
    int id = 0;
    bool operator==(const Beam&) const = default;
  };
  using BeamTable = std::vector<Beam>;

  BeamGeometry(int laser, const core::Vec2& origin, const Eigen::Matrix2d& linear,
               const core::Vec2& translation,
               std::shared_ptr<const BeamTable> beams = std::make_shared<const BeamTable>())
      : laser_(laser),
        origin_(origin),
        linear_(linear),
        translation_(translation),
        beams_(std::move(beams)) {}

  // Appends a beam (copies the table first when another geometry shares it).
  void add_beam(int id, const core::Vec2& unit, const core::Vec2& direction);
  int laser() const { return laser_; }
  const core::Vec2& origin() const { return origin_; }
  // Height of the scan plane above base_link [m] (0 where the source does not say): lasers at
  // different heights cut objects at different heights (slam/occupancy_grid's scan planes).
  double height() const { return height_; }
  void set_height(double z) { height_ = z; }
  std::size_t size() const { return beams_->size(); }
  const std::shared_ptr<const BeamTable>& beams() const { return beams_; }
  int beam_id(std::size_t i) const { return (*beams_)[i].id; }
  const core::Vec2& direction(std::size_t i) const { return (*beams_)[i].direction; }
  core::Vec2 endpoint(std::size_t i, float range) const {
    const core::Vec2& u = (*beams_)[i].unit;
    const double x = range * u.x(), y = range * u.y();
    return {linear_(0, 0) * x + linear_(0, 1) * y + translation_.x(),
            linear_(1, 0) * x + linear_(1, 1) * y + translation_.y()};
  }
  // The same mounting and beams, bit for bit (frames can then share one geometry).
  bool same_as(const BeamGeometry& o) const;

 private:
  int laser_;
  core::Vec2 origin_;
  Eigen::Matrix2d linear_;
  core::Vec2 translation_;
  double height_ = 0.0;
  std::shared_ptr<const BeamTable> beams_;
};

// One laser's scan in a frame: ranges[i] belongs to geometry beam i. A finite range is a return,
// +inf a beam with no return within the laser's range (free space along it), NaN a beam that
// carries nothing (dropout, or outside the laser's valid range).
struct LaserScanRanges {
  std::shared_ptr<const BeamGeometry> geometry;
  std::vector<float> ranges;
  bool appendable = false;  // made by LaserFrame::add_*: LaserFrame may extend its geometry
};

enum class BeamKind { kReturn, kNoReturn };

// The beams of one kind of a frame, in scan then beam order; dereferencing computes the beam.
// kReturn yields BeamEndpoint, kNoReturn yields (unit direction, origin) in base_link.
template <BeamKind Kind>
class BeamRange {
 public:
  using value_type = std::conditional_t<Kind == BeamKind::kReturn, BeamEndpoint,
                                        std::pair<core::Vec2, core::Vec2>>;

  class iterator {
   public:
    using iterator_category = std::forward_iterator_tag;
    using value_type = BeamRange::value_type;
    using difference_type = std::ptrdiff_t;
    using pointer = void;
    using reference = value_type;

    iterator() = default;
    iterator(const std::vector<LaserScanRanges>* scans, std::size_t s) : scans_(scans), s_(s) {
      settle();
    }
    value_type operator*() const {
      const LaserScanRanges& scan = (*scans_)[s_];
      const BeamGeometry& g = *scan.geometry;
      if constexpr (Kind == BeamKind::kReturn)
        return {g.endpoint(i_, scan.ranges[i_]), g.origin(), g.laser(), g.beam_id(i_)};
      else
        return {g.direction(i_), g.origin()};
    }
    iterator& operator++() {
      ++i_;
      settle();
      return *this;
    }
    iterator operator++(int) {
      iterator old = *this;
      ++*this;
      return old;
    }
    bool operator==(const iterator& o) const { return s_ == o.s_ && i_ == o.i_; }

   private:
    static bool wanted(float r) {
      if constexpr (Kind == BeamKind::kReturn)
        return std::isfinite(r);
      else
        return std::isinf(r) && r > 0.0f;
    }
    // Moves to the next wanted beam at or after the current position, or to the end.
    void settle() {
      while (s_ < scans_->size()) {
        const std::vector<float>& r = (*scans_)[s_].ranges;
        while (i_ < r.size() && !wanted(r[i_])) ++i_;
        if (i_ < r.size()) return;
        ++s_;
        i_ = 0;
      }
    }
    const std::vector<LaserScanRanges>* scans_ = nullptr;
    std::size_t s_ = 0, i_ = 0;
  };

  explicit BeamRange(const std::vector<LaserScanRanges>& scans) : scans_(&scans) {}
  iterator begin() const { return {scans_, 0}; }
  iterator end() const { return {scans_, scans_->size()}; }
  std::size_t size() const;

 private:
  const std::vector<LaserScanRanges>* scans_;
};

struct LaserFrame {
  int index = 0;  // frame index in the source (row of frames.csv, or laser record in a log)
  std::int64_t stamp_ns = 0;
  core::Pose2 odom;
  std::vector<LaserScanRanges> scans;

  // Valid returns only (NaN, inf, out-of-range dropped).
  BeamRange<BeamKind::kReturn> endpoints() const { return BeamRange<BeamKind::kReturn>(scans); }
  // Beams with no return within range (+inf): free space up to max range along these directions,
  // in base_link (unit direction, origin). Used for the occupancy grid's free cells.
  BeamRange<BeamKind::kNoReturn> no_return() const { return BeamRange<BeamKind::kNoReturn>(scans); }
  std::size_t beam_count() const;  // every stored beam, whatever its kind

  // For frames built from explicit points (tests, other sources): append one return / one beam
  // without return. Consecutive beams of one laser and origin share a geometry of this frame.
  void add_endpoint(const BeamEndpoint& e);
  void add_no_return(const core::Vec2& direction, const core::Vec2& origin);

 private:
  LaserScanRanges& appendable_scan(int laser, const core::Vec2& origin);
};

template <BeamKind Kind>
std::size_t BeamRange<Kind>::size() const {
  std::size_t n = 0;
  for (auto it = begin(); it != end(); ++it) ++n;
  return n;
}

}  // namespace ctxmap::slam
