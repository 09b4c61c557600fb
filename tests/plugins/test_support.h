// Small helpers shared by the plugin tests (public API only).
#pragma once

#include <sys/stat.h>

#include <cmath>
#include <string>

#include "grasp/grasp.h"

namespace grasp_test {

inline bool exists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}

// The repository's real data (data/: captures, clouds, meshes made by others).
inline std::string real_data() { return GRASP_TEST_REAL_DATA; }

inline std::string message() { return grasp_error_message(); }

// Position and rotation distance between two 4x4 row-major poses.
inline void pose_distance(const double* a, const double* b, double* position, double* rotation) {
  double dp = 0;
  for (int i = 0; i < 3; ++i) dp += (a[4 * i + 3] - b[4 * i + 3]) * (a[4 * i + 3] - b[4 * i + 3]);
  *position = std::sqrt(dp);
  // angle of Ra^T Rb from its trace
  double trace = 0;
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) trace += a[4 * k + i] * b[4 * k + i];
  const double c = std::max(-1.0, std::min(1.0, (trace - 1) / 2));
  // acos is ill-conditioned near 0: use the skew part for small angles.
  double s2 = 0;
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    double m_jk = 0, m_kj = 0;
    for (int r = 0; r < 3; ++r) {
      m_jk += a[4 * r + j] * b[4 * r + k];
      m_kj += a[4 * r + k] * b[4 * r + j];
    }
    s2 += 0.25 * (m_jk - m_kj) * (m_jk - m_kj);
  }
  *rotation = std::atan2(std::sqrt(s2), c);
}

}  // namespace grasp_test
