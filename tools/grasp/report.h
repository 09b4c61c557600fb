// The demo's report: the side-by-side table (ours, the paper's, the target) on stdout and in
// report.md, from the demo's results (demo_results.h).
#pragma once

#include <string>
#include <vector>

#include "demo_results.h"

namespace cli {

// The figures of several runs (one per seed) together: rates pooled with Wilson intervals, per
// object, time with a bootstrap interval. Throws Failure when the runs do not give the same
// rows (different judges).
OverSeeds over_seeds(const std::vector<DemoResults>& runs);

// Writes `folder`/report.md. Throws Failure when it cannot be written.
void write_report(const DemoResults& results, const std::string& folder);
// The summary table on stdout, and where the report and results are.
void print_summary(const DemoResults& results, const std::string& folder);

}  // namespace cli
