#include "sim/noise.h"

#include <cmath>
#include <limits>

#include "core/error.h"
#include "sim/rng.h"

namespace grasp::sim {

void NoiseParams::validate() const {
  auto prob = [](double p) { return std::isfinite(p) && p >= 0 && p <= 1; };
  require(std::isfinite(sigma_disparity) && sigma_disparity >= 0, "noise sigma_disparity must be >= 0");
  require(std::isfinite(grazing_start) && std::isfinite(grazing_end) && grazing_start >= 0 &&
              grazing_end > grazing_start && grazing_end <= M_PI / 2,
          "noise grazing angles must satisfy 0 <= grazing_start < grazing_end <= π/2");
  require(prob(dropout), "noise dropout must be a probability in [0, 1]");
  require(std::isfinite(edge_threshold) && edge_threshold > 0, "noise edge_threshold must be > 0");
  require(prob(mixed_pixel), "noise mixed_pixel must be a probability in [0, 1]");
  require(prob(speckle), "noise speckle must be a probability in [0, 1]");
  require(std::isfinite(max_disparity) && max_disparity >= 0, "noise max_disparity must be >= 0");
  require(window_border <= 64, "noise window_border must be at most 64 pixels");
  require(std::isfinite(speckle_min) && std::isfinite(speckle_max) && speckle_min >= 0 && speckle_max >= speckle_min,
          "noise speckle range must satisfy 0 <= speckle_min <= speckle_max");
}

Camera right_camera(const Camera& left) {
  Camera r = left;
  r.pose = left.pose * Eigen::Translation3d(left.baseline, 0, 0);
  return r;
}

void measure_depth(const GeometryBuffer& ideal, const Camera& camera, const NoiseParams* noise, uint64_t seed,
                   float* out, const GeometryBuffer* right) {
  require(noise == nullptr || !noise->enabled || !noise->occlusion || right != nullptr,
          "occlusion needs the right camera's depth");
  const uint32_t W = ideal.width, H = ideal.height;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const bool noisy = noise != nullptr && noise->enabled;
  const double fb = camera.fx * camera.baseline;
  const double cos_start = noisy ? std::cos(noise->grazing_start) : 0;
  for (uint32_t v = 0; v < H; ++v) {
    for (uint32_t u = 0; u < W; ++u) {
      const size_t i = size_t(v) * W + u;
      out[i] = nan;  // until measured
      double z = ideal.depth[i];
      if (!std::isfinite(z) || z < camera.min_depth || z > camera.max_depth) continue;
      if (!noisy) {
        out[i] = float(z);
        continue;
      }
      const NoiseParams& n = *noise;
      // 1. the matcher's search range and window.
      const uint32_t b = n.window_border;
      if (u < b || v < b || u + b >= W || v + b >= H) continue;
      if (n.max_disparity > 0 && (u < n.max_disparity || fb / z > n.max_disparity)) continue;
      if (n.occlusion) {
        // The point seen by the right camera: same row, shifted by the disparity; visible
        // when nothing there is nearer than it (1 % or 2 mm slack for rasterisation).
        const double ur = u - fb / z;
        const long ui = std::lround(ur);
        if (ui < 0 || ui >= long(W)) continue;
        const double zr = right->depth[size_t(v) * W + size_t(ui)];
        if (zr < z - std::max(0.002, 0.01 * z)) continue;
      }
      SplitMix rng(derive_seed(seed, i));
      // 2. grazing angles.
      const double c = ideal.cos_incidence[i];
      if (c < cos_start) {
        const double theta = std::acos(std::min(1.0, double(c)));
        const double p = (theta - n.grazing_start) / (n.grazing_end - n.grazing_start);
        if (rng.uniform() < p) continue;
      }
      // 3. random dropout.
      if (rng.uniform() < n.dropout) continue;
      // 4. mixed pixels at depth discontinuities.
      double jump = 0, z_other = z;
      bool next_to_nothing = false;
      const int du[4] = {-1, 1, 0, 0}, dv[4] = {0, 0, -1, 1};
      for (int k = 0; k < 4; ++k) {
        const int uu = int(u) + du[k], vv = int(v) + dv[k];
        if (uu < 0 || vv < 0 || uu >= int(W) || vv >= int(H)) continue;
        const double zn = ideal.depth[size_t(vv) * W + uu];
        if (!std::isfinite(zn)) {
          next_to_nothing = true;
        } else if (std::abs(zn - z) > jump) {
          jump = std::abs(zn - z);
          z_other = zn;
        }
      }
      if (jump > n.edge_threshold || next_to_nothing) {
        if (rng.uniform() < n.mixed_pixel) {
          if (jump > n.edge_threshold) {
            z += rng.uniform() * (z_other - z);
          } else {
            continue;
          }
        }
      }
      // 5. disparity noise.
      const double d = fb / z + n.sigma_disparity * rng.fast_normal();
      if (!(d > 0)) continue;
      z = fb / d;
      // 6. speckle outliers.
      if (rng.uniform() < n.speckle) {
        const double s = rng.uniform(n.speckle_min, n.speckle_max);
        z += rng.uniform() < 0.5 ? -s : s;
      }
      if (z < camera.min_depth || z > camera.max_depth) continue;
      out[i] = float(z);
    }
  }
}

}  // namespace grasp::sim
