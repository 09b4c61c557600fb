// Entry point of grasp_bench. Default: 5 repetitions, medians reported (the machines are shared
// and noisy; a median of repetitions is the figure to quote). The shared fixture (the paper-size
// training set, its trained model, the query frames, the real cloud) is built once, before any
// benchmark runs, and its build times are printed to stderr.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <string>
#include <vector>

#include "fixture.h"

int main(int argc, char** argv) {
  std::vector<char*> args(argv, argv + argc);
  std::string reps = "--benchmark_repetitions=5", agg = "--benchmark_report_aggregates_only=true";
  bool has_reps = false, list_only = false;
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]).rfind("--benchmark_repetitions", 0) == 0) has_reps = true;
    if (std::string(argv[i]).rfind("--benchmark_list_tests", 0) == 0) list_only = true;
  }
  if (!has_reps) {
    args.push_back(reps.data());
    args.push_back(agg.data());
  }
  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 1;
  if (!list_only) {
    bench::Paper& p = bench::paper();
    std::string why;
    const bool real = bench::real_cloud(&why) != nullptr;
    std::fprintf(stderr,
                 "fixture: %u views + %u demonstrations generated in %.1f s; first grasp_train %.2f s; "
                 "model %s; real cloud %s\n",
                 p.views, p.demonstrations, p.generate_seconds, p.train_seconds, p.model_path.c_str(),
                 real ? bench::real_cloud_path().c_str() : why.c_str());
    benchmark::AddCustomContext("fixture_views", std::to_string(p.views));
    benchmark::AddCustomContext("fixture_demonstrations", std::to_string(p.demonstrations));
    benchmark::AddCustomContext("fixture_first_train_s", std::to_string(p.train_seconds));
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
