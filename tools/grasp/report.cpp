#include "report.h"

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include "cli.h"
#include "core/intervals.h"
#include "core/paper.h"
#include "grasp/eval.h"

namespace cli {

namespace {

// The summary's rows of end-to-end grasps judged in MuJoCo (grasp demo --judge physics): per
// set, the paper's verdict (closed: the fingers closed on the object from both sides, the
// object standing) and the practical one (held: lifted and held).
// The paper's figures compare with closed only (its criterion); held has the project's target.
struct PhysicsRow {
  const char* set;
  bool closed;
  const char* name;
  const char* agreement;  // the row of the check's agreement with this verdict
};
const PhysicsRow kPhysicsRows[] = {
    {"trained", true, "5. physics closed, trained objects", "5. check's agreement with closed, trained objects"},
    {"similar_novel", true, "5. physics closed, similar novel objects",
     "5. check's agreement with closed, similar novel objects"},
    {"completely_novel", true, "5. physics closed, completely novel objects",
     "5. check's agreement with closed, completely novel objects"},
    {"trained", false, "5. physics held, trained objects", "5. check's agreement with held, trained objects"},
    {"similar_novel", false, "5. physics held, similar novel objects", "5. check's agreement with held, similar novel objects"},
    {"completely_novel", false, "5. physics held, completely novel objects",
     "5. check's agreement with held, completely novel objects"}};
// A set's physics verdict of a row: results["grasp_success"][set]["physics"] (held) or its
// "closed" (closed).
const nlohmann::json& physics_verdict(const nlohmann::json& set, bool closed) {
  return closed ? set["physics"]["closed"] : set["physics"];
}

struct Row {
  std::string experiment, ours, paper, target;
  bool met;  // ours reaches the target
};

std::string pct(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f%%", 100 * x);
  return b;
}

// A number as the report writes it, a negative one with a minus sign (−), not a hyphen.
std::string signed_number(double x) {
  std::ostringstream o;
  o << std::fabs(x);
  return (x < 0 ? "\u2212" : "") + o.str();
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
  for (const PhysicsRow& p : kPhysicsRows) {
    const auto& e = r["grasp_success"][p.set];
    if (!e.contains("physics")) continue;
    add(p.name, physics_verdict(e, p.closed)["success"], e["paper"], e["target"]);
    if (!p.closed) out.back().paper = "—";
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

// ---- over several seeds -------------------------------------------------------------------

// One rate of one run: k of n, with the paper's figure and the target (either < 0: none).
struct RateCount {
  std::string name;
  uint64_t k = 0, n = 0;
  double paper = 0, target = -1;
};

// The rates of the summary table as counts, read from one run's results.
std::vector<RateCount> rate_counts(const nlohmann::json& r) {
  std::vector<RateCount> out;
  const auto& loo = r["leave_one_out"];
  RateCount c{"1. leave-one-out classification", 0, 0, loo["paper"], loo["target"]};
  for (size_t i = 0; i < loo["confusion"].size(); ++i)
    for (size_t j = 0; j < loo["confusion"][i].size(); ++j) {
      c.n += loo["confusion"][i][j].get<uint64_t>();
      if (i == j) c.k += loo["confusion"][i][j].get<uint64_t>();
    }
  out.push_back(c);
  const auto& rp = r["random_placements"];
  c = {"2. random placements, trained objects", 0, rp["trials"].get<uint64_t>(), rp["paper"], rp["target"]};
  for (size_t i = 0; i < rp["confusion"].size(); ++i) c.k += rp["confusion"][i][i].get<uint64_t>();
  out.push_back(c);
  const auto& no = r["novel_objects"];
  c = {"3. novel objects taken for their similar class", 0, 0, no["paper_association_accuracy"], -1};
  for (const auto& [name, v] : no["association"].items()) {
    const std::string like = v["similar_to"];
    if (like.empty()) continue;
    for (const auto& [cls, n] : v["taken_for"].items()) {
      c.n += n.get<uint64_t>();
      if (cls == like) c.k += n.get<uint64_t>();
    }
  }
  out.push_back(c);
  const auto& ro = r["rotation"];
  for (const auto& [key, name] : {std::pair<const char*, const char*>{"asymmetric", "4. rotation within one step, asymmetric"},
                                  {"partially_symmetric", "4. rotation within one step, partially symmetric"}})
    out.push_back({name, ro["counts"][key][0].get<uint64_t>(), ro["counts"][key][1].get<uint64_t>(), ro["paper"][key],
                   ro["target"][key]});
  for (const auto& [set, name] : {std::pair<const char*, const char*>{"trained", "5. grasp success, trained objects"},
                                  {"similar_novel", "5. grasp success, similar novel objects"},
                                  {"completely_novel", "5. grasp success, completely novel objects"}}) {
    const auto& e = r["grasp_success"][set];
    out.push_back({name, e["successes"].get<uint64_t>(), e["trials"].get<uint64_t>(), e["paper"], e["target"]});
  }
  for (const PhysicsRow& p : kPhysicsRows) {
    const auto& e = r["grasp_success"][p.set];
    if (e.contains("physics"))
      out.push_back({p.name, physics_verdict(e, p.closed)["successes"].get<uint64_t>(), e["physics"]["trials"].get<uint64_t>(),
                     p.closed ? e["paper"].get<double>() : -1, e["target"]});
  }
  // How often the geometric check says what each physics verdict says (no paper figure).
  for (const PhysicsRow& p : kPhysicsRows) {
    const auto& e = r["grasp_success"][p.set];
    if (!e.contains("physics")) continue;
    const auto& a = physics_verdict(e, p.closed)["agreement"];
    out.push_back({p.agreement, a["both_hold"].get<uint64_t>() + a["neither"].get<uint64_t>(),
                   e["physics"]["trials"].get<uint64_t>(), -1, -1});
  }
  return out;
}

// Per object of one run: end-to-end grasps that held, and random placements classified right.
void add_per_object(const nlohmann::json& r, std::map<std::string, std::pair<uint64_t, uint64_t>>& grasps,
                    std::map<std::string, std::pair<uint64_t, uint64_t>>& placements) {
  for (const char* set : {"trained", "similar_novel", "completely_novel"}) {
    const auto& e = r["grasp_success"][set];
    for (const auto& [name, held] : e["per_object_successes"].items()) {
      grasps[name].first += held.get<uint64_t>();
      grasps[name].second += e["trials_per_object"].get<uint64_t>();
    }
  }
  const auto& rp = r["random_placements"];
  const std::vector<std::string> classes = r["leave_one_out"]["classes"];
  for (size_t i = 0; i < rp["confusion"].size() && i < classes.size(); ++i) {
    uint64_t row = 0;
    for (const auto& v : rp["confusion"][i]) row += v.get<uint64_t>();
    placements[classes[i]].first += rp["confusion"][i][i].get<uint64_t>();
    placements[classes[i]].second += row;
  }
}

// Which layer lost each failed end-to-end grasp of one run, per object: layer 1 when the
// object was taken for a class other than its own (trained) or the one it resembles (similar
// novel); layer 2 when, taken for its own class, its rotation was off by more than one and a
// half view steps; else layer 3 and the execution, by the grasp check's reason. Completely
// novel objects have no expected class: their failures count by reason.
void add_failures_by_layer(const nlohmann::json& r, std::map<std::string, std::map<std::string, uint64_t>>& out) {
  const double step = r["rotation"]["step_deg"].get<double>();
  for (const char* set : {"trained", "similar_novel", "completely_novel"}) {
    for (const auto& t : r["grasp_success"][set]["failed_trials"]) {
      const std::string object = t["object"], cls = t["class"];
      std::string expected;
      if (std::string(set) == "trained") expected = object;
      else if (r["novel_objects"]["association"].contains(object))
        expected = r["novel_objects"]["association"][object]["similar_to"];
      std::string layer;
      if (!expected.empty() && cls != expected) layer = "layer 1 (taken for " + cls + ")";
      else if (!t["rotation_error_deg"].is_null() && !grasp_eval_within_step(t["rotation_error_deg"].get<double>(), step))
        layer = "layer 2 (rotation)";
      else layer = "layer 3 / execution (" + t["reason"].get<std::string>() + ")";
      ++out[object][layer];
    }
  }
}

nlohmann::json rate_json(uint64_t k, uint64_t n) {
  const grasp::Interval ci = grasp::wilson_interval(k, n);
  return {{"successes", k}, {"trials", n}, {"rate", n ? nlohmann::json(double(k) / double(n)) : nlohmann::json()},
          {"interval", {ci.lo, ci.hi}}};
}

std::string interval_text(const nlohmann::json& row) {
  char b[64];
  std::snprintf(b, sizeof b, "%.1f–%.1f%%", 100 * row["interval"][0].get<double>(), 100 * row["interval"][1].get<double>());
  return b;
}

std::string seeds_table(const nlohmann::json& r, bool markdown) {
  const auto& os = r["over_seeds"];
  std::ostringstream s;
  char line[320];
  if (markdown)
    s << "| experiment | pooled | 95 % interval | trials | per seed | paper | target | at the lower bound |\n"
         "|---|---|---|---|---|---|---|---|\n";
  else {
    std::snprintf(line, sizeof line, "%-58s %9s %16s %7s %9s %10s\n", "experiment", "pooled", "95% interval", "trials",
                  "paper", "target");
    s << line;
  }
  for (const auto& row : os["rows"]) {
    std::string per_seed;
    for (const auto& x : row["per_seed"]) per_seed += (per_seed.empty() ? "" : " ") + (x.is_null() ? "n/a" : pct(x));
    const std::string paper = row["paper"].is_null() ? "—" : pct(row["paper"]);
    const bool has_target = !row["target"].is_null();
    const std::string target = has_target ? "≥ " + pct(row["target"]) : "—";
    const std::string verdict = !has_target ? "" : row["met"].get<bool>() ? "met" : "**missed**";
    if (markdown)
      s << "| " << row["experiment"].get<std::string>() << " | " << pct(row["rate"]) << " | " << interval_text(row)
        << " | " << row["trials"].get<uint64_t>() << " | " << per_seed << " | " << paper << " | " << target
        << " | " << verdict << " |\n";
    else {
      std::snprintf(line, sizeof line, "%-58s %9s %16s %7llu %9s %10s %s\n", row["experiment"].get<std::string>().c_str(),
                    pct(row["rate"]).c_str(), interval_text(row).c_str(),
                    static_cast<unsigned long long>(row["trials"].get<uint64_t>()), paper.c_str(),
                    target.c_str(), has_target && !row["met"].get<bool>() ? "  (missed at the lower bound)" : "");
      s << line;
    }
  }
  const auto& t = os["time_ms"];
  char b[200];
  std::snprintf(b, sizeof b, "6. time per grasp (median, total): mean of the seeds' medians %.3f ms, 95%% bootstrap "
                             "interval %.3f–%.3f ms (target ≤ %g ms: %s)\n",
                t["mean"].get<double>(), t["interval"][0].get<double>(), t["interval"][1].get<double>(),
                grasp::paper::target::kTotalMs, t["met"].get<bool>() ? "met" : "missed");
  s << (markdown ? "\n" : "") << b;
  return s.str();
}

}  // namespace

nlohmann::json over_seeds(const std::vector<nlohmann::json>& runs) {
  std::vector<RateCount> pooled;
  std::vector<std::vector<nlohmann::json>> per_seed;
  std::map<std::string, std::pair<uint64_t, uint64_t>> grasps, placements;
  std::map<std::string, std::map<std::string, uint64_t>> failures;
  std::vector<uint64_t> seeds;
  std::vector<double> times;
  for (const auto& r : runs) {
    seeds.push_back(r["seed"].get<uint64_t>());
    times.push_back(r["timing_ms"]["total"].get<double>());
    const std::vector<RateCount> c = rate_counts(r);
    if (pooled.empty()) {
      pooled = c;
      for (auto& p : pooled) p.k = p.n = 0;
      per_seed.resize(c.size());
    }
    for (size_t i = 0; i < c.size(); ++i) {
      pooled[i].k += c[i].k;
      pooled[i].n += c[i].n;
      per_seed[i].push_back(c[i].n ? nlohmann::json(double(c[i].k) / double(c[i].n)) : nlohmann::json());
    }
    add_per_object(r, grasps, placements);
    add_failures_by_layer(r, failures);
  }
  nlohmann::json rows = nlohmann::json::array();
  for (size_t i = 0; i < pooled.size(); ++i) {
    nlohmann::json row = rate_json(pooled[i].k, pooled[i].n);
    row["experiment"] = pooled[i].name;
    row["paper"] = pooled[i].paper >= 0 ? nlohmann::json(pooled[i].paper) : nlohmann::json();
    row["target"] = pooled[i].target >= 0 ? nlohmann::json(pooled[i].target) : nlohmann::json();
    row["met"] = pooled[i].target < 0 || (pooled[i].n > 0 && row["interval"][0].get<double>() >= pooled[i].target);
    row["per_seed"] = per_seed[i];
    rows.push_back(row);
  }
  nlohmann::json per_object = {{"grasp_success", nlohmann::json::object()}, {"random_placements", nlohmann::json::object()}};
  for (const auto& [name, kn] : grasps) {
    per_object["grasp_success"][name] = rate_json(kn.first, kn.second);
    per_object["grasp_success"][name]["failures_by_layer"] = failures.count(name) ? nlohmann::json(failures.at(name))
                                                                                  : nlohmann::json::object();
  }
  for (const auto& [name, kn] : placements) per_object["random_placements"][name] = rate_json(kn.first, kn.second);
  double mean = 0;
  for (double t : times) mean += t / double(times.size());
  const grasp::Interval ti = grasp::bootstrap_mean_interval(times);
  return {{"seeds", seeds},
          {"interval", "95 %: Wilson score over the trials pooled across seeds (rates); percentile bootstrap over "
                       "the seeds (time)"},
          {"rows", rows},
          {"per_object", per_object},
          {"time_ms", {{"per_seed", times}, {"mean", mean}, {"interval", {ti.lo, ti.hi}},
                       {"target", grasp::paper::target::kTotalMs}, {"met", ti.hi <= grasp::paper::target::kTotalMs}}}};
}

// The end-to-end grasps as MuJoCo judged them (libgrasp_physics, include/grasp/physics.h), the
// geometric check's agreement with it per set (a 2x2 table) and the objects where they
// disagree most; or why there is none.
static std::string physics_section(const nlohmann::json& r) {
  std::ostringstream md;
  md << "## 5b. End-to-end grasps judged in physics (MuJoCo)\n\n";
  const std::string judge = r.value("judge", std::string("geometric"));
  if (!r["grasp_success"]["trained"].contains("physics")) {
    md << (judge == "geometric (built without MuJoCo)"
               ? "Not judged in physics: this grasp was built without libgrasp_physics (MuJoCo, Debian's "
                 "libmujoco-dev, was not found); the grasps above are judged by the geometric grasp check alone.\n"
               : "Not judged in physics (`--judge geometric`); the grasps above are judged by the geometric grasp "
                 "check alone.\n");
    return md.str();
  }
  const auto& pt = r["physics_trial"];
  char trial[900];
  std::snprintf(trial, sizeof trial,
                "Each executed grasp's planned pose tried in MuJoCo (include/grasp/physics.h) with %s, as a robot "
                "executes it: the open hand %g cm back along its approach moves in, the last millimetres in a guarded "
                "move at %g cm/s that stops at %g N of contact; the fingers close with %g N each on rubber pads (μ %g); "
                "the arm lifts %g cm at up to %g m/s² and holds %g s (objects of their measured mass where the mesh "
                "folder's masses.csv gives one, else %g kg/m³ of their volume). Two verdicts: **closed**, the paper's "
                "criterion (\"any form-closed grasp\": the fingers closed on the object from both sides, the object "
                "not pushed over), and **held** (lifted and held: off the table, the gripped point moved less than %g "
                "cm in the hand). ",
                (std::string(pt.value("hand", std::string("parallel_jaw")) == "barrett" ? "the Barrett BH8-280 (three fingers)"
                                                                                        : "the parallel jaw") +
                 (pt.value("collision", std::string("hull")) == "decomposed" ? ", objects as convex pieces"
                                                                             : ", objects as their convex hulls"))
                    .c_str(),
                100 * pt["approach_back_m"].get<double>(), 100 * pt["approach_speed_m_s"].get<double>(),
                pt["contact_force_n"].get<double>(), pt["grip_force_n"].get<double>(), pt["pad_friction"].get<double>(),
                100 * pt["lift_m"].get<double>(), pt["lift_accel_m_s2"].get<double>(), pt["hold_s"].get<double>(),
                pt["density_kg_m3"].get<double>(), 100 * pt["max_slip_m"].get<double>());
  md << trial
     << "A trial that was not executed (no orientation, unreachable) fails every judge. The geometric check's "
        "agreement with each verdict is the share of trials on which they say the same.\n\n"
        "| set | physics closed | physics held | geometric check | check and held: both | check only | held only | "
        "neither | agreement with held | agreement with closed |\n"
        "|---|---|---|---|---|---|---|---|---|---|\n";
  std::map<std::string, uint64_t> disagree;
  auto agreement_share = [](const nlohmann::json& a) {
    const uint64_t both = a["both_hold"], geo = a["geometric_only"], phys = a["physics_only"], none = a["neither"];
    const uint64_t n = both + geo + phys + none;
    char b[32];
    std::snprintf(b, sizeof b, "%.1f%%", n ? 100.0 * double(both + none) / double(n) : 0.0);
    return std::string(b);
  };
  for (const char* set : {"trained", "similar_novel", "completely_novel"}) {
    const auto& e = r["grasp_success"][set];
    const auto& p = e["physics"];
    const auto& a = p["agreement"];
    md << "| " << set << " | " << pct(p["closed"]["success"]) << " | " << pct(p["success"]) << " | " << pct(e["success"])
       << " | " << a["both_hold"].get<uint64_t>() << " | " << a["geometric_only"].get<uint64_t>() << " | "
       << a["physics_only"].get<uint64_t>() << " | " << a["neither"].get<uint64_t>() << " | " << agreement_share(a) << " | "
       << agreement_share(p["closed"]["agreement"]) << " |\n";
    for (const auto& [name, k] : p["disagreements_per_object"].items()) disagree[name] += k.get<uint64_t>();
  }
  std::vector<std::pair<uint64_t, std::string>> worst;
  for (const auto& [name, k] : disagree)
    if (k > 0) worst.push_back({k, name});
  std::sort(worst.begin(), worst.end(), [](const auto& x, const auto& y) { return x.first > y.first || (x.first == y.first && x.second < y.second); });
  if (!worst.empty()) {
    md << "\nWhere the check and held disagree most (trials):";
    for (size_t i = 0; i < worst.size() && i < 5; ++i) md << (i ? ", " : " ") << worst[i].second << " " << worst[i].first;
    md << ".\n";
  }
  md << "\nNot held, by reason:";
  for (const char* set : {"trained", "similar_novel", "completely_novel"})
    md << " " << set << " " << r["grasp_success"][set]["physics"]["failures"].dump() << ";";
  md << "\nNot closed, by reason:";
  for (const char* set : {"trained", "similar_novel", "completely_novel"})
    md << " " << set << " " << r["grasp_success"][set]["physics"]["closed"]["failures"].dump() << ";";
  md << "\n";
  if (r["grasp_success"]["trained"]["physics"].contains("recorded")) {
    md << "\n### Trials as MuJoCo ran them\n\n"
          "The first held and the first failed trial of each object, drawn by the simulator's renderer at the "
          "physics state (the end of the approach, closed, after the lift and hold; the hand's outline over it). "
          "Each strip's `.json` beside it holds the planned pose and every state at 20 ms to replay the trial.\n\n";
    for (const char* set : {"trained", "similar_novel", "completely_novel"})
      for (const auto& [name, list] : r["grasp_success"][set]["physics"]["recorded"].items())
        for (const auto& e : list) {
          char line[400];
          std::snprintf(line, sizeof line, "**%s**, turned %.0f°: %s ([trajectory](trials/%s))\n\n![%s](trials/%s)\n\n",
                        name.c_str(), e["theta_deg"].get<double>(), e["reason"].get<std::string>().c_str(),
                        e["json"].get<std::string>().c_str(), e["png"].get<std::string>().c_str(),
                        e["png"].get<std::string>().c_str());
          md << line;
        }
  }
  return md.str();
}

void write_report(const nlohmann::json& r, const std::string& folder) {
  std::ostringstream md;
  md << "# grasp demo report\n\n"
     << "Balaguer & Carpin's method, reproduced in the built-in simulator"
     << (r["quick"].get<bool>() ? " (**quick run**: reduced sizes, figures not comparable with the paper's)" : "")
     << ". Arm: " << r["arm"].get<std::string>() << ", seed " << r["seed"].get<uint64_t>() << ", "
     << r["seconds"].get<double>() << " s in all.\n\n"
     << "Every figure below was computed by this run (`grasp demo`); only the paper's own figures are typed in.\n\n";
  if (r.contains("over_seeds")) {
    std::string list;
    for (const auto& x : r["seeds"]) list += (list.empty() ? "" : ", ") + std::to_string(x.get<uint64_t>());
    md << "## Over " << r["seeds"].size() << " seeds (" << list << ")\n\n"
       << "Each seed simulates its own training set and draws its own placements; a rate pools every seed's "
          "trials, its 95 % interval is Wilson's score interval over them, and a target is met when the "
          "interval's lower bound reaches it.\n\n"
       << seeds_table(r, true)
       << "\n| object | end-to-end grasps held | 95 % interval | failures by the layer that lost them |\n"
          "|---|---|---|---|\n";
    for (const auto& [name, v] : r["over_seeds"]["per_object"]["grasp_success"].items()) {
      std::string lost;
      for (const auto& [layer, n] : v["failures_by_layer"].items())
        lost += (lost.empty() ? "" : "; ") + layer + " " + std::to_string(n.get<uint64_t>());
      md << "| " << name << " | " << v["successes"].get<uint64_t>() << " of " << v["trials"].get<uint64_t>() << " | "
         << interval_text(v) << " | " << lost << " |\n";
    }
    md << "\nThe sections below are seed " << r["seed"].get<uint64_t>() << "'s run; every seed's figures are in "
       << "results.json (`per_seed`).\n\n## Seed " << r["seed"].get<uint64_t>() << "\n\n";
  }
  md << table(r, true) << "\n";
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
     << "Each object at random (x, y, θ) on the table, x ∈ [" << GRASP_EVAL_PLACE_X_MIN << ", "
     << GRASP_EVAL_PLACE_X_MIN + GRASP_EVAL_PLACE_X_SPAN << "] m, y ∈ [" << signed_number(GRASP_EVAL_PLACE_Y_MIN) << ", "
     << signed_number(GRASP_EVAL_PLACE_Y_MIN + GRASP_EVAL_PLACE_Y_SPAN) << "] m, where the stereo camera "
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
  md << "\n" << physics_section(r);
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
  const std::string t = r.contains("over_seeds") ? "over " + std::to_string(r["seeds"].size()) + " seeds:\n" +
                                                     seeds_table(r, false)
                                               : table(r, false);
  std::printf("\n%s\nreport: %s/report.md, results: %s/results.json\n", t.c_str(), folder.c_str(), folder.c_str());
}

}  // namespace cli
