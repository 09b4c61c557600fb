// Confidence intervals for the evaluation's figures: the Wilson score interval of a rate
// (successes of trials), and the percentile bootstrap interval of a mean over a few values
// (per-seed figures that are not rates, e.g. times). Header-only: the CLI's demo and the tests
// use it.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/random.h"

namespace grasp {

struct Interval {
  double lo = 0, hi = 0;
};

// z of a two-sided 95 % interval: the standard normal's 0.975 quantile.
constexpr double kZ95 = 1.959963984540054;

// Wilson's score interval for k successes in n trials (Wilson 1927): the p whose normal test
// does not reject k/n at level z. Unlike p ± z·sqrt(p(1−p)/n) it stays inside [0, 1] and is
// not empty at k = 0 or k = n. n = 0: [0, 1].
inline Interval wilson_interval(uint64_t k, uint64_t n, double z = kZ95) {
  if (n == 0) return {0.0, 1.0};
  const double nn = double(n), p = double(std::min(k, n)) / nn, z2 = z * z;
  const double d = 1 + z2 / nn;
  const double centre = (p + z2 / (2 * nn)) / d;
  const double half = z * std::sqrt(p * (1 - p) / nn + z2 / (4 * nn * nn)) / d;
  // At k = 0 or k = n the bound is exactly 0 or 1 (rounding would leave it a hair inside).
  return {k == 0 ? 0.0 : std::max(0.0, centre - half), k >= n ? 1.0 : std::min(1.0, centre + half)};
}

// The percentile bootstrap interval (2.5 % and 97.5 % quantiles) of the mean of `values`,
// from `resamples` resamples with replacement drawn from `seed`. One value: [v, v].
inline Interval bootstrap_mean_interval(const std::vector<double>& values, uint32_t resamples = 10000,
                                        uint64_t seed = 1) {
  if (values.empty()) return {0.0, 0.0};
  if (values.size() == 1) return {values[0], values[0]};
  Rng rng(seed);
  std::vector<double> means(resamples);
  const uint32_t n = uint32_t(values.size());
  for (double& m : means) {
    double sum = 0;
    for (uint32_t i = 0; i < n; ++i) sum += values[rng.below(n)];
    m = sum / n;
  }
  std::sort(means.begin(), means.end());
  auto quantile = [&](double q) { return means[std::min(size_t(resamples - 1), size_t(q * (resamples - 1) + 0.5))]; };
  return {quantile(0.025), quantile(0.975)};
}

}  // namespace grasp
