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

ShapeSignature shape_signature(const ObjectView& object, bool normalize_moments) {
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

RotationEstimate estimate_rotation(const ShapeSignature& query, const float* query_feature,
                                   const RotationViews& views, const RotationOptions& options) {
  const uint32_t count = views.count;
  require(count >= 1, "rotation estimate needs at least one training view of the class");
  const bool by_feature = options.method == RotationMethod::kFeature;
  require(!by_feature || (query_feature && views.features && views.dim > 0),
          "rotation by feature needs the query's and the views' features");
  RotationEstimate out;
  const uint32_t k = std::min(options.candidates, count);
  // Keep the k smallest normal angles by insertion into a short sorted array.
  for (uint32_t i = 0; i < count; ++i) {
    const float c = std::min(1.0f, std::abs(query.normal.dot(views.shapes[i].normal)));
    const float angle = std::acos(c);
    uint32_t pos = out.candidate_count;
    if (pos == k && angle >= out.candidates[k - 1].normal_angle) continue;
    if (pos == k) --pos;
    while (pos > 0 && out.candidates[pos - 1].normal_angle > angle) {
      out.candidates[pos] = out.candidates[pos - 1];
      --pos;
    }
    out.candidates[pos] = RotationCandidate{i, angle, 0};
    if (out.candidate_count < k) ++out.candidate_count;
  }
  float best = INFINITY;
  for (uint32_t c = 0; c < out.candidate_count; ++c) {
    RotationCandidate& cand = out.candidates[c];
    double sq = 0;
    if (by_feature) {
      const float* f = views.features[cand.view];
      // Four partial sums (the one serial chain of 7500 dependent double adds was most of this
      // layer's time); the float score is unchanged but for the last bits of the double sum.
      double part[4] = {0, 0, 0, 0};
      size_t j = 0;
      for (; j + 4 <= views.dim; j += 4)
        for (int l = 0; l < 4; ++l) {
          const double d = double(query_feature[j + l]) - double(f[j + l]);
          part[l] += d * d;
        }
      for (; j < views.dim; ++j) {
        const double d = double(query_feature[j]) - double(f[j]);
        part[0] += d * d;
      }
      sq = (part[0] + part[1]) + (part[2] + part[3]);
      cand.score = float(std::sqrt(sq));
    } else {
      for (int m = 0; m < 4; ++m) {
        const double d = double(query.moments[m]) - double(views.shapes[cand.view].moments[m]);
        sq += d * d;
      }
      cand.score = float(std::sqrt(sq / 4));
    }
    if (cand.score < best) {
      best = cand.score;
      out.view = cand.view;
    }
  }
  out.alpha = views.alphas[out.view];
  return out;
}

}  // namespace grasp
