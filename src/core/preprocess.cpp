#include "core/preprocess.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <optional>
#include <string>
#if defined(__SSE2__)
#include <emmintrin.h>
#include <xmmintrin.h>
#endif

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
  require(std::isfinite(concavity_angle) && concavity_angle >= 0 && concavity_angle < M_PI,
          "preprocess concavity_angle must be in [0, π) radians (0: no cut)");
  require(normal_radius >= 1 && normal_radius <= 16, "preprocess normal_radius must be in 1..16 pixels");
  require(std::isfinite(max_grasp_point_distance) && max_grasp_point_distance > 0,
          "preprocess max_grasp_point_distance must be positive");
  require(std::isfinite(iqr_step) && iqr_step > 0, "preprocess iqr_step must be positive");
  require(min_object_points >= 3, "preprocess min_object_points must be at least 3");
  require(std::isfinite(min_object_height) && min_object_height >= 0 && min_object_height < 1,
          "preprocess min_object_height must be in [0, 1) metres");
  require(min_object_pixels >= 1 && min_object_pixels <= kMaxFrameSide,
          "preprocess min_object_pixels must be in 1..8192 (GRASP_MAX_FRAME_SIDE)");
  static_assert(kMaxFrameSide == 8192, "the message above names the limit");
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

// The points preprocessing works in: the input's own, or (sensor-frame input, once `move` was
// called) the input's moved into the working frame by a rigid transform. Points are moved
// where they are needed, not for the whole frame first.
class WorkingPoints {
 public:
  explicit WorkingPoints(const FrameRef& input) : input_(input) {}
  void move(const Eigen::Isometry3d& working_from_input) {
    moved_ = true;
    r_ = working_from_input.linear().cast<float>();
    t_ = working_from_input.translation().cast<float>();
  }
  bool moved() const { return moved_; }
  // The working-frame point of input point p (NaN stays NaN).
  Eigen::Vector3f at(const float* p) const {
    const Eigen::Map<const Eigen::Vector3f> q(p);
    if (!moved_) return q;
    return r_ * q + t_;
  }
  Eigen::Vector3f at(uint32_t u, uint32_t v) const { return at(input_.point(u, v)); }
  const FrameRef& input() const { return input_; }

 private:
  const FrameRef& input_;
  bool moved_ = false;
  Eigen::Matrix3f r_ = Eigen::Matrix3f::Identity();
  Eigen::Vector3f t_ = Eigen::Vector3f::Zero();
};

bool is_measured(const Eigen::Vector3f& p) { return grasp::is_measured(p.data()); }

// Pixels sampled on a regular grid for plane scoring: about `target` of the measured ones.
void sample_measured(const WorkingPoints& wp, uint32_t target, std::vector<uint32_t>& out) {
  const FrameRef& f = wp.input();
  out.clear();
  const size_t n = f.pixel_count();
  const uint32_t stride = std::max<uint32_t>(1, uint32_t(std::sqrt(double(n) / target)));
  for (uint32_t v = stride / 2; v < f.height(); v += stride)
    for (uint32_t u = stride / 2; u < f.width(); u += stride)
      if (is_measured(wp.at(u, v))) out.push_back(v * f.width() + u);
}

// The support plane: neighbourhood fits scored by inliers on the sample. When `up` is given,
// only planes within the tolerance of it are candidates and the normal is turned to it.
bool find_plane(const WorkingPoints& wp, const Eigen::Vector3d* up, const PreprocessOptions& o,
                Rng& rng, PreprocessWorkspace& ws, Plane* best, uint32_t* tried) {
  const FrameRef& f = wp.input();
  sample_measured(wp, 3000, ws.samples);
  const size_t ns = ws.samples.size();
  ws.sample_xyz.resize(3 * ns);
  double* const sx = ws.sample_xyz.data();
  double* const sy = sx + ns;
  double* const sz = sy + ns;
  for (size_t i = 0; i < ns; ++i) {
    const Eigen::Vector3f p = wp.at(ws.samples[i] % f.width(), ws.samples[i] / f.width());
    sx[i] = p.x();
    sy[i] = p.y();
    sz[i] = p.z();
  }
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
    // Σq and Σqqᵀ: the six distinct products only (qᵢqⱼ = qⱼqᵢ exactly, so the matrix is the
    // one q * q.transpose() would accumulate).
    double s[3] = {0, 0, 0}, xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0;
    double count = 0;
    for (int v = std::max(0, vc - half); v <= std::min(int(f.height()) - 1, vc + half); ++v)
      for (int u = std::max(0, uc - half); u <= std::min(int(f.width()) - 1, uc + half); ++u) {
        const Eigen::Vector3f p = wp.at(uint32_t(u), uint32_t(v));
        if (!is_measured(p)) continue;
        const double x = p.x(), y = p.y(), z = p.z();
        s[0] += x;
        s[1] += y;
        s[2] += z;
        xx += x * x;
        xy += x * y;
        xz += x * z;
        yy += y * y;
        yz += y * z;
        zz += z * z;
        count += 1;
      }
    const Eigen::Vector3d sum(s[0], s[1], s[2]);
    Eigen::Matrix3d outer;
    outer << xx, xy, xz, xy, yy, yz, xz, yz, zz;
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
    // Inliers on the sample, in blocks; a candidate stops as soon as it can no longer beat the
    // best (it would be rejected anyway). Structure of arrays so the distance loop vectorises;
    // the sum is grouped as Eigen's Vector3d::dot groups it ((n₀x + n₁y) + n₂z), so the
    // scores are those of Plane::signed_distance.
    const double n0 = cand.normal.x(), n1 = cand.normal.y(), n2 = cand.normal.z(), d0 = cand.offset;
    size_t score = 0;
    for (size_t b = 0; b < ns && score + (ns - b) > best_score; b += 256) {
      const size_t e = std::min(ns, b + 256);
      double in = 0;  // a count (exact in any order); a double so that GCC vectorises the loop
      for (size_t i = b; i < e; ++i) in += std::abs(((n0 * sx[i] + n1 * sy[i]) + n2 * sz[i]) + d0) < eps ? 1.0 : 0.0;
      score += size_t(in);
    }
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
  for (size_t i = 0; i < ns; ++i) {
    const Eigen::Vector3d q(sx[i], sy[i], sz[i]);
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

// The table test of one row, on the input's points: per pixel 0 unmeasured, 1 table (or below
// it), 2 kept, 3 undecided (|d| within band_base + band_scale |p|₁ of ε, or |p|₁ ≥ 1e18: the
// caller decides exactly). d = n · p + off is evaluated as off_table evaluates it.
struct RowTableTest {
  float n[3] = {0, 0, 1};
  float off = 0, eps = 0;
  float band_base = 0, band_scale = 0;  // 0, 0: the test is exact (undecided only at |d| = ε)
  bool below = true;                     // points below the plane are table
};

inline uint32_t code_pixel(const float* p, const RowTableTest& t) {
  if (!grasp::is_measured(p)) return 0;
  const float x = p[0], y = p[1], z = p[2];
  const float d = t.n[0] * x + t.n[1] * y + t.n[2] * z + t.off;
  const float a = std::abs(d);
  const float l1 = std::abs(x) + std::abs(y) + std::abs(z);
  if (!(std::abs(a - t.eps) > t.band_base + t.band_scale * l1 && l1 < 1e18f)) return 3;
  return a >= t.eps && !(t.below && d < 0) ? 2 : 1;
}

// Codes the pixels of a row; appends (u << 2 | code) for codes 2 and 3 to `out`, returns the
// number of measured pixels. With SSE2, four points at a time: the same IEEE operations in the
// same order as code_pixel, lane by lane (profile: the table pass is a third of
// preprocessing; GCC's own vectorisation of the stride-3 loop was slower than scalar code).
uint32_t code_row(const float* p, uint32_t w, const RowTableTest& t, std::vector<uint32_t>& out) {
  out.clear();
  uint32_t measured = 0, u = 0;
#if defined(__SSE2__)
  const __m128 n0 = _mm_set1_ps(t.n[0]), n1 = _mm_set1_ps(t.n[1]), n2 = _mm_set1_ps(t.n[2]);
  const __m128 off = _mm_set1_ps(t.off), eps = _mm_set1_ps(t.eps);
  const __m128 band_base = _mm_set1_ps(t.band_base), band_scale = _mm_set1_ps(t.band_scale);
  const __m128 huge = _mm_set1_ps(1e18f), zero = _mm_setzero_ps();
  const __m128 below = _mm_castsi128_ps(_mm_set1_epi32(t.below ? -1 : 0));
  const __m128 abs_mask = _mm_castsi128_ps(_mm_set1_epi32(0x7fffffff));
  const __m128i exponent = _mm_set1_epi32(0x7f800000);
  auto non_finite = [&](__m128 v) {
    return _mm_cmpeq_epi32(_mm_and_si128(_mm_castps_si128(v), exponent), exponent);
  };
  // Four-float loads at each point: the last one reads p[3u + 12], inside the row while u + 5 ≤ w.
  for (; u + 5 <= w; u += 4) {
    const float* q = p + 3 * size_t(u);
    __m128 x = _mm_loadu_ps(q), y = _mm_loadu_ps(q + 3), z = _mm_loadu_ps(q + 6), rest = _mm_loadu_ps(q + 9);
    _MM_TRANSPOSE4_PS(x, y, z, rest);
    const __m128i bad = _mm_or_si128(_mm_or_si128(non_finite(x), non_finite(y)), non_finite(z));
    const int finite = ~_mm_movemask_ps(_mm_castsi128_ps(bad)) & 15;
    if (!finite) continue;
    const __m128 d = _mm_add_ps(_mm_add_ps(_mm_add_ps(_mm_mul_ps(n0, x), _mm_mul_ps(n1, y)), _mm_mul_ps(n2, z)), off);
    const __m128 a = _mm_and_ps(d, abs_mask);
    const __m128 l1 = _mm_add_ps(_mm_add_ps(_mm_and_ps(x, abs_mask), _mm_and_ps(y, abs_mask)), _mm_and_ps(z, abs_mask));
    const __m128 band = _mm_add_ps(band_base, _mm_mul_ps(band_scale, l1));
    const __m128 decided = _mm_and_ps(_mm_cmpgt_ps(_mm_and_ps(_mm_sub_ps(a, eps), abs_mask), band), _mm_cmplt_ps(l1, huge));
    const __m128 keep = _mm_andnot_ps(_mm_and_ps(below, _mm_cmplt_ps(d, zero)), _mm_cmpge_ps(a, eps));
    const int dec = _mm_movemask_ps(decided), kept = _mm_movemask_ps(keep);
    static const uint8_t bits[16] = {0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4};
    measured += bits[finite];
    int interesting = finite & (~dec | kept) & 15;  // undecided, or decided and kept
    while (interesting) {
      const int k = __builtin_ctz(unsigned(interesting));
      interesting &= interesting - 1;
      out.push_back((u + uint32_t(k)) << 2 | ((dec >> k & 1) ? 2u : 3u));
    }
  }
#endif
  for (; u < w; ++u) {
    const uint32_t c = code_pixel(p + 3 * size_t(u), t);
    measured += c != 0;
    if (c >= 2) out.push_back(u << 2 | c);
  }
  return measured;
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

// The share of the object box's outline on the image border (PreprocessResult::truncated).
void measure_truncation(uint32_t w, uint32_t h, PreprocessResult& out) {
  const double bw = double(out.bbox[2] - out.bbox[0] + 1), bh = double(out.bbox[3] - out.bbox[1] + 1);
  const double on_border = bh * (int(out.bbox[0] == 0) + int(out.bbox[2] + 1 == w)) +
                           bw * (int(out.bbox[1] == 0) + int(out.bbox[3] + 1 == h));
  out.border_fraction = on_border / (2 * (bw + bh));
  out.truncated = on_border > 0;
}

// The highest of `points` above `table`, metres.
double height_above(const Plane& table, const std::vector<Eigen::Vector3f>& points) {
  double height = 0;
  for (const Eigen::Vector3f& p : points) height = std::max(height, table.signed_distance(p.cast<double>()));
  return height;
}

// The smallest object (PreprocessOptions::min_object_*): a smaller one is no object.
void require_object_size(const PreprocessOptions& o, const PreprocessResult& out) {
  const uint32_t bw = out.bbox[2] - out.bbox[0] + 1, bh = out.bbox[3] - out.bbox[1] + 1;
  if (out.height >= o.min_object_height && std::min(bw, bh) >= o.min_object_pixels) return;
  char text[256];
  std::snprintf(text, sizeof text,
                "the object found is too small to be one: %zu points in a %ux%u pixel box, %.3f m above "
                "the table (an object needs %u points, %u pixels each way and %.3f m)",
                out.points.size(), bw, bh, out.height, o.min_object_points, o.min_object_pixels,
                o.min_object_height);
  fail(Status::kNoObject, text);
}

}  // namespace

FrameRef remove_table(const FrameRef& input, const PreprocessOptions& o, Rng& rng, PreprocessWorkspace& ws,
                       PreprocessResult& out) {
  const uint32_t w = input.width(), h = input.height();
  const size_t n = input.pixel_count();
  // The working frame: the input itself, or the sensor capture moved onto its table.
  WorkingPoints wp(input);
  if (input.coords() == Coords::kSensor) {
    Plane dominant;
    uint32_t tried = 0;
    if (!find_plane(wp, nullptr, o, rng, ws, &dominant, &tried))
      fail(Status::kNoObject, "no dominant plane found in the sensor-frame capture (too few "
                              "measured points?)");
    out.working_from_input = implied_frame(dominant);
    wp.move(out.working_from_input);
    // 1. Table: the dominant plane itself, moved into the working frame (whose z is its
    // normal, so it is z = 0 there). A second search constrained to within the tolerance of
    // that up found the same plane again, at a third of preprocessing's plane-search time
    // (perf on the PCL stereo mug: find_plane 20 % of the samples for the two searches).
    const Eigen::Isometry3d& wfi = out.working_from_input;
    out.table.normal = wfi.linear() * dominant.normal;
    out.table.offset = dominant.offset - out.table.normal.dot(wfi.translation());
    if (out.table.normal.z() < 0) {
      out.table.normal = -out.table.normal;
      out.table.offset = -out.table.offset;
    }
    out.neighbourhoods_tried = tried;
  } else {
    // 1. Table.
    const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
    if (!find_plane(wp, &up, o, rng, ws, &out.table, &out.neighbourhoods_tried))
      fail(Status::kNoObject, "no support plane within " +
                                  std::to_string(o.table_tolerance * 180 / M_PI) +
                                  "° of up was found (too few measured points, or no table?)");
  }
  // keep[i] for every pixel, and the above-table pixels in ascending order (`above`): the later
  // steps visit only those instead of scanning all n pixels again (profile: the repeated full
  // scans of keep[] were most of preprocessing's time).
  ws.keep.resize(n);
  ws.above.clear();
  uint32_t measured = 0, kept = 0;
  const Eigen::Vector3f nf = out.table.normal.cast<float>();
  const float off = float(out.table.offset), eps = float(o.table_epsilon);
  // The table test of a working-frame point q: true when q is kept (not table, not below it).
  auto off_table = [&](const float* q) {
    const float d = nf[0] * q[0] + nf[1] * q[1] + nf[2] * q[2] + off;
    return !(std::abs(d) < eps || (o.remove_below_table && d < 0));
  };
  // Each row is coded by code_row (four points at a time), then its kept and undecided pixels
  // are collected. Base-frame input: the test is exactly off_table. Sensor input: the
  // plane is tested in input coordinates (d_in = n_in · p + off_in) — instead of moving all n
  // points into the working frame first and testing them there (profile: that doubled the
  // work) — and only the kept points are moved. Where the two tests could disagree, the pixel
  // is left undecided and off_table decides on the moved point, which is what the whole-frame
  // transform gave bit for bit: both are float evaluations of one exact distance and differ by
  // less than ~25 u (|p|₁ + |t|₁ + |off| + |off_in|) (u = 2⁻²⁴; unit normals, rotation entries
  // ≤ 1), so outside a band of 128 u (|p|₁ + ...) around ε the input-side test gives the same
  // answer. The result is therefore the same as moving every point.
  RowTableTest test;
  test.eps = eps;
  test.below = o.remove_below_table;
  if (!wp.moved()) {
    for (int k = 0; k < 3; ++k) test.n[k] = nf[k];
    test.off = off;
  } else {
    const Eigen::Isometry3d& wfi = out.working_from_input;
    const Eigen::Vector3d n_in = wfi.linear().transpose() * out.table.normal;
    const double off_in = out.table.offset + out.table.normal.dot(wfi.translation());
    for (int k = 0; k < 3; ++k) test.n[k] = float(n_in[k]);
    test.off = float(off_in);
    test.band_scale = 128.f * (FLT_EPSILON / 2);
    test.band_base =
        test.band_scale * float(wfi.translation().lpNorm<1>() + std::abs(out.table.offset) + std::abs(off_in));
    ws.transformed.resize(n);  // written only at kept pixels: the later steps read no others
  }
  Eigen::Vector3f* const moved = wp.moved() ? ws.transformed.data() : nullptr;
  ws.row_candidates.reserve(w);
  std::memset(ws.keep.data(), 0, n);
  for (uint32_t v = 0; v < h; ++v) {
    const float* row = input.row(v);
    uint8_t* keep_row = ws.keep.data() + size_t(v) * w;
    measured += code_row(row, w, test, ws.row_candidates);
    for (const uint32_t uc : ws.row_candidates) {
      const uint32_t u = uc >> 2;
      const float* p = row + 3 * u;
      const Eigen::Vector3f q = wp.at(p);
      if ((uc & 3) == 3) {  // undecided: the test on the working-frame point decides
        if (!is_measured(q)) {  // moved out of float range
          --measured;
          continue;
        }
        if (!off_table(q.data())) continue;
      }
      if (moved) moved[size_t(v) * w + u] = q;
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
  return moved ? FrameRef(w, h, Coords::kBase, moved->data(), 0) : input;

}

// The concavity cut's geometry (PreprocessOptions::concavity_angle), evaluated lazily: a pixel's
// normal and whether it lies on a fold are computed when region growing first reaches it.
class Folds {
 public:
  Folds(const FrameRef& f, const PreprocessOptions& o, PreprocessWorkspace& ws)
      : f_(f), w_(int(f.width())), h_(int(f.height())), r_(int(o.normal_radius)),
        reach2_(float(o.cluster_distance * o.cluster_distance) * float(o.normal_radius * o.normal_radius)),
        cos_cut_(float(std::cos(o.concavity_angle))), keep_(ws.keep.data()), ws_(ws) {
    ws.normals.resize(3 * f.pixel_count());
    ws.normal_known.assign(f.pixel_count(), 0);
    ws.folds.clear();
    // Which way the normals face: the grid's tangents give tv × tu towards a camera whose
    // rows run down and columns right; a frame stored otherwise (mirrored) turns them away.
    // The camera looks down at the objects, so their normals face up on the whole: decided on
    // up to 256 above-table pixels spread over the frame.
    double up = 0;
    const size_t step = std::max<size_t>(1, ws.above.size() / 256);
    for (size_t k = 0; k < ws.above.size(); k += step) up += tangent_normal(ws.above[k]).z();
    sign_ = up < 0 ? -1.f : 1.f;
  }

  // True when pixel i (above the table) lies on a concave fold sharper than the cut: the
  // normals r pixels either side of it, along its row, column or a diagonal, both above the
  // table and within reach of each other, differ by more than the angle and turn towards each
  // other ((n_a − n_b) · (p_a − p_b) < 0). A fold pixel is marked (keep 3: in no cluster) and
  // listed in ws.folds.
  bool fold(uint32_t i) {
    static const int du[4] = {1, 0, 1, 1}, dv[4] = {0, 1, 1, -1};
    const int u = int(i % uint32_t(w_)), v = int(i / uint32_t(w_));
    for (int d = 0; d < 4; ++d) {
      const int ua = u - r_ * du[d], va = v - r_ * dv[d], ub = u + r_ * du[d], vb = v + r_ * dv[d];
      if (!above(ua, va) || !above(ub, vb)) continue;
      const float *pa = f_.point(uint32_t(ua), uint32_t(va)), *pb = f_.point(uint32_t(ub), uint32_t(vb));
      const float dx = pa[0] - pb[0], dy = pa[1] - pb[1], dz = pa[2] - pb[2];
      if (dx * dx + dy * dy + dz * dz >= 4 * reach2_) continue;  // another surface, not a fold
      const float* na = normal(uint32_t(va * w_ + ua));
      const float* nb = normal(uint32_t(vb * w_ + ub));
      const float cos_nn = na[0] * nb[0] + na[1] * nb[1] + na[2] * nb[2];
      const float convexity = (na[0] - nb[0]) * dx + (na[1] - nb[1]) * dy + (na[2] - nb[2]) * dz;
      if (cos_nn < cos_cut_ && convexity < 0) {
        keep_[i] = 3;
        ws_.folds.push_back(i);
        return true;
      }
    }
    return false;
  }

 private:
  bool above(int u, int v) const { return u >= 0 && v >= 0 && u < w_ && v < h_ && keep_[size_t(v) * size_t(w_) + size_t(u)]; }

  // The unnormalised normal tv × tu of pixel i: central differences r pixels either side
  // along the row (tu) and the column (tv); a side that is not above the table, or farther
  // from the pixel than cluster_distance per pixel (another surface), is the pixel itself.
  Eigen::Vector3f tangent_normal(uint32_t i) const {
    const int u = int(i % uint32_t(w_)), v = int(i / uint32_t(w_));
    const Eigen::Map<const Eigen::Vector3f> p(f_.point(uint32_t(u), uint32_t(v)));
    auto side = [&](int uu, int vv) -> Eigen::Vector3f {
      if (!above(uu, vv)) return p;
      const Eigen::Map<const Eigen::Vector3f> q(f_.point(uint32_t(uu), uint32_t(vv)));
      return (q - p).squaredNorm() < reach2_ ? Eigen::Vector3f(q) : Eigen::Vector3f(p);
    };
    const Eigen::Vector3f tu = side(u + r_, v) - side(u - r_, v), tv = side(u, v + r_) - side(u, v - r_);
    return tv.cross(tu);
  }

  // The unit normal of pixel i, facing the camera; (0, 0, 0) where no tangent is usable (no
  // fold is found against it).
  const float* normal(uint32_t i) {
    float* n = ws_.normals.data() + 3 * size_t(i);
    if (!ws_.normal_known[i]) {
      Eigen::Vector3f t = tangent_normal(i);
      const float norm = t.norm();
      t = norm > 0 ? Eigen::Vector3f(t * (sign_ / norm)) : Eigen::Vector3f::Zero();
      std::copy(t.data(), t.data() + 3, n);
      ws_.normal_known[i] = 1;
    }
    return n;
  }

  const FrameRef& f_;
  const int w_, h_, r_;
  const float reach2_, cos_cut_;
  uint8_t* const keep_;
  PreprocessWorkspace& ws_;
  float sign_ = 1;
};

// Gives cluster `chosen` the fold pixels on its side of a seam: those reached from it through
// fold pixels (keep 3) in at most normal_radius steps, about half the seam's band (the other
// half is the neighbour's), each step to one of the 8 neighbours nearer than cluster_distance.
// Fold speckles inside the object (noise, a sharp inner corner) are filled the same way.
void take_back_folds(const FrameRef& f, const PreprocessOptions& o, int32_t chosen, PreprocessWorkspace& ws) {
  const int w = int(f.width()), h = int(f.height());
  const float cd2 = float(o.cluster_distance * o.cluster_distance);
  uint8_t* keep = ws.keep.data();
  int32_t* labels = ws.labels.data();
  static const int du[8] = {1, 1, 0, -1, -1, -1, 0, 1}, dv[8] = {0, 1, 1, 1, 0, -1, -1, -1};
  auto near = [&](uint32_t a, uint32_t b) {
    const float *p = f.point(a % uint32_t(w), a / uint32_t(w)), *q = f.point(b % uint32_t(w), b / uint32_t(w));
    const float dx = p[0] - q[0], dy = p[1] - q[1], dz = p[2] - q[2];
    return dx * dx + dy * dy + dz * dz < cd2;
  };
  // Calls visit(j) for pixel i's neighbours j (8 directions, inside the image) while it
  // returns true.
  auto neighbours = [&](uint32_t i, auto visit) {
    const int u = int(i % uint32_t(w)), v = int(i / uint32_t(w));
    for (int d = 0; d < 8; ++d) {
      const int uu = u + du[d], vv = v + dv[d];
      if (uu >= 0 && vv >= 0 && uu < w && vv < h && !visit(uint32_t(vv * w + uu))) return;
    }
  };
  // Breadth first from the fold pixels next to the cluster; the queue holds (pixel, steps).
  ws.queue.clear();
  auto take = [&](uint32_t j, uint32_t steps) {
    keep[j] = 2;
    labels[j] = chosen;
    ws.queue.push_back(j);
    ws.queue.push_back(steps);
  };
  for (const uint32_t i : ws.folds)
    neighbours(i, [&](uint32_t j) {
      if (!(keep[j] == 2 && labels[j] == chosen && near(i, j))) return true;
      take(i, 1);
      return false;
    });
  for (size_t qi = 0; qi < ws.queue.size(); qi += 2) {
    const uint32_t i = ws.queue[qi], steps = ws.queue[qi + 1];
    if (steps >= o.normal_radius) continue;
    neighbours(i, [&](uint32_t j) {
      if (keep[j] == 3 && near(i, j)) take(j, steps + 1);
      return true;
    });
  }
}

void isolate_object(const FrameRef& f, const Eigen::Vector3d* grasp_point, const PreprocessOptions& o,
                    PreprocessWorkspace& ws, PreprocessResult& out) {
  const uint32_t w = f.width(), h = f.height();
  const size_t n = f.pixel_count();
  const float cd2 = float(o.cluster_distance * o.cluster_distance);
  const int gap = int(o.cluster_gap);
  // keep[] from here: 0 not above the table, 1 above and not yet in a cluster, 2 in a cluster
  // (labels[] then holds which; it is read only for those pixels), 3 on a fold (the concavity
  // cut: in no cluster).
  ws.labels.resize(n);
  // 8 directions, 1..gap pixels away: bridges holes in the depth image. Per direction the
  // step in keep[] / labels[] and in the frame's floats, and per step the squared distance
  // limit (cd² · step²).
  static const int du[8] = {1, 1, 0, -1, -1, -1, 0, 1}, dv[8] = {0, 1, 1, 1, 0, -1, -1, -1};
  const ptrdiff_t row_floats = ptrdiff_t(f.xyz_stride() / sizeof(float));
  ptrdiff_t dj[8], dq[8];
  for (int dir = 0; dir < 8; ++dir) {
    dj[dir] = ptrdiff_t(dv[dir]) * ptrdiff_t(w) + du[dir];
    dq[dir] = ptrdiff_t(dv[dir]) * row_floats + 3 * du[dir];
  }
  float limit[17];
  for (int step = 0; step <= gap; ++step) limit[step] = cd2 * float(step * step);
  uint8_t* const keep = ws.keep.data();
  int32_t* const labels = ws.labels.data();
  // A cluster holds at most the `kept` above-table pixels: the queue is an array of that size
  // (no capacity checks while growing).
  const uint32_t kept = uint32_t(ws.above.size());
  std::optional<Folds> cut;
  if (o.concavity_angle > 0) cut.emplace(f, o, ws);
  ws.queue.resize(kept);
  uint32_t* const queue = ws.queue.data();
  auto grow = [&](uint32_t start, int32_t label) -> uint32_t {
    if (cut && cut->fold(start)) return 0;
    size_t tail = 0;
    queue[tail++] = start;
    keep[start] = 2;
    labels[start] = label;
    for (size_t qi = 0; qi < tail; ++qi) {
      const uint32_t i = queue[qi];
      const int u0 = int(i % w), v0 = int(i / w);
      const float* p = f.point(uint32_t(u0), uint32_t(v0));
      const float px = p[0], py = p[1], pz = p[2];  // locals: keep[] stores may alias anything
      // Joins pixel j, `step` steps away at q, when it is free and close enough.
      auto visit = [&](ptrdiff_t j, const float* q, int step) {
        if (keep[j] != 1) return;  // not above the table, or already in a cluster
        const float dx = px - q[0], dy = py - q[1], dz = pz - q[2];
        if (dx * dx + dy * dy + dz * dz >= limit[step]) return;
        if (cut && cut->fold(uint32_t(j))) return;
        keep[j] = 2;
        labels[j] = label;
        queue[tail++] = uint32_t(j);
      };
      // Away from the border every direction takes all `gap` steps; for the default gap the
      // walk has a constant length and unrolls. Same directions and steps in the same order.
      const bool inside = u0 >= gap && v0 >= gap && u0 + gap < int(w) && v0 + gap < int(h);
      if (inside && gap == 4) {
        for (int dir = 0; dir < 8; ++dir) {
          const ptrdiff_t step_j = dj[dir], step_q = dq[dir];
#pragma GCC unroll 4
          for (int step = 1; step <= 4; ++step) visit(ptrdiff_t(i) + step * step_j, p + step * step_q, step);
        }
        continue;
      }
      for (int dir = 0; dir < 8; ++dir) {
        // The steps that stay inside the image (the walk stops at the border).
        int steps = gap;
        if (!inside) {
          if (du[dir] > 0) steps = std::min(steps, int(w) - 1 - u0);
          if (du[dir] < 0) steps = std::min(steps, u0);
          if (dv[dir] > 0) steps = std::min(steps, int(h) - 1 - v0);
          if (dv[dir] < 0) steps = std::min(steps, v0);
        }
        const ptrdiff_t step_j = dj[dir], step_q = dq[dir];
        for (int step = 1; step <= steps; ++step) visit(ptrdiff_t(i) + step * step_j, p + step * step_q, step);
      }
    }
    return uint32_t(tail);
  };
  int32_t chosen = 0;
  if (grasp_point) {
    // The nearest point may be a lone speckle: take the nearest point not yet in a cluster,
    // grow its cluster, and accept the first one large enough to be an object.
    const Eigen::Vector3f g = grasp_point->cast<float>();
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
  if (cut) take_back_folds(f, o, chosen, ws);
  // The chosen cluster's pixels, ascending (in place of `above`).
  size_t in_cluster = 0;
  for (uint32_t i : ws.above)
    if (ws.keep[i] == 2 && ws.labels[i] == chosen) ws.above[in_cluster++] = i;
    else ws.keep[i] = 0;
  ws.above.resize(in_cluster);
  out.removed_isolation = kept - uint32_t(in_cluster);

}

void remove_outliers(const FrameRef& f, const PreprocessOptions& o, PreprocessWorkspace& ws, PreprocessResult& out) {
  const uint32_t w = f.width(), h = f.height();
  out.pixels.clear();
  out.points.clear();
  out.removed_outliers = 0;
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

Eigen::Vector4d table_plane_in_input(const PreprocessResult& r) {
  const Eigen::Isometry3d in_from_w = r.working_from_input.inverse();
  const Eigen::Vector3d n = in_from_w.linear() * r.table.normal;
  const Eigen::Vector3d on_plane = in_from_w * (-r.table.offset * r.table.normal);
  return Eigen::Vector4d(n.x(), n.y(), n.z(), -n.dot(on_plane));
}

Eigen::Vector3d object_mean_in_input(const PreprocessResult& r) { return r.working_from_input.inverse() * r.mean; }

void preprocess(const FrameRef& input, const Eigen::Vector3d* grasp_point,
                const PreprocessOptions& o, uint64_t seed, PreprocessWorkspace& ws,
                PreprocessResult& out) {
  o.validate();
  Rng rng(seed);
  out.pixels.clear();
  out.points.clear();
  out.removed_table = out.removed_isolation = out.removed_outliers = 0;
  out.working_from_input = Eigen::Isometry3d::Identity();
  const FrameRef working = remove_table(input, o, rng, ws, out);
  const Eigen::Vector3d p_g = grasp_point ? out.working_from_input * *grasp_point : Eigen::Vector3d::Zero();
  isolate_object(working, grasp_point ? &p_g : nullptr, o, ws, out);
  remove_outliers(working, o, ws, out);
  out.height = height_above(out.table, out.points);
  measure_truncation(input.width(), input.height(), out);
  require_object_size(o, out);
}

}  // namespace grasp
