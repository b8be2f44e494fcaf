#include "ctxmap/reasoning/view_selection.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include "ctxmap/core/error.hpp"

namespace ctxmap::reasoning {

void validate(const ViewSelectionConfig& config) {
  core::validate(config);  // the bounds declared with the fields
}

namespace {

// Strict "a is a better single view than b", total over distinct values so the choice never
// depends on the input order.
bool better_view(const ViewCandidate& a, const ViewCandidate& b) {
  if (a.mask_area != b.mask_area) return a.mask_area > b.mask_area;
  if (a.mask_score != b.mask_score) return a.mask_score > b.mask_score;
  if (a.observation != b.observation) return a.observation < b.observation;
  if (a.frame != b.frame) return a.frame < b.frame;
  return a.mask < b.mask;
}

std::optional<double> bearing(const ViewCandidate& c) {
  const core::Vec2 d = c.viewpoint - c.object_centre;
  if (!d.allFinite() || d.norm() < 1e-9) return std::nullopt;
  return std::atan2(d.y(), d.x());
}

double angle_between(double a, double b) {
  const double d = std::fabs(std::remainder(a - b, 2 * std::numbers::pi));
  return std::min(d, std::numbers::pi);
}

}  // namespace

std::vector<std::size_t> select_views(const std::vector<ViewCandidate>& candidates,
                                      const ViewSelectionConfig& config) {
  validate(config);
  std::vector<std::size_t> eligible;
  for (std::size_t i = 0; i < candidates.size(); ++i)
    if (candidates[i].mask_area >= config.min_mask_area) eligible.push_back(i);
  if (eligible.empty())
    for (std::size_t i = 0; i < candidates.size(); ++i) eligible.push_back(i);
  if (eligible.empty()) return {};

  std::stable_sort(eligible.begin(), eligible.end(), [&](std::size_t a, std::size_t b) {
    return better_view(candidates[a], candidates[b]);
  });
  std::vector<std::size_t> chosen{eligible.front()};
  const std::size_t want =
      config.views == "single" ? 1 : std::min<std::size_t>(config.max_views, eligible.size());
  if (want == 1) return chosen;

  const double largest = std::max(1, candidates[eligible.front()].mask_area);
  std::vector<std::optional<double>> bearings(candidates.size());
  for (std::size_t i : eligible) bearings[i] = bearing(candidates[i]);
  std::vector<double> chosen_bearings;
  if (bearings[chosen.front()]) chosen_bearings.push_back(*bearings[chosen.front()]);
  std::vector<bool> taken(candidates.size(), false);
  taken[chosen.front()] = true;

  while (chosen.size() < want) {
    std::optional<std::size_t> best;
    double best_gain = -1;
    // eligible is sorted best view first, so a strict > keeps ties with the better view.
    for (std::size_t i : eligible) {
      if (taken[i]) continue;
      double spread = 0;
      if (bearings[i]) {
        spread = std::numbers::pi;
        for (double b : chosen_bearings) spread = std::min(spread, angle_between(*bearings[i], b));
      }
      const double gain = spread * (std::max(0, candidates[i].mask_area) / largest);
      if (gain > best_gain) {
        best_gain = gain;
        best = i;
      }
    }
    if (!best) break;
    taken[*best] = true;
    chosen.push_back(*best);
    if (bearings[*best]) chosen_bearings.push_back(*bearings[*best]);
  }
  return chosen;
}

}  // namespace ctxmap::reasoning
