#include "core/rotation.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace grasp {

void RotationOptions::validate() const {
  if (!(candidates >= 1 && candidates <= kMaxCandidates))
    fail(Status::kInvalidArgument, "rotation candidates must be in 1.." + std::to_string(kMaxCandidates));
  require(method == RotationMethod::kMoments || method == RotationMethod::kFeature,
          "rotation method must be moments (0) or feature (1)");
}

namespace {

struct HalfMoments {
  double m00 = 0, su = 0, sv = 0, suu = 0, svv = 0, suv = 0;
  void add(double u, double v) {
    m00 += 1;
    su += u;
    sv += v;
    suu += u * u;
    svv += v * v;
    suv += u * v;
  }
  // Central moments about the half's own centroid.
  double mu11() const { return m00 > 0 ? suv - su * sv / m00 : 0; }
  double mu20() const { return m00 > 0 ? suu - su * su / m00 : 0; }
  double mu02() const { return m00 > 0 ? svv - sv * sv / m00 : 0; }
};

}  // namespace

ShapeSignature shape_signature(const CanonicalView& object, bool normalize_moments) {
  ShapeSignature s;
  // Plane by orthogonal distance regression over the offsets (already centred on the mean).
  // The six distinct sums of the (symmetric) scatter matrix.
  double sxx = 0, sxy = 0, sxz = 0, syy = 0, syz = 0, szz = 0;
  for (const Eigen::Vector3f& p : object.offsets) {
    const double dx = p.x(), dy = p.y(), dz = p.z();
    sxx += dx * dx, sxy += dx * dy, sxz += dx * dz;
    syy += dy * dy, syz += dy * dz, szz += dz * dz;
  }
  Eigen::Matrix3d cov;
  cov << sxx, sxy, sxz, sxy, syy, syz, sxz, syz, szz;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  if (es.info() == Eigen::Success) s.normal = es.eigenvectors().col(0).normalized().cast<float>();

  // Left / right halves of the canonical image, split at the box's middle.
  const double split = object.box_min.x() + 0.5 * object.box_size.x();
  HalfMoments left, right;
  for (const Eigen::Vector2f& q : object.image) (q.x() < split ? left : right).add(q.x(), q.y());
  auto correlation = [](const HalfMoments& h) {
    const double den = std::sqrt(h.mu20() * h.mu02());
    return den > 0 ? h.mu11() / den : 0.0;
  };
  if (normalize_moments) {
    const double total = left.m00 + right.m00;
    s.moments[0] = float(left.m00 / total);
    s.moments[1] = float(correlation(left));
    s.moments[2] = float(right.m00 / total);
    s.moments[3] = float(correlation(right));
  } else {
    s.moments[0] = float(left.m00);
    s.moments[1] = float(left.mu11());
    s.moments[2] = float(right.m00);
    s.moments[3] = float(right.mu11());
  }
  return s;
}

uint32_t rotation_smoothing_radius(uint32_t grid_size) {
  return std::max<uint32_t>(1, uint32_t(std::lround(double(grid_size) / 12)));
}

size_t rotation_feature_length(uint32_t grid_size) {
  const uint32_t samples = (grid_size - 1) / rotation_smoothing_radius(grid_size) + 1;
  return size_t(3) * samples * samples;
}

void rotation_feature(const float* grid, uint32_t grid_size, float* out) {
  const int g = int(grid_size), r = int(rotation_smoothing_radius(grid_size));
  const int samples = (g - 1) / r + 1;
  // Direct sums over each sampled cell's window: for G = 50, 169 windows of 81 cells.
  for (int sr = 0; sr < samples; ++sr) {
    const int rc = sr * r, r0 = std::max(0, rc - r), r1 = std::min(g - 1, rc + r);
    for (int sc = 0; sc < samples; ++sc) {
      const int cc = sc * r, c0 = std::max(0, cc - r), c1 = std::min(g - 1, cc + r);
      double sum[3] = {0, 0, 0};
      for (int row = r0; row <= r1; ++row) {
        const float* cell = grid + 3 * (size_t(row) * size_t(g) + size_t(c0));
        for (int col = c0; col <= c1; ++col, cell += 3) {
          sum[0] += cell[0];
          sum[1] += cell[1];
          sum[2] += cell[2];
        }
      }
      const double n = double((r1 - r0 + 1) * (c1 - c0 + 1));
      float* o = out + 3 * (size_t(sr) * size_t(samples) + size_t(sc));
      for (int k = 0; k < 3; ++k) o[k] = float(sum[k] / n);
    }
  }
}

FeatureRows rotation_features(const FeatureRows& grid, uint32_t grid_size) {
  FeatureRows out(grid.rows(), Eigen::Index(rotation_feature_length(grid_size)));
  for (Eigen::Index i = 0; i < grid.rows(); ++i) rotation_feature(grid.row(i).data(), grid_size, out.row(i).data());
  return out;
}

namespace {

float normal_angle(const ShapeSignature& a, const ShapeSignature& b) {
  return std::acos(std::min(1.0f, std::abs(a.normal.dot(b.normal))));
}

// Inserts {view, key} into the sorted (ascending key) list of at most k, where key is the
// candidate's normal angle or its score.
template <typename Key>
void keep_smallest(RotationEstimate& out, uint32_t k, const RotationCandidate& cand, Key key) {
  uint32_t pos = out.candidate_count;
  if (pos == k && key(cand) >= key(out.candidates[k - 1])) return;
  if (pos == k) --pos;
  while (pos > 0 && key(out.candidates[pos - 1]) > key(cand)) {
    out.candidates[pos] = out.candidates[pos - 1];
    --pos;
  }
  out.candidates[pos] = cand;
  if (out.candidate_count < k) ++out.candidate_count;
}

float feature_distance(const float* a, const float* b, size_t dim) {
  // Four partial sums: one serial chain of dependent double adds would be most of the time.
  double part[4] = {0, 0, 0, 0};
  size_t j = 0;
  for (; j + 4 <= dim; j += 4)
    for (size_t l = 0; l < 4; ++l) {
      const double d = double(a[j + l]) - double(b[j + l]);
      part[l] += d * d;
    }
  for (; j < dim; ++j) {
    const double d = double(a[j]) - double(b[j]);
    part[0] += d * d;
  }
  return float(std::sqrt((part[0] + part[1]) + (part[2] + part[3])));
}

}  // namespace

RotationEstimate estimate_rotation(const ShapeSignature& query, const float* query_feature,
                                   const ClassRotationViews& views, const RotationOptions& options) {
  const uint32_t count = views.count;
  require(count >= 1, "rotation estimate needs at least one training view of the class");
  const bool by_feature = options.method == RotationMethod::kFeature;
  require(!by_feature || (query_feature && views.features && views.dim > 0),
          "rotation by feature needs the query's and the views' rotation features");
  RotationEstimate out;
  const uint32_t k = std::min(options.candidates, count);
  if (by_feature) {
    // Every view; the k least distances are kept, the least first.
    for (uint32_t i = 0; i < count; ++i) {
      const RotationCandidate cand{i, normal_angle(query, views.shapes[i]),
                                   feature_distance(query_feature, views.features[i], views.dim)};
      keep_smallest(out, k, cand, [](const RotationCandidate& c) { return c.score; });
    }
    out.view = out.candidates[0].view;
  } else {
    // The paper: the k nearest normals, then the least moment difference among them.
    for (uint32_t i = 0; i < count; ++i)
      keep_smallest(out, k, RotationCandidate{i, normal_angle(query, views.shapes[i]), 0},
                    [](const RotationCandidate& c) { return c.normal_angle; });
    float best = INFINITY;
    for (uint32_t c = 0; c < out.candidate_count; ++c) {
      RotationCandidate& cand = out.candidates[c];
      double sq = 0;
      for (int m = 0; m < 4; ++m) {
        const double d = double(query.moments[m]) - double(views.shapes[cand.view].moments[m]);
        sq += d * d;
      }
      cand.score = float(std::sqrt(sq / 4));
      if (cand.score < best) {
        best = cand.score;
        out.view = cand.view;
      }
    }
  }
  out.alpha = views.alphas[out.view];
  return out;
}

}  // namespace grasp
