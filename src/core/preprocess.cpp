#include "core/preprocess.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"
#include "core/random.h"

namespace grasp {

void PreprocessOptions::validate() const {
  require(std::isfinite(table_tolerance) && table_tolerance > 0 && table_tolerance < M_PI / 2,
          "preprocess table_tolerance must be in (0, π/2) radians");
  require(std::isfinite(table_epsilon) && table_epsilon > 0 && table_epsilon < 1,
          "preprocess table_epsilon must be in (0, 1) metres");
  require(neighbourhood_size >= 3 && neighbourhood_size <= 101,
          "preprocess neighbourhood_size must be in 3..101 pixels");
  require(table_neighbourhoods >= 1 && table_neighbourhoods <= 100000,
          "preprocess table_neighbourhoods must be in 1..100000");
  require(std::isfinite(table_stop_fraction) && table_stop_fraction > 0 && table_stop_fraction <= 1,
          "preprocess table_stop_fraction must be in (0, 1]");
  require(std::isfinite(cluster_distance) && cluster_distance > 0 && cluster_distance < 1,
          "preprocess cluster_distance must be in (0, 1) metres");
  require(cluster_gap >= 1 && cluster_gap <= 16, "preprocess cluster_gap must be in 1..16 pixels");
  require(std::isfinite(max_grasp_point_distance) && max_grasp_point_distance > 0,
          "preprocess max_grasp_point_distance must be positive");
  require(std::isfinite(iqr_step) && iqr_step > 0, "preprocess iqr_step must be positive");
  require(min_object_points >= 3, "preprocess min_object_points must be at least 3");
}

bool fit_plane(const Eigen::Vector3d& sum, const Eigen::Matrix3d& sum_outer, double count,
               Plane* plane) {
  if (count < 3) return false;
  const Eigen::Vector3d mean = sum / count;
  const Eigen::Matrix3d cov = sum_outer / count - mean * mean.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  if (es.info() != Eigen::Success) return false;
  // Collinear or coincident points: the two smallest spreads vanish.
  if (!(es.eigenvalues()(1) > 1e-12)) return false;
  plane->normal = es.eigenvectors().col(0).normalized();
  plane->offset = -plane->normal.dot(mean);
  return plane->normal.allFinite() && std::isfinite(plane->offset);
}

namespace {

// Pixels sampled on a regular grid for plane scoring: about `target` of the measured ones.
void sample_measured(const FrameView& f, uint32_t target, std::vector<uint32_t>& out) {
  out.clear();
  const size_t n = f.pixel_count();
  const uint32_t stride = std::max<uint32_t>(1, uint32_t(std::sqrt(double(n) / target)));
  for (uint32_t v = stride / 2; v < f.height(); v += stride)
    for (uint32_t u = stride / 2; u < f.width(); u += stride)
      if (is_measured(f.point(u, v))) out.push_back(v * f.width() + u);
}

Eigen::Vector3d point_d(const FrameView& f, uint32_t index) {
  const float* p = f.point(index % f.width(), index / f.width());
  return Eigen::Vector3d(p[0], p[1], p[2]);
}

// The support plane: neighbourhood fits scored by inliers on the sample. When `up` is given,
// only planes within the tolerance of it are candidates and the normal is turned to it.
bool find_plane(const FrameView& f, const Eigen::Vector3d* up, const PreprocessOptions& o,
                Rng& rng, PreprocessWorkspace& ws, Plane* best, uint32_t* tried) {
  sample_measured(f, 3000, ws.samples);
  const size_t ns = ws.samples.size();
  ws.sample_points.resize(ns);
  for (size_t i = 0; i < ns; ++i) ws.sample_points[i] = point_d(f, ws.samples[i]);
  *tried = 0;
  if (ns < 10) return false;
  const int half = int(o.neighbourhood_size / 2);
  const double cos_tol = std::cos(o.table_tolerance);
  const double eps = o.table_epsilon;
  size_t best_score = 0;
  for (uint32_t t = 0; t < o.table_neighbourhoods; ++t) {
    ++*tried;
    const uint32_t c = ws.samples[rng.below(uint32_t(ns))];
    const int uc = int(c % f.width()), vc = int(c / f.width());
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
    double count = 0;
    for (int v = std::max(0, vc - half); v <= std::min(int(f.height()) - 1, vc + half); ++v)
      for (int u = std::max(0, uc - half); u <= std::min(int(f.width()) - 1, uc + half); ++u) {
        const float* p = f.point(uint32_t(u), uint32_t(v));
        if (!is_measured(p)) continue;
        const Eigen::Vector3d q(p[0], p[1], p[2]);
        sum += q;
        outer += q * q.transpose();
        count += 1;
      }
    Plane cand;
    if (count < 6 || !fit_plane(sum, outer, count, &cand)) continue;
    if (up) {
      const double c_up = cand.normal.dot(*up);
      if (std::abs(c_up) < cos_tol) continue;  // not near-horizontal: a wall or a side face
      if (c_up < 0) {
        cand.normal = -cand.normal;
        cand.offset = -cand.offset;
      }
    }
    size_t score = 0;
    for (const Eigen::Vector3d& q : ws.sample_points)
      if (std::abs(cand.signed_distance(q)) < eps) ++score;
    if (score > best_score) {
      best_score = score;
      *best = cand;
      if (double(score) >= o.table_stop_fraction * double(ns)) break;
    }
  }
  if (best_score < 3) return false;
  // Refine by least squares over the sampled inliers; keep the refinement only if it still
  // satisfies the constraint.
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
  double count = 0;
  for (const Eigen::Vector3d& q : ws.sample_points) {
    if (std::abs(best->signed_distance(q)) < eps) {
      sum += q;
      outer += q * q.transpose();
      count += 1;
    }
  }
  Plane refined;
  if (fit_plane(sum, outer, count, &refined)) {
    if (refined.normal.dot(best->normal) < 0) {
      refined.normal = -refined.normal;
      refined.offset = -refined.offset;
    }
    if (!up || refined.normal.dot(*up) >= cos_tol) *best = refined;
  }
  return true;
}

// The working frame of a sensor-frame capture: z = plane normal towards the camera, x = the
// viewing direction projected on the plane, origin = the camera centre projected on it.
Eigen::Isometry3d implied_frame(Plane plane) {
  if (plane.offset < 0) {  // the camera (origin) must be on the positive side
    plane.normal = -plane.normal;
    plane.offset = -plane.offset;
  }
  const Eigen::Vector3d z = plane.normal;
  Eigen::Vector3d x = Eigen::Vector3d::UnitZ() - z * z.z();
  if (x.norm() < 1e-6) x = Eigen::Vector3d::UnitX() - z * z.x();
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d r;
  r.row(0) = x;
  r.row(1) = y;
  r.row(2) = z;
  const Eigen::Vector3d origin = -plane.offset * plane.normal;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = r;
  t.translation() = -r * origin;
  return t;
}

// Lower and upper quartile of v (reordered). Nearest-rank quartiles: the IQR rule's inputs.
void quartiles(std::vector<float>& v, float* q1, float* q3) {
  const size_t n = v.size();
  const size_t i1 = (n - 1) / 4, i3 = (3 * (n - 1)) / 4;
  std::nth_element(v.begin(), v.begin() + long(i1), v.end());
  *q1 = v[i1];
  std::nth_element(v.begin() + long(i1), v.begin() + long(i3), v.end());
  *q3 = v[i3];
}

}  // namespace

void preprocess(const FrameView& input, const Eigen::Vector3d* grasp_point,
                const PreprocessOptions& o, uint64_t seed, PreprocessWorkspace& ws,
                PreprocessResult& out) {
  o.validate();
  Rng rng(seed);
  const uint32_t w = input.width(), h = input.height();
  const size_t n = input.pixel_count();
  out.pixels.clear();
  out.points.clear();
  out.removed_table = out.removed_isolation = out.removed_outliers = 0;
  out.working_from_input = Eigen::Isometry3d::Identity();

  // The working frame: the input itself, or the sensor capture moved onto its table.
  FrameView f = input;
  Eigen::Vector3d gp = Eigen::Vector3d::Zero();
  if (grasp_point) gp = *grasp_point;
  if (input.coords() == Coords::kSensor) {
    Plane dominant;
    uint32_t tried = 0;
    if (!find_plane(input, nullptr, o, rng, ws, &dominant, &tried))
      fail(Status::kNoObject, "no dominant plane found in the sensor-frame capture (too few "
                              "measured points?)");
    out.working_from_input = implied_frame(dominant);
    const Eigen::Matrix3f r = out.working_from_input.linear().cast<float>();
    const Eigen::Vector3f t = out.working_from_input.translation().cast<float>();
    ws.transformed.resize(n);
    for (uint32_t v = 0; v < h; ++v) {
      const float* row = input.row(v);
      for (uint32_t u = 0; u < w; ++u) {
        const Eigen::Map<const Eigen::Vector3f> p(row + 3 * u);
        ws.transformed[size_t(v) * w + u] = r * p + t;  // NaN stays NaN
      }
    }
    f = FrameView(w, h, Coords::kBase, ws.transformed.data()->data(), 0);
    if (grasp_point) gp = out.working_from_input * gp;
  }

  // 1. Table.
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  if (!find_plane(f, &up, o, rng, ws, &out.table, &out.neighbourhoods_tried))
    fail(Status::kNoObject, "no support plane within " +
                                std::to_string(o.table_tolerance * 180 / M_PI) +
                                "° of up was found (too few measured points, or no table?)");
  // keep[i] for every pixel, and the above-table pixels in ascending order (`above`): the later
  // steps visit only those instead of scanning all n pixels again (profile: the repeated full
  // scans of keep[] were most of preprocessing's time).
  ws.keep.resize(n);
  ws.above.clear();
  uint32_t measured = 0, kept = 0;
  const Eigen::Vector3f nf = out.table.normal.cast<float>();
  const float off = float(out.table.offset), eps = float(o.table_epsilon);
  for (uint32_t v = 0; v < h; ++v) {
    const float* row = f.row(v);
    uint8_t* keep_row = ws.keep.data() + size_t(v) * w;
    for (uint32_t u = 0; u < w; ++u) {
      keep_row[u] = 0;
      const float* p = row + 3 * u;
      if (!is_measured(p)) continue;
      ++measured;
      const float d = nf[0] * p[0] + nf[1] * p[1] + nf[2] * p[2] + off;
      if (std::abs(d) < eps || (o.remove_below_table && d < 0)) continue;
      keep_row[u] = 1;
      ws.above.push_back(v * w + u);
      ++kept;
    }
  }
  out.measured = measured;
  out.removed_table = measured - kept;
  if (kept < o.min_object_points)
    fail(Status::kNoObject, "only " + std::to_string(kept) + " points are left above the table (" +
                                std::to_string(o.min_object_points) + " needed)");

  // 2. Isolation: the cluster of the point nearest p_g, or the largest cluster.
  const float cd2 = float(o.cluster_distance * o.cluster_distance);
  const int gap = int(o.cluster_gap);
  // keep[] from here: 0 not above the table, 1 above and not yet in a cluster, 2 in a cluster
  // (labels[] then holds which; it is read only for those pixels).
  ws.labels.resize(n);
  auto grow = [&](uint32_t start, int32_t label) -> uint32_t {
    ws.queue.clear();
    ws.queue.push_back(start);
    ws.keep[start] = 2;
    ws.labels[start] = label;
    uint32_t size = 0;
    for (size_t qi = 0; qi < ws.queue.size(); ++qi) {
      const uint32_t i = ws.queue[qi];
      ++size;
      const int u0 = int(i % w), v0 = int(i / w);
      const float* p = f.point(uint32_t(u0), uint32_t(v0));
      // 8 directions, 1..gap pixels away: bridges holes in the depth image.
      static const int du[8] = {1, 1, 0, -1, -1, -1, 0, 1}, dv[8] = {0, 1, 1, 1, 0, -1, -1, -1};
      for (int dir = 0; dir < 8; ++dir) {
        // The steps that stay inside the image (the walk stops at the border).
        int steps = gap;
        if (du[dir] > 0) steps = std::min(steps, int(w) - 1 - u0);
        if (du[dir] < 0) steps = std::min(steps, u0);
        if (dv[dir] > 0) steps = std::min(steps, int(h) - 1 - v0);
        if (dv[dir] < 0) steps = std::min(steps, v0);
        for (int step = 1; step <= steps; ++step) {
          const int u = u0 + du[dir] * step, v = v0 + dv[dir] * step;
          const uint32_t j = uint32_t(v) * w + uint32_t(u);
          if (ws.keep[j] != 1) continue;  // not above the table, or already in a cluster
          const float* q = f.point(uint32_t(u), uint32_t(v));
          const float dx = p[0] - q[0], dy = p[1] - q[1], dz = p[2] - q[2];
          if (dx * dx + dy * dy + dz * dz >= cd2 * float(step * step)) continue;
          ws.keep[j] = 2;
          ws.labels[j] = label;
          ws.queue.push_back(j);
        }
      }
    }
    return size;
  };
  int32_t chosen = 0;
  if (grasp_point) {
    // The nearest point may be a lone speckle: take the nearest point not yet in a cluster,
    // grow its cluster, and accept the first one large enough to be an object.
    const Eigen::Vector3f g = gp.cast<float>();
    for (int32_t label = 0;; ++label) {
      uint32_t nearest = 0;
      double best = INFINITY;
      for (uint32_t i : ws.above) {
        if (ws.keep[i] != 1) continue;
        const Eigen::Map<const Eigen::Vector3f> p(f.point(i % w, i / w));
        const double d2 = (p - g).squaredNorm();
        if (d2 < best) {
          best = d2;
          nearest = i;
        }
      }
      if (!(std::sqrt(best) <= o.max_grasp_point_distance))
        fail(Status::kNoObject, "no object of at least " + std::to_string(o.min_object_points) +
                                    " points lies within " +
                                    std::to_string(o.max_grasp_point_distance) +
                                    " m of the grasp point above the table");
      if (grow(nearest, label) >= o.min_object_points) {
        chosen = label;
        break;
      }
    }
  } else {
    uint32_t best_size = 0;
    int32_t next = 0;
    for (uint32_t i : ws.above) {
      if (ws.keep[i] != 1) continue;
      const uint32_t size = grow(i, next);
      if (size > best_size) {
        best_size = size;
        chosen = next;
      }
      ++next;
    }
  }
  // The chosen cluster's pixels, ascending (in place of `above`).
  size_t in_cluster = 0;
  for (uint32_t i : ws.above)
    if (ws.keep[i] == 2 && ws.labels[i] == chosen) ws.above[in_cluster++] = i;
    else ws.keep[i] = 0;
  ws.above.resize(in_cluster);
  out.removed_isolation = kept - uint32_t(in_cluster);

  // 3. IQR rule, per axis.
  float lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    ws.axis.clear();
    for (uint32_t i : ws.above) ws.axis.push_back(f.point(i % w, i / w)[a]);
    float q1, q3;
    quartiles(ws.axis, &q1, &q3);
    const float step = float(o.iqr_step) * (q3 - q1);
    lo[a] = q1 - step;
    hi[a] = q3 + step;
  }
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  uint32_t umin = w, vmin = h, umax = 0, vmax = 0;
  for (uint32_t i : ws.above) {
    const uint32_t u = i % w, v = i / w;
    const float* p = f.point(u, v);
    if (p[0] < lo[0] || p[0] > hi[0] || p[1] < lo[1] || p[1] > hi[1] || p[2] < lo[2] || p[2] > hi[2]) {
      ++out.removed_outliers;
      continue;
    }
    out.pixels.push_back(i);
    out.points.emplace_back(p[0], p[1], p[2]);
    sum += Eigen::Vector3d(p[0], p[1], p[2]);
    umin = std::min(umin, u);
    umax = std::max(umax, u);
    vmin = std::min(vmin, v);
    vmax = std::max(vmax, v);
  }
  if (out.points.size() < o.min_object_points)
    fail(Status::kNoObject, "only " + std::to_string(out.points.size()) +
                                " object points are left after outlier removal (" +
                                std::to_string(o.min_object_points) + " needed)");
  out.mean = sum / double(out.points.size());
  out.bbox[0] = umin;
  out.bbox[1] = vmin;
  out.bbox[2] = umax;
  out.bbox[3] = vmax;
}

}  // namespace grasp
