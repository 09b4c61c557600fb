// The floor every pipeline figure is quoted against: one pass over the floats of a 640x480
// organized cloud (921,600 floats, 3.7 MB), counting the measured points as preprocessing must.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

namespace {

std::vector<float> synthetic_cloud(size_t points) {
  std::vector<float> xyz(points * 3);
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> d(-1.f, 1.f);
  for (size_t i = 0; i < xyz.size(); ++i) xyz[i] = (i % 97 == 0) ? NAN : d(rng);
  return xyz;
}

void BM_MemoryPass640x480(benchmark::State& state) {
  const std::vector<float> xyz = synthetic_cloud(640 * 480);
  for (auto _ : state) {
    float sum = 0.f;
    size_t measured = 0;
    for (size_t i = 0; i < xyz.size(); i += 3) {
      const float x = xyz[i], y = xyz[i + 1], z = xyz[i + 2];
      if (std::isfinite(x) && std::isfinite(y) && std::isfinite(z)) {
        sum += x + y + z;
        ++measured;
      }
    }
    benchmark::DoNotOptimize(sum);
    benchmark::DoNotOptimize(measured);
  }
  state.SetBytesProcessed(int64_t(state.iterations()) * int64_t(xyz.size() * sizeof(float)));
}
BENCHMARK(BM_MemoryPass640x480)->Unit(benchmark::kMicrosecond);

}  // namespace
