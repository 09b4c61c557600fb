// The synthetic scenes' ray caster (declared in synthetic_scene.h).
#include "synthetic_scene.h"

namespace grasp::test {

double hit_part(const Part& p, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  const Eigen::Vector3d lo = p.center - p.half, hi = p.center + p.half;
  if (!p.cylinder) {
    double t0 = -INFINITY, t1 = INFINITY;
    for (int a = 0; a < 3; ++a) {
      if (std::abs(d[a]) < 1e-12) {
        if (o[a] < lo[a] || o[a] > hi[a]) return INFINITY;
        continue;
      }
      double ta = (lo[a] - o[a]) / d[a], tb = (hi[a] - o[a]) / d[a];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
    }
    return (t0 <= t1 && t0 > 0) ? t0 : INFINITY;
  }
  double best = INFINITY;
  const double r = p.half.x();
  const double ox = o.x() - p.center.x(), oy = o.y() - p.center.y();
  const double a = d.x() * d.x() + d.y() * d.y(), b = 2 * (ox * d.x() + oy * d.y()),
               c = ox * ox + oy * oy - r * r;
  const double disc = b * b - 4 * a * c;
  if (a > 1e-12 && disc >= 0) {
    const double t = (-b - std::sqrt(disc)) / (2 * a);
    const double z = o.z() + t * d.z();
    if (t > 0 && z >= lo.z() && z <= hi.z()) best = t;
  }
  if (std::abs(d.z()) > 1e-12) {
    const double t = (hi.z() - o.z()) / d.z();
    const double x = o.x() + t * d.x() - p.center.x(), y = o.y() + t * d.y() - p.center.y();
    if (t > 0 && x * x + y * y <= r * r) best = std::min(best, t);
  }
  return best;
}

Frame render(const SceneObject& obj, const Camera& cam, const Noise& noise) {
  const Eigen::Isometry3d pose = cam.pose();
  const Eigen::Matrix3d rz = Eigen::AngleAxisd(obj.theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d place(obj.x, obj.y, 0);
  Rng rng(noise.seed);
  std::vector<float> xyz(size_t(cam.width) * cam.height * 3, NAN);
  for (uint32_t v = 0; v < cam.height; ++v)
    for (uint32_t u = 0; u < cam.width; ++u) {
      const Eigen::Vector3d dc((u + 0.5 - cam.width / 2.0) / cam.focal, (v + 0.5 - cam.height / 2.0) / cam.focal, 1);
      const Eigen::Vector3d d = (pose.linear() * dc).normalized(), o = pose.translation();
      double t = INFINITY;
      // Object (in its own frame).
      const Eigen::Vector3d oo = rz.transpose() * (o - place), od = rz.transpose() * d;
      for (const Part& p : obj.parts) t = std::min(t, hit_part(p, oo, od));
      // Table top, then floor.
      if (d.z() < 0) {
        const double tt = -o.z() / d.z();
        const Eigen::Vector3d q = o + tt * d;
        if (std::abs(q.x() - 0.6) < 0.5 && std::abs(q.y()) < 0.6) t = std::min(t, tt);
        else t = std::min(t, (-0.75 - o.z()) / d.z());
      }
      if (!std::isfinite(t)) continue;
      if (noise.sigma > 0) {
        const double u1 = std::max(rng.uniform(), 1e-300), u2 = rng.uniform();
        t += noise.sigma * std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * u2);
      }
      if (noise.outliers > 0 && rng.uniform() < noise.outliers) t += (rng.uniform() - 0.5) * 0.6;
      const Eigen::Vector3d p = o + t * d;
      float* out = &xyz[(size_t(v) * cam.width + u) * 3];
      out[0] = float(p.x());
      out[1] = float(p.y());
      out[2] = float(p.z());
    }
  return Frame(cam.width, cam.height, Coords::kBase, std::move(xyz));
}

}  // namespace grasp::test
