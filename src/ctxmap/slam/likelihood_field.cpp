#include "ctxmap/slam/likelihood_field.hpp"

#include <algorithm>
#include <cmath>

namespace ctxmap::slam {
namespace {

constexpr int kSubdivisions = 8;  // kernel table resolution: 1/8 cell

}  // namespace

LikelihoodField::LikelihoodField(double resolution, double sigma)
    : resolution_(resolution), inv_resolution_(1.0 / resolution), sigma_(sigma) {
  // Beyond 2.5 sigma a cell's value is below 5 %: not worth the writes.
  radius_ = std::max(1, static_cast<int>(std::ceil(2.5 * sigma / resolution)));
  const int max_d2 = (radius_ + 1) * (radius_ + 1) * 2 * kSubdivisions * kSubdivisions;
  kernel2_.resize(max_d2 + 1);
  const double s2 = sigma * sigma * inv_resolution_ * inv_resolution_;  // sigma^2 in cells^2
  for (int i = 0; i <= max_d2; ++i) {
    const double d2 = double(i) / (kSubdivisions * kSubdivisions);
    kernel2_[i] = static_cast<float>(std::exp(-0.5 * d2 / s2));
  }
}

void LikelihoodField::ensure_contains(int px, int py) {
  if (px >= patch_x0_ && py >= patch_y0_ && px < patch_x0_ + patches_w_ &&
      py < patch_y0_ + patches_h_)
    return;
  // Grow with slack so that a robot driving into new space does not regrow at every scan.
  const int slack = 4;
  int x0 = patches_w_ ? std::min(patch_x0_, px - slack) : px - slack;
  int y0 = patches_h_ ? std::min(patch_y0_, py - slack) : py - slack;
  int x1 = patches_w_ ? std::max(patch_x0_ + patches_w_, px + slack + 1) : px + slack + 1;
  int y1 = patches_h_ ? std::max(patch_y0_ + patches_h_, py + slack + 1) : py + slack + 1;
  std::vector<std::shared_ptr<Patch>> grown(static_cast<std::size_t>(x1 - x0) * (y1 - y0));
  for (int y = 0; y < patches_h_; ++y)
    for (int x = 0; x < patches_w_; ++x)
      grown[(y + patch_y0_ - y0) * (x1 - x0) + (x + patch_x0_ - x0)] =
          std::move(patches_[y * patches_w_ + x]);
  patches_ = std::move(grown);
  patch_x0_ = x0, patch_y0_ = y0, patches_w_ = x1 - x0, patches_h_ = y1 - y0;
}

void LikelihoodField::insert(const std::vector<core::Vec2>& points) {
  const int w = 2 * radius_ + 1;
  std::vector<int> ex2(w), ey2(w);
  for (const core::Vec2& p : points) {
    const double u = p.x() * inv_resolution_, v = p.y() * inv_resolution_;
    const int cx = static_cast<int>(std::floor(u)), cy = static_cast<int>(std::floor(v));
    for (int k = 0; k < w; ++k) {
      const double ex = (cx - radius_ + k + 0.5 - u) * kSubdivisions;
      const double ey = (cy - radius_ + k + 0.5 - v) * kSubdivisions;
      ex2[k] = static_cast<int>(ex * ex);
      ey2[k] = static_cast<int>(ey * ey);
    }
    const int x0 = cx - radius_, y0 = cy - radius_;
    // Walk the window patch by patch: a shared patch is cloned at most once per point, and only
    // when some cell in it actually rises (revisited walls mostly leave patches untouched).
    for (int py = y0 >> kPatchBits; py <= (y0 + w - 1) >> kPatchBits; ++py)
      for (int px = x0 >> kPatchBits; px <= (x0 + w - 1) >> kPatchBits; ++px) {
        const int ya = std::max(y0, py << kPatchBits),
                  yb = std::min(y0 + w, (py + 1) << kPatchBits);
        const int xa = std::max(x0, px << kPatchBits),
                  xb = std::min(x0 + w, (px + 1) << kPatchBits);
        ensure_contains(px, py);
        std::shared_ptr<Patch>& slot = patches_[(py - patch_y0_) * patches_w_ + (px - patch_x0_)];
        bool writable = slot && slot.use_count() == 1;
        for (int y = ya; y < yb; ++y) {
          const int row = (y & (kPatchSize - 1)) * kPatchSize;
          for (int x = xa; x < xb; ++x) {
            const int d2 = ex2[x - x0] + ey2[y - y0];
            if (d2 >= static_cast<int>(kernel2_.size())) continue;
            const float k = kernel2_[d2];
            const int idx = row + (x & (kPatchSize - 1));
            if (slot && slot->v[idx] >= k) continue;
            if (!writable) {
              slot = slot ? std::make_shared<Patch>(*slot) : std::make_shared<Patch>();
              writable = true;
            }
            slot->v[idx] = k;
          }
        }
      }
  }
}

double LikelihoodField::value(const core::Vec2& p) const {
  core::Vec2 g;
  return value_and_gradient(p, g);
}

double LikelihoodField::value_and_gradient(const core::Vec2& p, core::Vec2& gradient) const {
  // Cell values sit at cell centres; interpolate between the four around p.
  const double u = p.x() * inv_resolution_ - 0.5, v = p.y() * inv_resolution_ - 0.5;
  const double fu = std::floor(u), fv = std::floor(v);
  const int i = static_cast<int>(fu), j = static_cast<int>(fv);
  const double a = u - fu, b = v - fv;
  double m00, m10, m01, m11;
  if ((i & (kPatchSize - 1)) != kPatchSize - 1 && (j & (kPatchSize - 1)) != kPatchSize - 1) {
    // All four cells in one patch (31 of 32 cases per axis): one patch lookup instead of four.
    const int px = (i >> kPatchBits) - patch_x0_, py = (j >> kPatchBits) - patch_y0_;
    if (px < 0 || py < 0 || px >= patches_w_ || py >= patches_h_) {
      gradient.setZero();
      return 0.0;
    }
    const Patch* patch = patches_[py * patches_w_ + px].get();
    if (!patch) {
      gradient.setZero();
      return 0.0;
    }
    const float* row = &patch->v[(j & (kPatchSize - 1)) * kPatchSize + (i & (kPatchSize - 1))];
    m00 = row[0], m10 = row[1], m01 = row[kPatchSize], m11 = row[kPatchSize + 1];
  } else {
    m00 = cell(i, j), m10 = cell(i + 1, j), m01 = cell(i, j + 1), m11 = cell(i + 1, j + 1);
  }
  gradient.x() = ((1 - b) * (m10 - m00) + b * (m11 - m01)) * inv_resolution_;
  gradient.y() = ((1 - a) * (m01 - m00) + a * (m11 - m10)) * inv_resolution_;
  return (1 - b) * ((1 - a) * m00 + a * m10) + b * ((1 - a) * m01 + a * m11);
}

std::size_t LikelihoodField::patch_count() const {
  return std::count_if(patches_.begin(), patches_.end(),
                       [](const auto& p) { return p != nullptr; });
}

std::size_t LikelihoodField::shared_patch_count() const {
  return std::count_if(patches_.begin(), patches_.end(),
                       [](const auto& p) { return p && p.use_count() > 1; });
}

}  // namespace ctxmap::slam
