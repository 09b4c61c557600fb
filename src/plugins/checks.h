// Checks of values that come back from a driver (or a caller): a driver is foreign code, so
// every number it returns is validated before the library uses it.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <cmath>

namespace grasp::plugins {

// True when every one of the n values is finite.
inline bool all_finite(const double* v, size_t n) {
  for (size_t i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}

// True when `pose` (4x4 row-major) is finite, its rotation orthonormal with det +1 (within
// `tolerance`), and its last row 0 0 0 1.
inline bool is_rigid(const double* pose, double tolerance = 1e-6) {
  if (!all_finite(pose, 16)) return false;
  if (pose[12] != 0.0 || pose[13] != 0.0 || pose[14] != 0.0 || pose[15] != 1.0) return false;
  const Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>> m(pose);
  const Eigen::Matrix3d r = m.topLeftCorner<3, 3>();
  if ((r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > tolerance) return false;
  return r.determinant() > 0;
}

// Row-major double[16] ↔ Eigen.
inline Eigen::Matrix4d to_matrix(const double* pose) {
  return Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(pose);
}
inline void from_matrix(const Eigen::Matrix4d& m, double* pose) {
  Eigen::Map<Eigen::Matrix<double, 4, 4, Eigen::RowMajor>> out(pose);
  out = m;
}

}  // namespace grasp::plugins
