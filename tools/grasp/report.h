// The demo's report: the side-by-side table (ours, the paper's, the target) on stdout and in
// report.md, from the results document.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace cli {

void write_report(const nlohmann::json& results, const std::string& folder);
void print_summary(const nlohmann::json& results, const std::string& folder);

}  // namespace cli
