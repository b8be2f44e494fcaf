#include "ctxmap/fusion/oracle_fusion.hpp"

#include <gtest/gtest.h>

#include "ctxmap/core/error.hpp"

namespace ctxmap::fusion {
namespace {

SemanticPoint point(int instance, const char* cls) {
  SemanticPoint p;
  p.p = core::Vec2(instance, 0.0);
  p.instance = instance;
  p.class_name = cls;
  p.movability = instance > 0 ? core::Movability::kMovable : core::Movability::kUnknown;
  return p;
}

PointTruth truth(int instance, const char* cls = "pallet") {
  return {instance == 0, instance, cls, core::Movability::kImmovable};
}

ObjectLabel label(int instance, const char* cls) {
  ObjectLabel o;
  o.instance = instance;
  o.class_name = cls;
  o.movability = core::Movability::kMovable;
  return o;
}

// Points take their true instance with the attributes of the predicted object holding most of
// that instance's points; void points become unlabeled; an instance no object holds is unknown.
TEST(OracleFusion, TrueInstancesWithPredictedAttributes) {
  std::vector<SemanticPoint> points = {point(1, "box"),  point(1, "box"),
                                       point(2, "rack"), point(0, kUnlabeled),
                                       point(2, "rack"), point(0, kUnlabeled)};
  const std::vector<PointTruth> t = {truth(10), truth(10), truth(10),
                                     truth(11), truth(0),  truth(12)};
  const std::vector<ObjectLabel> objects = {label(1, "box"), label(2, "rack")};
  std::vector<SemanticPoint> fused = points;
  const auto out = impose_true_instances(fused, t, objects, false);
  EXPECT_EQ(fused[0].instance, 10);
  EXPECT_EQ(fused[2].class_name, "box");  // instance 10: two points of box, one of rack
  EXPECT_EQ(fused[3].instance, 11);
  EXPECT_EQ(fused[3].class_name, "unknown");  // no predicted object on it
  EXPECT_EQ(fused[4].instance, 0);
  EXPECT_EQ(fused[4].class_name, kUnlabeled);
  EXPECT_EQ(fused[4].movability, core::Movability::kUnknown);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0].instance, 10);
  EXPECT_EQ(out[0].class_name, "box");
  EXPECT_EQ(out[0].movability, core::Movability::kMovable);
  EXPECT_EQ(out[2].instance, 12);

  // With the true attributes, every true instance takes its own class and movability.
  fused = points;
  const auto truthful = impose_true_instances(fused, t, objects, true);
  EXPECT_EQ(fused[3].class_name, "pallet");
  EXPECT_EQ(fused[3].movability, core::Movability::kImmovable);
  EXPECT_EQ(truthful.size(), 3u);
  EXPECT_THROW(impose_true_instances(fused, {}, objects, false), core::Error);
}

}  // namespace
}  // namespace ctxmap::fusion
