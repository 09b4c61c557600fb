#include "report.h"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <vector>

#include "cli.h"
#include "core/paper.h"

namespace cli {

namespace {

struct Row {
  std::string experiment, ours, paper, target;
  bool met;  // ours reaches the target
};

std::string pct(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f%%", 100 * x);
  return b;
}
std::string pct(const nlohmann::json& x) { return x.is_null() ? "n/a" : pct(x.get<double>()); }
std::string ms(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3f ms", x);
  return b;
}
// 23984 → "23,984".
std::string thousands(int n) {
  std::string s = std::to_string(n);
  for (int i = int(s.size()) - 3; i > 0; i -= 3) s.insert(size_t(i), ",");
  return s;
}
// The paper's own precision (Table 5 gives tenths of a millisecond).
std::string ms_1(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f ms", x);
  return b;
}

std::vector<Row> rows(const nlohmann::json& r) {
  std::vector<Row> out;
  // The paper's figures and the targets are the results' own (cmd_demo.cpp, from core/paper.h).
  // `ours` null: no object of the kind was in the run.
  auto add = [&](const std::string& name, const nlohmann::json& ours, double paper, double target) {
    if (ours.is_null()) out.push_back({name, "n/a", pct(paper), "—", true});
    else out.push_back({name, pct(ours.get<double>()), pct(paper), "≥ " + pct(target), ours.get<double>() >= target});
  };
  const auto& loo = r["leave_one_out"];
  add("1. leave-one-out classification", loo["accuracy"], loo["paper"], loo["target"]);
  const auto& rp = r["random_placements"];
  add("2. random placements, trained objects", rp["accuracy"], rp["paper"], rp["target"]);
  const auto& no = r["novel_objects"];
  add("3. novel objects taken for their similar class", no["similar_taken_for_their_class"],
      no["paper_association_accuracy"], 0.0);
  out.back().target = "—";
  const auto& ro = r["rotation"];
  add("4. rotation within one step, asymmetric", ro["asymmetric_within_one_step"], ro["paper"]["asymmetric"],
      ro["target"]["asymmetric"]);
  add("4. rotation within one step, partially symmetric", ro["partially_symmetric_within_one_step"],
      ro["paper"]["partially_symmetric"], ro["target"]["partially_symmetric"]);
  for (const auto& [set, name] : {std::pair<const char*, const char*>{"trained", "5. grasp success, trained objects"},
                                  {"similar_novel", "5. grasp success, similar novel objects"},
                                  {"completely_novel", "5. grasp success, completely novel objects"}}) {
    const auto& e = r["grasp_success"][set];
    add(name, e["success"], e["paper"], e["target"]);
  }
  const auto& t = r["timing_ms"];
  const double target_ms = grasp::paper::target::kTotalMs;
  char target[32];
  std::snprintf(target, sizeof target, "≤ %g ms", target_ms);
  out.push_back({"6. time per grasp (median, total)", ms(t["total"]), ms(t["paper"]["total"]), target,
                 t["total"].get<double>() <= target_ms});
  return out;
}

std::string table(const nlohmann::json& r, bool markdown) {
  std::ostringstream s;
  const auto rs = rows(r);
  if (markdown) {
    s << "| experiment | ours | paper | target | |\n|---|---|---|---|---|\n";
    for (const Row& x : rs)
      s << "| " << x.experiment << " | " << x.ours << " | " << x.paper << " | " << x.target << " | "
        << (x.target == "—" ? "" : x.met ? "met" : "**missed**") << " |\n";
  } else {
    char line[256];
    std::snprintf(line, sizeof line, "%-50s %12s %12s %12s\n", "experiment", "ours", "paper", "target");
    s << line;
    for (const Row& x : rs) {
      std::snprintf(line, sizeof line, "%-50s %12s %12s %12s %s\n", x.experiment.c_str(), x.ours.c_str(),
                    x.paper.c_str(), x.target.c_str(), x.target == "—" ? "" : x.met ? "" : "  (missed)");
      s << line;
    }
  }
  return s.str();
}

std::string matrix_md(const nlohmann::json& m, const std::vector<std::string>& rows_names,
                      const std::vector<std::string>& col_names) {
  std::ostringstream s;
  s << "| true \\ predicted |";
  for (const auto& c : col_names) s << " " << c << " |";
  s << "\n|---|";
  for (size_t i = 0; i < col_names.size(); ++i) s << "---|";
  s << "\n";
  for (size_t r = 0; r < rows_names.size(); ++r) {
    s << "| " << rows_names[r] << " |";
    for (size_t c = 0; c < col_names.size(); ++c) s << " " << m[r][c].get<int>() << " |";
    s << "\n";
  }
  return s.str();
}

}  // namespace

void write_report(const nlohmann::json& r, const std::string& folder) {
  std::ostringstream md;
  md << "# grasp demo report\n\n"
     << "Balaguer & Carpin's method, reproduced in the built-in simulator"
     << (r["quick"].get<bool>() ? " (**quick run**: reduced sizes, figures not comparable with the paper's)" : "")
     << ". Arm: " << r["arm"].get<std::string>() << ", seed " << r["seed"].get<uint64_t>() << ", "
     << r["seconds"].get<double>() << " s in all.\n\n"
     << "Every figure below was computed by this run (`grasp demo`); only the paper's own figures are typed in.\n\n"
     << table(r, true) << "\n";
  const auto& ts = r["training_set"];
  const auto& tr = r["training"];
  md << "## Training\n\n" << ts["views"].get<int>() << " views and " << ts["demonstrations"].get<int>()
     << " demonstrations of " << ts["objects"].size() << " objects (paper: " << ts["paper"]["views"].get<int>()
     << " views, " << thousands(ts["paper"]["demonstrations"].get<int>()) << " demonstrations); "
     << "trained in " << tr["seconds"].get<double>() << " s. SVM chosen by cross-validation: polynomial degree "
     << tr["svm_degree"].get<int>() << ", C " << tr["svm_c"].get<double>() << ", coef0 "
     << tr["svm_coef0"].get<double>() << " (cross-validated accuracy " << pct(tr["cv_accuracy"]) << ", "
     << tr["support_vectors"].get<int>() << " support vectors).\n\n";
  std::vector<std::string> classes = r["leave_one_out"]["classes"];
  md << "## 1. Leave-one-out classification (paper Table 2)\n\n" << matrix_md(r["leave_one_out"]["confusion"], classes, classes)
     << "\n## 2. Random placements (paper Table 3)\n\n"
     << "Each object at random (x, y, θ) on the table, x ∈ [0.45, 0.75] m, y ∈ [−0.2, 0.2] m, where the stereo camera "
     << "sees it: " << r["random_placements"]["redrawn_outside_stereo_view"].get<int>() << " draws (of these and the "
     << "novel objects') had fewer than " << pct(r["random_placements"]["in_view_share"])
     << " of the object's pixels measured — partly outside the right camera's view — and were drawn again.\n\n";
  std::vector<std::string> with_none = classes;
  with_none.push_back("none");
  md << matrix_md(r["random_placements"]["confusion"], classes, with_none) << "\nRotation of correctly classified "
     << "placements within one step: asymmetric " << pct(r["random_placements"]["rotation_asymmetric_within_one_step"])
     << ", partially symmetric " << pct(r["random_placements"]["rotation_partially_symmetric_within_one_step"])
     << ".\n\n## 3. Novel objects (paper Table 4)\n\n| novel object | similar to | taken for |\n|---|---|---|\n";
  for (const auto& [name, v] : r["novel_objects"]["association"].items()) {
    std::string taken;
    for (const auto& [cls, n] : v["taken_for"].items()) taken += cls + " " + std::to_string(n.get<int>()) + ", ";
    if (!taken.empty()) taken.resize(taken.size() - 2);
    md << "| " << name << " | " << v["similar_to"].get<std::string>() << " | " << taken << " |\n";
  }
  md << "\n## 4. Rotation (paper Fig. 9)\n\nLeave-one-out, error modulo each object's symmetry (solids of "
        "revolution excluded), one step = "
     << r["rotation"]["step_deg"].get<double>() << "°. Errors per class (degrees) are in results.json.\n\n"
     << "## 5. End-to-end grasps\n\nThe chosen pose is executed in the simulator: inverse kinematics on the arm, a "
        "guarded approach along the tool axis, then the grasp check (no collision with table or object, contacts on "
        "both fingers inside the friction cone, width within the aperture). "
     << (r.value("fit_check", false)
             ? "Layer 3 chose each demonstration with its fit check for the simulated hand "
               "(grasp_orient_options.hand_*: the nearest of 32 that spans the observed object within the "
               "aperture and meets contact patches facing the plates); `--no-fit-check` runs the paper's "
               "nearest demonstration."
             : "Layer 3 took the nearest demonstration, as the paper does (`--no-fit-check`).")
     << "\n\n| set | success | failures |\n|---|---|---|\n";
  for (const char* set : {"trained", "similar_novel", "completely_novel"}) {
    const auto& e = r["grasp_success"][set];
    md << "| " << set << " | " << pct(e["success"]) << " of " << e["trials"].get<int>() << " | " << e["failures"].dump()
       << " |\n";
  }
  const auto& t = r["timing_ms"];
  md << "\n## 6. Time per grasp (paper Table 5, Matlab)\n\n| stage | ours (median of " << t["orients"].get<int>()
     << ") | paper |\n|---|---|---|\n"
     << "| preprocessing (outlier removal) | " << ms(t["preprocess"]) << " | " << ms_1(t["paper"]["outlier_removal"]) << " |\n"
     << "| classification | " << ms(t["classify"]) << " | " << ms_1(t["paper"]["classification"]) << " |\n"
     << "| rotation (wrist) | " << ms(t["rotation"]) << " | " << ms_1(t["paper"]["wrist"]) << " |\n"
     << "| nearest neighbour (approach) | " << ms(t["approach"]) << " | " << ms_1(t["paper"]["nearest_neighbour"]) << " |\n"
     << "| inverse kinematics | " << ms(t["ik"]) << " | " << ms_1(t["paper"]["ik"]) << " |\n"
     << "| total | " << ms(t["total"]) << " | " << ms_1(t["paper"]["total"]) << " |\n\n"
     << "Timings are wall-clock medians on this machine, measured inside grasp_orient; `make bench` gives the "
        "benchmark figures.\n\n## Figures\n\n";
  for (const auto& f : r["figures"]) md << "![" << f.get<std::string>() << "](" << f.get<std::string>() << ")\n\n";
  std::ofstream f(folder + "/report.md");
  f << md.str();
  if (!f) throw Failure("cannot write " + folder + "/report.md");
}

void print_summary(const nlohmann::json& r, const std::string& folder) {
  std::printf("\n%s\nreport: %s/report.md, results: %s/results.json\n", table(r, false).c_str(), folder.c_str(),
              folder.c_str());
}

}  // namespace cli
