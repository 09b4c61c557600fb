// The simulator's random numbers: a seeded, platform-independent generator.
//
// std::normal_distribution and friends differ between standard libraries (and versions), so
// frames rendered with the same seed would differ between machines. Everything random in the
// simulator draws from this generator instead: SplitMix64 (Steele, Lea & Flood 2014) to derive
// streams (and as the per-pixel generator), xoshiro256** (Blackman & Vigna 2018) for long
// streams, Marsaglia's polar method for normals.
#pragma once

#include <cmath>
#include <cstdint>

namespace grasp::sim {

// One SplitMix64 step: a good 64-bit mix of `x` (also used to hash seeds and indices).
inline uint64_t splitmix64(uint64_t& state) {
  uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// Derive an independent stream seed from a seed and a stream index (e.g. a pixel or a view).
inline uint64_t derive_seed(uint64_t seed, uint64_t stream) {
  uint64_t s = seed ^ (stream * 0xD1B54A32D192ED03ull);
  splitmix64(s);
  return splitmix64(s);
}

// Marsaglia's polar method over any generator with uniform().
template <class G>
double polar_normal(G& g) {
  for (;;) {
    const double a = 2.0 * g.uniform() - 1.0, b = 2.0 * g.uniform() - 1.0;
    const double s = a * a + b * b;
    if (s > 0.0 && s < 1.0) return a * std::sqrt(-2.0 * std::log(s) / s);
  }
}

// Standard normal quantile Φ⁻¹(u), u in [0, 1): a 4096-interval table with linear interpolation
// for u in [1/64, 63/64] (|error| < 2e-7), Acklam's rational approximation refined by a Halley
// step in the tails (|error| < 1e-12; u = 0 is taken as 2^-53). One uniform per normal, no
// rejection; the per-pixel noise uses it.
double normal_quantile(double u);

// A tiny generator for a few draws per stream (one per pixel): SplitMix64 itself.
class SplitMix {
 public:
  explicit SplitMix(uint64_t seed) : state_(seed) {}
  uint64_t next() { return splitmix64(state_); }
  double uniform() { return double(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  double normal() { return polar_normal(*this); }
  // Standard normal from one draw (normal_quantile).
  double fast_normal() { return normal_quantile(uniform()); }

 private:
  uint64_t state_;
};

class Rng {
 public:
  explicit Rng(uint64_t seed) {
    uint64_t s = seed;
    for (uint64_t& w : s_) w = splitmix64(s);
  }
  uint64_t next() {
    const uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  // Uniform in [0, 1), 53 bits.
  double uniform() { return double(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Uniform integer in [0, n), n > 0.
  uint32_t below(uint32_t n) { return uint32_t((next() >> 32) * n >> 32); }
  bool bernoulli(double p) { return uniform() < p; }
  // Standard normal (Marsaglia's polar method; the second value of the pair is discarded).
  double normal() { return polar_normal(*this); }

 private:
  static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  uint64_t s_[4];
};

}  // namespace grasp::sim
