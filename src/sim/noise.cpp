#include "sim/noise.h"

#include <cmath>
#include <limits>

#include "core/error.h"
#include "sim/rng.h"

namespace grasp::sim {

namespace {
// The active-stereo preset's fitted values (noise_preset), chosen on five of the RealSense
// captures of data/ (blue_mug, cheezit, green_bowl, mustard, pepper) and checked on the other
// five (`scripts/sim_vs_real.py realsense`; docs/SIMULATOR.md, "Simulated vs real"):
//  - σ_d from the table noise: K = σ_z/z² = 4.75e-3 /m on the five (mean), σ_d = K f b with
//    f = 616 px, b = 0.05 m;
//  - grazing, edge and random dropout from the holes inside the objects' silhouettes and the
//    unmeasured bands right of and below them: a sweep of grazing_start 75–86°, mixed_pixel
//    0.3–1, edge_threshold 0.02–0.08 m and dropout 0–0.002 on the five, this the least summed
//    error (holes 1.4, right band 3.4, below band 11.0 points mean absolute);
//  - no dark dropout: the dark blue mug (median luminance 0.07) has as few holes (3.2 %) as
//    the white one (3.2 %) — the infrared pattern does not see the visible colour.
constexpr double kActiveSigmaDisparity = 0.137;
constexpr double kActiveGrazingStart = 82.0 * M_PI / 180.0;
constexpr double kActiveGrazingEnd = 88.0 * M_PI / 180.0;
constexpr double kActiveDropout = 0.001;
constexpr double kActiveEdgeThreshold = 0.04;
constexpr double kActiveMixedPixel = 0.9;
constexpr double kActiveSpeckle = 0.0002;
constexpr double kActiveDarkDropout = 0.0;
constexpr double kActiveDarkThreshold = 0.15;
}  // namespace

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
  require(model == NoiseModel::kPassiveStereo || model == NoiseModel::kActiveStereo,
          "noise model must be passive (0) or active (1) stereo");
  require(std::isfinite(disparity_step) && disparity_step >= 0 && disparity_step <= 16,
          "noise disparity_step must be in [0, 16] pixels");
  require(std::isfinite(depth_unit) && depth_unit >= 0 && depth_unit <= 0.1, "noise depth_unit must be in [0, 0.1] m");
  require(prob(dark_dropout), "noise dark_dropout must be a probability in [0, 1]");
  require(std::isfinite(dark_threshold) && dark_threshold > 0 && dark_threshold <= 1,
          "noise dark_threshold must be in (0, 1]");
}

NoiseParams noise_preset(const std::string& name) {
  NoiseParams n;
  if (name == "passive_stereo") return n;
  if (name == "active_stereo") {
    n.model = NoiseModel::kActiveStereo;
    n.sigma_disparity = kActiveSigmaDisparity;
    n.grazing_start = kActiveGrazingStart;
    n.grazing_end = kActiveGrazingEnd;
    n.dropout = kActiveDropout;
    n.edge_threshold = kActiveEdgeThreshold;
    n.mixed_pixel = kActiveMixedPixel;
    n.speckle = kActiveSpeckle;
    n.max_disparity = 0;          // no fixed band: the near limit is the camera's min_depth
    n.window_border = 2;
    n.disparity_step = 1.0 / 32;  // the D4xx's 5-bit sub-pixel disparity
    n.depth_unit = 0.001;         // its 16-bit depth in millimetres (the captures' depth.png)
    n.dark_dropout = kActiveDarkDropout;
    n.dark_threshold = kActiveDarkThreshold;
    return n;
  }
  fail(Status::kInvalidArgument, "no noise preset named \"" + name + "\" (there are: passive_stereo, active_stereo)");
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
  const bool active = noisy && noise->model == NoiseModel::kActiveStereo;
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
      if (n.max_disparity > 0 && ((!active && u < n.max_disparity) || fb / z > n.max_disparity)) continue;
      if (active && double(u) - fb / z < 0) continue;  // the match lies left of the right imager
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
      // 3. random dropout; the projector's pattern on dark surfaces.
      if (rng.uniform() < n.dropout) continue;
      if (active && n.dark_dropout > 0 && !ideal.rgb.empty()) {
        const uint8_t* c3 = &ideal.rgb[3 * i];
        const double lum = (0.299 * c3[0] + 0.587 * c3[1] + 0.114 * c3[2]) / 255.0;
        if (lum < n.dark_threshold && rng.uniform() < n.dark_dropout * (1 - lum / n.dark_threshold)) continue;
      }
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
          if (jump > n.edge_threshold && !active) {
            z += rng.uniform() * (z_other - z);
          } else {
            continue;
          }
        }
      }
      // 5. disparity noise, 7. rounded to the matcher's sub-pixel step.
      double d = fb / z + n.sigma_disparity * rng.fast_normal();
      if (n.disparity_step > 0) d = std::round(d / n.disparity_step) * n.disparity_step;
      if (!(d > 0)) continue;
      z = fb / d;
      // 6. speckle outliers.
      if (rng.uniform() < n.speckle) {
        const double s = rng.uniform(n.speckle_min, n.speckle_max);
        z += rng.uniform() < 0.5 ? -s : s;
      }
      if (n.depth_unit > 0) z = std::round(z / n.depth_unit) * n.depth_unit;  // 7.
      if (z < camera.min_depth || z > camera.max_depth) continue;
      out[i] = float(z);
    }
  }
}

}  // namespace grasp::sim
