#pragma once
// A particle's map for scan matching: an unbounded grid of endpoint likelihoods in [0, 1]
// (max over inserted endpoints of exp(-d^2 / 2 sigma^2)), stored in fixed-size patches that copies
// share. Copying a field copies patch pointers only; writing to a shared patch clones that patch
// first (copy on write), so resampling never deep-copies a map.

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "ctxmap/core/geometry.hpp"

namespace ctxmap::slam {

class LikelihoodField {
 public:
  static constexpr int kPatchBits = 5;  // 32 x 32 cells
  static constexpr int kPatchSize = 1 << kPatchBits;

  LikelihoodField(double resolution, double sigma);

  double resolution() const { return resolution_; }
  // Raises cells around each point (world frame) to that point's kernel value.
  void insert(const std::vector<core::Vec2>& points);
  // Bilinear value and gradient (per metre) at a world point; 0 outside the mapped area.
  double value(const core::Vec2& p) const;
  double value_and_gradient(const core::Vec2& p, core::Vec2& gradient) const;
  float cell(int cx, int cy) const {  // raw value of a cell; inline: the scan matcher's hot path
    const int px = (cx >> kPatchBits) - patch_x0_, py = (cy >> kPatchBits) - patch_y0_;
    if (px < 0 || py < 0 || px >= patches_w_ || py >= patches_h_) return 0.0f;
    const Patch* p = patches_[py * patches_w_ + px].get();
    return p ? p->v[(cy & (kPatchSize - 1)) * kPatchSize + (cx & (kPatchSize - 1))] : 0.0f;
  }
  std::size_t patch_count() const;
  std::size_t shared_patch_count() const;  // patches also referenced by another field

 private:
  struct Patch {
    std::array<float, kPatchSize * kPatchSize> v{};
  };
  void ensure_contains(int px, int py);

  double resolution_;
  double inv_resolution_;
  double sigma_;
  int radius_;                       // kernel half width in cells
  std::vector<float> kernel2_;       // exp(-d^2/2s^2) by squared distance in (1/8 cell)^2 units
  int patch_x0_ = 0, patch_y0_ = 0;  // patch coordinates of patches_[0]
  int patches_w_ = 0, patches_h_ = 0;
  std::vector<std::shared_ptr<Patch>> patches_;
};

}  // namespace ctxmap::slam
