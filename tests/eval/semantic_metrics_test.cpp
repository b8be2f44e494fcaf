#include "ctxmap/eval/semantic_metrics.hpp"

#include <gtest/gtest.h>

#include "ctxmap/core/error.hpp"

namespace ctxmap::eval {
namespace {

using core::Movability;

// One map point: its prediction and its truth. instance 0 in truth means void.
struct Pt {
  std::string pred_class;
  int pred_instance;
  Movability pred_mov;
  int gt_instance;  // 0: void
};

struct Map {
  std::vector<io::GtObject> objects;
  std::vector<fusion::SemanticPoint> predicted;
  std::vector<GtPointLabel> truth;

  void object(int id, std::string cls, Movability m, std::vector<std::string> aliases = {}) {
    io::GtObject o;
    o.id = id;
    o.class_name = std::move(cls);
    o.movability = m;
    o.aliases = std::move(aliases);
    objects.push_back(o);
  }
  void add(const Pt& p, int copies = 1) {
    for (int k = 0; k < copies; ++k) {
      fusion::SemanticPoint sp;
      sp.p = {static_cast<double>(predicted.size()), 0.0};
      sp.class_name = p.pred_class;
      sp.instance = p.pred_instance;
      sp.movability = p.pred_mov;
      predicted.push_back(sp);
      GtPointLabel t;
      for (const auto& o : objects)
        if (o.id == p.gt_instance) t = {false, o.id, o.class_name, o.movability};
      truth.push_back(t);
    }
  }
  SemanticMetrics eval() const { return evaluate_semantic_map(predicted, truth, objects); }
};

const ClassRow& row(const SemanticMetrics& m, const std::string& name) {
  for (const auto& c : m.classes)
    if (c.name == name) return c;
  throw std::runtime_error("no class " + name);
}

constexpr auto kImm = Movability::kImmovable;
constexpr auto kMov = Movability::kMovable;
constexpr auto kMob = Movability::kMobile;
constexpr auto kUnk = Movability::kUnknown;

TEST(NormalizeClass, CaseBlanksUnderscoresAndHyphens) {
  EXPECT_EQ(normalize_class("  Pallet_Jack "), "pallet jack");
  EXPECT_EQ(normalize_class("pallet--jack"), "pallet jack");
  EXPECT_EQ(normalize_class("Hand \t Pallet__Truck"), "hand pallet truck");
  EXPECT_EQ(normalize_class("pallets"), "pallets");  // plurals only through aliases
  EXPECT_EQ(normalize_class(" _ "), "");
}

TEST(SemanticMetrics, PerfectMapScoresOneEverywhere) {
  Map m;
  m.object(1, "pallet", kMov);
  m.object(2, "rack", kImm);
  m.object(3, "forklift", kMob);
  m.add({"pallet", 11, kMov, 1}, 4);
  m.add({"rack", 12, kImm, 2}, 3);
  m.add({"forklift", 13, kMob, 3}, 2);
  m.add({"unlabeled", 0, kUnk, 0}, 2);
  const auto s = m.eval();
  EXPECT_DOUBLE_EQ(s.miou, 1.0);
  EXPECT_DOUBLE_EQ(s.macc, 1.0);
  EXPECT_DOUBLE_EQ(s.pq, 1.0);
  EXPECT_DOUBLE_EQ(s.sq, 1.0);
  EXPECT_DOUBLE_EQ(s.rq, 1.0);
  EXPECT_EQ(s.valid_points, 9);
  EXPECT_EQ(s.void_points, 2);
  ASSERT_EQ(s.classes.size(), 3u);
  EXPECT_EQ(s.classes[0].name, "forklift");  // sorted by name
  EXPECT_EQ(s.movability.size(), 3u);
  EXPECT_TRUE(s.predicted_classes_absent_from_gt.empty());
  EXPECT_NE(to_markdown(s).find("| 100.00 | 100.00 | 100.00 | 100.00 | 100.00 |"),
            std::string::npos);
  const auto j = to_json(s);
  EXPECT_DOUBLE_EQ(j["pq"].get<double>(), 1.0);
  EXPECT_EQ(j["classes"].size(), 3u);
  EXPECT_EQ(j["movability"][0]["class"], "immovable");
}

TEST(SemanticMetrics, VoidPointsAreIgnored) {
  Map m;
  m.object(1, "pallet", kMov);
  // 3 pallet points and 2 void ones, all predicted as pallet segment 5 with the wrong movability on
  // the void ones. Void predictions are neither FP points nor wrong movabilities, and the segment's
  // IoU uses its 3 valid points only: 3 / (3 + 3 - 3) = 1. Its void share 2/5 is under half.
  m.add({"pallet", 5, kMov, 1}, 3);
  m.add({"pallet", 5, kImm, 0}, 2);
  const auto s = m.eval();
  EXPECT_EQ(s.valid_points, 3);
  EXPECT_EQ(s.void_points, 2);
  EXPECT_EQ(row(s, "pallet").fp, 0);
  EXPECT_DOUBLE_EQ(s.miou, 1.0);
  EXPECT_DOUBLE_EQ(s.macc, 1.0);
  EXPECT_DOUBLE_EQ(s.pq, 1.0);
  EXPECT_EQ(s.void_segments_ignored, 0);
}

TEST(SemanticMetrics, PredictedClassAbsentFromTheGroundTruth) {
  Map m;
  m.object(1, "pallet", kMov);
  m.object(2, "box", kMov);
  // Pallet: 3 points right, 1 called "crate" (segment 1, majority pallet).
  // Box: 4 points called "crate" (segment 2).
  m.add({"pallet", 1, kMov, 1}, 3);
  m.add({"crate", 1, kMov, 1});
  m.add({"crate", 2, kMov, 2}, 4);
  const auto s = m.eval();
  // mIoU: pallet TP 3, FN 1, FP 0 -> 3/4; box TP 0, FN 4, FP 0 -> 0 ("crate" names no ground-truth
  // class, so its points are nobody's FP). Mean 0.375.
  EXPECT_EQ(row(s, "pallet").tp, 3);
  EXPECT_EQ(row(s, "pallet").fn, 1);
  EXPECT_EQ(row(s, "box").fn, 4);
  EXPECT_EQ(row(s, "box").fp, 0);
  EXPECT_DOUBLE_EQ(s.miou, 0.375);
  // PQ: segment 1 vs pallet: IoU 4/4 = 1, same class -> TP. Segment 2 ("crate") vs box: IoU 1 but
  // the classes differ -> no TP, and it is no class's FP; the box is an FN.
  // pallet PQ = 1 / 1 = 1; box PQ = 0 / (0 + 0 + 0.5) = 0. PQ = SQ = RQ = 0.5.
  EXPECT_DOUBLE_EQ(row(s, "pallet").pq, 1.0);
  EXPECT_DOUBLE_EQ(row(s, "box").pq, 0.0);
  EXPECT_EQ(row(s, "box").pred_segments, 0);
  EXPECT_DOUBLE_EQ(s.pq, 0.5);
  EXPECT_DOUBLE_EQ(s.sq, 0.5);
  EXPECT_DOUBLE_EQ(s.rq, 0.5);
  EXPECT_EQ(s.predicted_classes_absent_from_gt, std::vector<std::string>{"crate"});
  EXPECT_NE(to_markdown(s).find("crate*"), std::string::npos);
}

TEST(SemanticMetrics, WrongGroundTruthClassIsAFalsePositiveOfThatClass) {
  Map m;
  m.object(1, "pallet", kMov);
  m.object(2, "rack", kImm);
  m.add({"pallet", 1, kMov, 1}, 2);
  m.add({"rack", 2, kImm, 2});
  m.add({"pallet", 2, kImm, 2});
  const auto s = m.eval();
  // pallet: TP 2, FP 1 (a rack point called pallet), FN 0 -> 2/3. rack: TP 1, FN 1 -> 1/2.
  EXPECT_EQ(row(s, "pallet").fp, 1);
  EXPECT_DOUBLE_EQ(row(s, "pallet").iou, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(row(s, "rack").iou, 0.5);
  EXPECT_DOUBLE_EQ(s.miou, (2.0 / 3.0 + 0.5) / 2.0);
}

TEST(SemanticMetrics, UnmatchedSegmentIsAFalsePositiveAndAFalseNegative) {
  Map m;
  m.object(1, "pallet", kMov);
  m.object(2, "pallet", kMov);
  // Truth: pallet 1 = points 0-3, pallet 2 = points 4-7. Prediction: segment 5 = points 0-1,
  // segment 6 = points 2-7, all called pallet (so mIoU is 1).
  m.add({"pallet", 5, kMov, 1}, 2);
  m.add({"pallet", 6, kMov, 1}, 2);
  m.add({"pallet", 6, kMov, 2}, 4);
  const auto s = m.eval();
  EXPECT_DOUBLE_EQ(s.miou, 1.0);
  // (5, 1): 2 / (2 + 4 - 2) = 0.5, not a match. (6, 1): 2 / 8. (6, 2): 4 / (6 + 4 - 4) = 2/3: TP.
  // TP 1, FP 1 (segment 5), FN 1 (pallet 1): PQ = (2/3) / (1 + 0.5 + 0.5) = 1/3, SQ = 2/3,
  // RQ = 1/2.
  const auto& r = row(s, "pallet");
  EXPECT_EQ(r.gt_segments, 2);
  EXPECT_EQ(r.pred_segments, 2);
  EXPECT_EQ(r.matched, 1);
  EXPECT_DOUBLE_EQ(s.pq, 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.sq, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.rq, 0.5);
}

TEST(SemanticMetrics, IouOfExactlyOneHalfIsNoMatchButAboveIs) {
  {
    Map m;
    m.object(1, "pallet", kMov);
    // Truth 50 points; the predicted segment covers 25 of them: IoU 25 / 50 = 0.5 -> no match.
    // TP 0, FP 1, FN 1: PQ = RQ = 0, SQ = 0.
    m.add({"pallet", 3, kMov, 1}, 25);
    m.add({"unlabeled", 0, kUnk, 1}, 25);
    const auto s = m.eval();
    EXPECT_EQ(row(s, "pallet").matched, 0);
    EXPECT_EQ(row(s, "pallet").pred_segments, 1);
    EXPECT_DOUBLE_EQ(s.pq, 0.0);
    EXPECT_DOUBLE_EQ(s.rq, 0.0);
    EXPECT_DOUBLE_EQ(s.miou, 0.5);  // points: TP 25, FN 25
  }
  {
    Map m;
    m.object(1, "pallet", kMov);
    // Truth 51 points; the segment covers 26: IoU 26 / 51 = 0.5098 -> TP. PQ = SQ = 26/51, RQ = 1.
    m.add({"pallet", 3, kMov, 1}, 26);
    m.add({"unlabeled", 0, kUnk, 1}, 25);
    const auto s = m.eval();
    EXPECT_EQ(row(s, "pallet").matched, 1);
    EXPECT_DOUBLE_EQ(s.pq, 26.0 / 51.0);
    EXPECT_DOUBLE_EQ(s.sq, 26.0 / 51.0);
    EXPECT_DOUBLE_EQ(s.rq, 1.0);
  }
}

TEST(SemanticMetrics, SegmentsMostlyOnVoidAreNotFalsePositives) {
  Map m;
  m.object(1, "pallet", kMov);
  m.object(2, "pallet", kMov);
  // Points 0-3: pallet 1, segment 1 (TP, IoU 1).
  m.add({"pallet", 1, kMov, 1}, 4);
  // Segment 2: 3 void points only -> ignored.
  m.add({"pallet", 2, kMov, 0}, 3);
  // Segment 3: 1 point of pallet 2 and 2 void points (2/3 void > half) -> not an FP although
  // unmatched: with pallet 2 (2 points) its IoU is 1 / (1 + 2 - 1) = 0.5.
  m.add({"pallet", 3, kMov, 2});
  m.add({"pallet", 3, kMov, 0}, 2);
  m.add({"unlabeled", 0, kUnk, 2});
  const auto s = m.eval();
  // TP 1 (IoU 1), FP 0, FN 1 (pallet 2): PQ = 1 / 1.5 = 2/3, SQ = 1, RQ = 2/3.
  EXPECT_EQ(s.void_segments_ignored, 2);
  EXPECT_DOUBLE_EQ(s.pq, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.sq, 1.0);
  EXPECT_DOUBLE_EQ(s.rq, 2.0 / 3.0);
  // Points: 5 of the 6 pallet points called pallet.
  EXPECT_DOUBLE_EQ(s.miou, 5.0 / 6.0);
}

TEST(SemanticMetrics, MovabilityClassWithFewPointsWeighsEqually) {
  Map m;
  m.object(1, "rack", kImm);
  m.object(2, "pallet", kMov);
  m.object(3, "agv", kMob);
  m.object(4, "thing", kUnk);
  // Immovable 8/8 right, movable 1/2, mobile 0/1; the unknown-movability object is no class.
  m.add({"rack", 1, kImm, 1}, 8);
  m.add({"pallet", 2, kMov, 2});
  m.add({"pallet", 2, kImm, 2});
  m.add({"agv", 3, kMov, 3});
  m.add({"thing", 4, kImm, 4}, 5);
  const auto s = m.eval();
  // Per point: 9 of 11 movability-classed points right (82%); balanced: (1 + 0.5 + 0) / 3 = 0.5.
  ASSERT_EQ(s.movability.size(), 3u);
  EXPECT_EQ(s.movability[0].movability, kImm);
  EXPECT_EQ(s.movability[0].points, 8);
  EXPECT_DOUBLE_EQ(s.movability[1].accuracy, 0.5);
  EXPECT_EQ(s.movability[2].movability, kMob);
  EXPECT_EQ(s.movability[2].points, 1);
  EXPECT_DOUBLE_EQ(s.movability[2].accuracy, 0.0);
  EXPECT_DOUBLE_EQ(s.macc, 0.5);
}

TEST(SemanticMetrics, NamesAreNormalisedAndAliasesCount) {
  Map m;
  m.object(1, "Pallet Jack", kMob, {"hand pallet truck"});
  m.object(2, "pallet_jack", kMob);
  m.add({"pallet-jack", 1, kMob, 1});
  m.add({"Hand_Pallet  Truck", 1, kMob, 1});
  m.add({"pallet jack", 1, kMob, 1});
  m.add({"PALLET JACK", 2, kMob, 2});
  m.add({"pallet jacks", 2, kMob, 2});  // no plural folding without an alias
  m.add({"hand pallet truck", 2, kMob, 2});
  const auto s = m.eval();
  // One class "pallet jack" (both spellings), aliases shared by the class: TP 5, FN 1 -> 5/6.
  ASSERT_EQ(s.classes.size(), 1u);
  EXPECT_EQ(s.classes[0].name, "pallet jack");
  EXPECT_EQ(s.classes[0].gt_points, 6);
  EXPECT_DOUBLE_EQ(s.miou, 5.0 / 6.0);
  EXPECT_EQ(s.predicted_classes_absent_from_gt, std::vector<std::string>{"pallet jacks"});
  // Segment 1's majority name is "pallet jack"; segment 2 has three names once each, so the first
  // by name, "hand pallet truck", an alias. Both match with IoU 1: PQ 1.
  EXPECT_EQ(s.classes[0].matched, 2);
  EXPECT_DOUBLE_EQ(s.pq, 1.0);
}

TEST(SemanticMetrics, UnlabeledMatchesNothingAndSizesMustAgree) {
  Map m;
  m.object(1, "unknown", kMov);  // even a class literally named so
  m.add({"unknown", 0, kMov, 1});
  const auto s = m.eval();
  EXPECT_DOUBLE_EQ(s.miou, 0.0);
  EXPECT_TRUE(s.predicted_classes_absent_from_gt.empty());
  auto truth = m.truth;
  truth.pop_back();
  EXPECT_THROW(evaluate_semantic_map(m.predicted, truth, m.objects), core::Error);
  const auto empty = evaluate_semantic_map({}, {}, {});
  EXPECT_DOUBLE_EQ(empty.miou, 0.0);
  EXPECT_EQ(empty.valid_points, 0);
}

// An object is wrong when its name is neither its points' majority true class nor an alias of it;
// objects mostly on void are not judged. The truth drawn as points keeps the predicted positions.
TEST(WrongInstances, NameAgainstTheMajorityTrueClass) {
  Map m;
  m.object(1, "pallet", Movability::kMovable, {"skid"});
  m.object(2, "rack", Movability::kImmovable);
  m.add({"Pallet", 1, Movability::kMovable, 1}, 3);  // right
  m.add({"skid", 2, Movability::kMovable, 1}, 2);    // an alias: right
  m.add({"box", 3, Movability::kMovable, 2}, 2);     // wrong
  m.add({"box", 3, Movability::kMovable, 1}, 1);
  m.add({"box", 4, Movability::kMovable, 0}, 2);  // on void: not judged
  EXPECT_EQ(wrong_instances(m.predicted, m.truth, m.objects), (std::set<int>{3}));
  const auto drawn = truth_as_points(m.predicted, m.truth);
  ASSERT_EQ(drawn.size(), m.predicted.size());
  EXPECT_EQ(drawn[5].p, m.predicted[5].p);
  EXPECT_EQ(drawn[5].class_name, "rack");
  EXPECT_EQ(drawn[5].instance, 2);
  EXPECT_EQ(drawn.back().instance, 0);
  EXPECT_EQ(drawn.back().class_name, fusion::kUnlabeled);
}

}  // namespace
}  // namespace ctxmap::eval
