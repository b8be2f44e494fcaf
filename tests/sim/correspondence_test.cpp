// The point-to-pixel correspondence the whole pipeline relies on, checked on the demo hall: a laser
// hit that the camera can see must project onto a pixel whose ground-truth mask holds the instance
// that the beam hit.
#include <gtest/gtest.h>

#include <cmath>

#include "ctxmap/io/recording.hpp"
#include "ctxmap/sim/recorder.hpp"
#include "demo_recording.hpp"

namespace ctxmap::sim {
namespace {

class DemoHall : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene_ = new Scene(load_scene(ctxmap::testing::demo_scene_path()));
  }
  static void TearDownTestSuite() { delete scene_; }
  static Scene* scene_;
  const std::filesystem::path dir_ = ctxmap::testing::demo_recording();
};
Scene* DemoHall::scene_ = nullptr;

TEST_F(DemoHall, VisibleLaserHitsProjectOntoTheirInstance) {
  const io::Recording rec = io::Recording::open(dir_);
  const World world(*scene_);
  const auto& calib = rec.calibration();
  const core::Iso3 base_from_optical = calib.optical_from_base().inverse();
  long visible = 0, agree = 0, visible_objects = 0, agree_objects = 0;
  for (std::size_t f = 0; f < rec.frames().size(); ++f) {
    if (rec.frames()[f].image.empty()) continue;
    const cv::Mat mask = rec.load_gt_mask(f);
    const core::Iso3 world_from_base = rec.ground_truth()->poses[f].to_iso3();
    const core::Iso3 world_from_optical = world_from_base * base_from_optical;
    const core::Vec3 cam = world_from_optical.translation();
    for (std::size_t l = 0; l < calib.lasers.size(); ++l) {
      const auto& spec = calib.lasers[l];
      const core::Scan scan = rec.load_scan(f, l);
      const auto ids = rec.load_gt_beams(f, l);
      const core::Iso3 world_from_laser = world_from_base * spec.extrinsics.to_iso3();
      for (std::size_t b = 0; b < scan.ranges.size(); ++b) {
        const float r = scan.ranges[b];
        if (!spec.is_valid(r)) continue;
        const double a = spec.beam_angle(static_cast<int>(b));
        const core::Vec3 p = world_from_laser * core::Vec3(r * std::cos(a), r * std::sin(a), 0);
        const auto px = calib.camera.project(world_from_optical.inverse() * p);
        if (!px || !calib.camera.contains(*px)) continue;
        // Visible: nothing lies between the camera and the hit (10 cm allows for range noise).
        const core::Vec3 to = p - cam;
        const auto hit = world.cast(cam, to.normalized(), 1e6);
        if (!hit || hit->t < to.norm() - 0.1) continue;
        ++visible;
        const int u = static_cast<int>(std::lround(px->x())),
                  v = static_cast<int>(std::lround(px->y()));
        const bool ok = mask.at<std::uint16_t>(v, u) == ids[b];
        agree += ok;
        if (ids[b] != 0) {
          ++visible_objects;
          agree_objects += ok;
        }
      }
    }
  }
  ASSERT_GT(visible, 10000);
  ASSERT_GT(visible_objects, 1000);
  const double rate = double(agree) / visible,
               object_rate = double(agree_objects) / visible_objects;
  std::printf("correspondence: %.4f of %ld visible hits, %.4f of %ld object hits\n", rate, visible,
              object_rate, visible_objects);
  EXPECT_GE(rate, 0.99);
  EXPECT_GE(object_rate, 0.99);
}

TEST_F(DemoHall, EveryObjectIsSeenByCameraAndLaser) {
  const io::Recording rec = io::Recording::open(dir_);
  std::map<int, int> frames_in_mask, beams;
  for (std::size_t f = 0; f < rec.frames().size(); ++f) {
    for (std::size_t l = 0; l < rec.calibration().lasers.size(); ++l)
      for (auto id : rec.load_gt_beams(f, l)) ++beams[id];
    if (rec.frames()[f].image.empty()) continue;
    const cv::Mat mask = rec.load_gt_mask(f);
    std::set<int> ids(mask.begin<std::uint16_t>(), mask.end<std::uint16_t>());
    for (int id : ids) ++frames_in_mask[id];
  }
  for (const auto& o : rec.ground_truth()->objects) {
    EXPECT_GE(frames_in_mask[o.id], 3) << o.name << " is seen in too few images";
    EXPECT_GE(beams[o.id], 20) << o.name << " is hit by too few laser beams";
  }
}

}  // namespace
}  // namespace ctxmap::sim
