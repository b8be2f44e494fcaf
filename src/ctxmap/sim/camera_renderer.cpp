#include "ctxmap/sim/camera_renderer.hpp"

#include <algorithm>
#include <cmath>

namespace ctxmap::sim {

using core::Vec3;

CameraRenderer::CameraRenderer(const World& world, const core::CameraModel& model)
    : world_(world), model_(model) {
  // Display gamma brightens mid-tones the way a real camera's response curve does; a table keeps
  // pow() out of the per-pixel loop.
  // Pixel noise draws from a fixed table of standard normal samples: a fresh Box-Muller draw for
  // every channel of every pixel would cost more than rendering the image.
  core::Rng table_rng(0x5eed);
  gaussians_.resize(kGaussians);
  for (double& g : gaussians_) g = table_rng.normal();
  gamma_.resize(kGammaSize);
  for (int i = 0; i < kGammaSize; ++i)
    gamma_[i] = 255.0 * std::pow(i / double(kGammaSize - 1), 1.0 / 1.25);
  const int w = model.width, h = model.height;
  rays_.resize(static_cast<std::size_t>(w) * h);
  tiles_x_ = (w + kTile - 1) / kTile;
  tiles_y_ = (h + kTile - 1) / kTile;
  tile_bounds_.assign(tiles_x_ * tiles_y_, Eigen::Vector4d(1e9, -1e9, 1e9, -1e9));
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const Vec3 r = model.pixel_ray(u, v);
      rays_[v * w + u] = r;
      Eigen::Vector4d& b = tile_bounds_[(v / kTile) * tiles_x_ + u / kTile];
      const double x = r.x() / r.z(), y = r.y() / r.z();
      b[0] = std::min(b[0], x), b[1] = std::max(b[1], x);
      b[2] = std::min(b[2], y), b[3] = std::max(b[3], y);
    }
}

RenderedView CameraRenderer::render(const core::Iso3& world_from_optical) const {
  const int w = model_.width, h = model_.height;
  RenderedView out;
  out.color.create(h, w, CV_32FC3);
  out.mask.create(h, w, CV_16UC1);
  out.depth.create(h, w, CV_32FC1);

  // Screen-space culling: a primitive can only cover tiles its projected bounding box overlaps.
  const Eigen::Matrix3d r_ow = world_from_optical.linear().transpose();
  const Vec3 centre = world_from_optical.translation();
  const auto& prims = world_.primitives();
  std::vector<std::vector<int>> tile_candidates(tile_bounds_.size());
  // Candidates go into the tile lists nearest first, each with a lower bound on its hit distance,
  // so a pixel stops testing as soon as the remaining candidates lie behind its nearest hit.
  std::vector<double> near_bound(prims.size(), 0.0);
  std::vector<int> order(prims.size());
  for (std::size_t i = 0; i < prims.size(); ++i) {
    order[i] = static_cast<int>(i);
    const Primitive& p = prims[i];
    if (p.shape == Shape::kFloor || p.shape == Shape::kCeiling) continue;
    near_bound[i] = (centre - centre.cwiseMax(p.aabb_min).cwiseMin(p.aabb_max)).norm();
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return near_bound[a] < near_bound[b]; });
  for (const int i : order) {
    const Primitive& p = prims[i];
    if (p.shape == Shape::kFloor || p.shape == Shape::kCeiling) {
      for (auto& c : tile_candidates) c.push_back(i);
      continue;
    }
    // Bounds of the part of the box in front of the near plane: corners in front plus the points
    // where box edges cross the plane (a wall beside the camera must not cover the whole image).
    constexpr double kNear = 0.01;
    std::array<Vec3, 8> q;
    const auto corners = p.corners();
    for (int k = 0; k < 8; ++k) q[k] = r_ow * (corners[k] - centre);
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    bool visible = false;
    auto include = [&](const Vec3& v) {
      visible = true;
      x0 = std::min(x0, v.x() / v.z()), x1 = std::max(x1, v.x() / v.z());
      y0 = std::min(y0, v.y() / v.z()), y1 = std::max(y1, v.y() / v.z());
    };
    for (int k = 0; k < 8; ++k) {
      if (q[k].z() > kNear) include(q[k]);
      for (int bit = 1; bit < 8; bit <<= 1) {
        const int m = k | bit;
        if (m == k) continue;
        const double za = q[k].z() - kNear, zb = q[m].z() - kNear;
        if ((za > 0) != (zb > 0)) include(q[k] + (za / (za - zb)) * (q[m] - q[k]));
      }
    }
    if (!visible) continue;  // entirely behind the camera
    for (std::size_t t = 0; t < tile_bounds_.size(); ++t) {
      const Eigen::Vector4d& b = tile_bounds_[t];
      if (x1 >= b[0] && x0 <= b[1] && y1 >= b[2] && y0 <= b[3]) tile_candidates[t].push_back(i);
    }
  }

  std::vector<Vec3> local_origins(prims.size());
  for (std::size_t i = 0; i < prims.size(); ++i)
    local_origins[i] = prims[i].local_from_world * centre;
  const Eigen::Matrix3d r_wo = world_from_optical.linear();
  for (int ty = 0; ty < tiles_y_; ++ty)
    for (int tx = 0; tx < tiles_x_; ++tx) {
      const std::vector<int>& cands = tile_candidates[ty * tiles_x_ + tx];
      for (int v = ty * kTile; v < std::min(h, (ty + 1) * kTile); ++v) {
        auto* color = out.color.ptr<cv::Vec3f>(v);
        auto* mask = out.mask.ptr<std::uint16_t>(v);
        auto* depth = out.depth.ptr<float>(v);
        for (int u = tx * kTile; u < std::min(w, (tx + 1) * kTile); ++u) {
          const Vec3& ray = rays_[v * w + u];
          const Vec3 dir = r_wo * ray;
          std::optional<Hit> hit;
          double limit = 1e6;
          for (int c : cands) {
            if (near_bound[c] >= limit) break;
            if (auto h = world_.intersect_local(c, local_origins[c], centre, dir, 1e-9, limit)) {
              limit = h->t;
              hit = h;
            }
          }
          if (!hit) {
            color[u] = cv::Vec3f(0, 0, 0);
            mask[u] = 0;
            depth[u] = 0;
            continue;
          }
          const Vec3 c = world_.shade(*hit, dir);
          color[u] = cv::Vec3f(static_cast<float>(c.x()), static_cast<float>(c.y()),
                               static_cast<float>(c.z()));
          mask[u] = static_cast<std::uint16_t>(prims[hit->primitive].instance);
          depth[u] = static_cast<float>(hit->t * ray.z());
        }
      }
    }
  return out;
}

cv::Mat CameraRenderer::finish(const std::vector<cv::Mat>& colors, const CameraSimSpec& spec,
                               core::Rng& rng) const {
  const int w = model_.width, h = model_.height;
  cv::Mat out(h, w, CV_8UC3);
  const float inv = 1.0f / static_cast<float>(colors.size());
  const double half_diag2 = 0.25 * (double(w) * w + double(h) * h);
  std::vector<float> gain_u(w);  // vignetting is separable in u and v up to the constant
  for (int u = 0; u < w; ++u)
    gain_u[u] = static_cast<float>((u - model_.cx) * (u - model_.cx) / half_diag2);
  const float scale = static_cast<float>(kGammaSize - 1);
  for (int v = 0; v < h; ++v) {
    auto* dst = out.ptr<cv::Vec3b>(v);
    const float dv2 = static_cast<float>((v - model_.cy) * (v - model_.cy) / half_diag2);
    for (int u = 0; u < w; ++u) {
      cv::Vec3f c = colors[0].at<cv::Vec3f>(v, u);
      for (std::size_t k = 1; k < colors.size(); ++k) c += colors[k].at<cv::Vec3f>(v, u);
      const float gain = (1.0f - static_cast<float>(spec.vignetting) * (gain_u[u] + dv2)) * inv;
      for (int ch = 0; ch < 3; ++ch) {
        const float lin = std::clamp(c[ch] * gain, 0.0f, 1.0f);
        const double value = gamma_[static_cast<int>(lin * scale + 0.5f)] +
                             spec.noise_std * gaussians_[rng.next_u64() & (kGaussians - 1)];
        dst[u][2 - ch] = static_cast<std::uint8_t>(std::clamp(value + 0.5, 0.0, 255.0));
      }
    }
  }
  return out;
}

}  // namespace ctxmap::sim
