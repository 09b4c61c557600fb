// The demo's report: the side-by-side table (ours, the paper's, the target) on stdout and in
// report.md, from the results document.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace cli {

// The figures of several runs (one per seed) together: results["over_seeds"] of a demo run
// with --seeds (rates pooled with Wilson intervals, per object, time with a bootstrap interval).
nlohmann::json over_seeds(const std::vector<nlohmann::json>& runs);

void write_report(const nlohmann::json& results, const std::string& folder);
void print_summary(const nlohmann::json& results, const std::string& folder);

}  // namespace cli
