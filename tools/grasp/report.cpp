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

// Experiment 5's groups, by the name the report gives them.
struct NamedGroup {
  const char* name;
  const ev::GraspTrials& trials;
};
std::array<NamedGroup, 3> groups(const GraspSuccess& g) {
  return {{{"trained", g.trained}, {"similar_novel", g.similar_novel}, {"completely_novel", g.completely_novel}}};
}

// The summary's rows of end-to-end grasps judged in MuJoCo (grasp demo --judge physics): per
// set, the paper's verdict (closed: the fingers closed on the object from both sides, the
// object standing) and the practical one (held: lifted and held).
// The paper's figures compare with closed only (its criterion); held has the project's target.
struct PhysicsRow {
  int group;  // in groups()
  bool closed;
  const char* name;
  const char* agreement;  // the row of the check's agreement with this verdict
};
const PhysicsRow kPhysicsRows[] = {
    {0, true, "5. physics closed, trained objects", "5. check's agreement with closed, trained objects"},
    {1, true, "5. physics closed, similar novel objects", "5. check's agreement with closed, similar novel objects"},
    {2, true, "5. physics closed, completely novel objects",
     "5. check's agreement with closed, completely novel objects"},
    {0, false, "5. physics held, trained objects", "5. check's agreement with held, trained objects"},
    {1, false, "5. physics held, similar novel objects", "5. check's agreement with held, similar novel objects"},
    {2, false, "5. physics held, completely novel objects", "5. check's agreement with held, completely novel objects"}};

// One physics verdict of a group: held (the judge's own) or closed.
struct Verdict {
  uint64_t successes;
  double success;
  const ev::Agreement& agreement;
};
Verdict verdict(const ev::PhysicsVerdicts& p, bool closed) {
  if (closed) return {p.closed.successes, p.closed.success, p.closed.agreement};
  return {p.successes, p.success, p.agreement};
}

const char* const kGraspRows[] = {"5. grasp success, trained objects", "5. grasp success, similar novel objects",
                                  "5. grasp success, completely novel objects"};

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

std::string pct(const std::optional<double>& x) { return x ? pct(*x) : "n/a"; }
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

std::vector<Row> rows(const DemoResults& r) {
  std::vector<Row> out;
  // The paper's figures and the targets are the results' own (eval/results.h, from
  // core/paper.h). `ours` none: no object of the kind was in the run.
  auto add = [&](const std::string& name, const std::optional<double>& ours, double paper, double target) {
    if (!ours) out.push_back({name, "n/a", pct(paper), "—", true});
    else out.push_back({name, pct(*ours), pct(paper), "≥ " + pct(target), *ours >= target});
  };
  const ev::Classification& loo = r.leave_one_out;
  add("1. leave-one-out classification", loo.accuracy, loo.paper, loo.target);
  const ev::Placements& rp = r.random_placements;
  add("2. random placements, trained objects", rp.accuracy, rp.paper, rp.target);
  const ev::Novel& no = r.novel_objects;
  add("3. novel objects taken for their similar class", no.similar_taken_for_their_class, no.paper, 0.0);
  out.back().target = "—";
  const ev::Rotation& ro = r.rotation;
  add("4. rotation within one step, asymmetric", ro.asymmetric.share(), ro.paper_asymmetric, ro.target_asymmetric);
  add("4. rotation within one step, partially symmetric", ro.partially_symmetric.share(), ro.paper_partially_symmetric,
      ro.target_partially_symmetric);
  const auto sets = groups(r.grasp_success);
  for (size_t g = 0; g < sets.size(); ++g) add(kGraspRows[g], sets[g].trials.success, sets[g].trials.paper, sets[g].trials.target);
  for (const PhysicsRow& p : kPhysicsRows) {
    const ev::GraspTrials& e = sets[size_t(p.group)].trials;
    if (!e.physics) continue;
    add(p.name, verdict(*e.physics, p.closed).success, e.paper, e.target);
    if (!p.closed) out.back().paper = "—";
  }
  const ev::Timing& t = r.timing_ms;
  const double target_ms = grasp::paper::target::kTotalMs;
  char target[32];
  std::snprintf(target, sizeof target, "≤ %g ms", target_ms);
  out.push_back({"6. time per grasp (median, total)", ms(t.total), ms(t.paper.at("total")), target, t.total <= target_ms});
  return out;
}

std::string table(const DemoResults& r, bool markdown) {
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

std::string matrix_md(const ev::Confusion& m, const std::vector<std::string>& rows_names,
                      const std::vector<std::string>& col_names) {
  std::ostringstream s;
  s << "| true \\ predicted |";
  for (const auto& c : col_names) s << " " << c << " |";
  s << "\n|---|";
  for (size_t i = 0; i < col_names.size(); ++i) s << "---|";
  s << "\n";
  for (size_t r = 0; r < rows_names.size(); ++r) {
    s << "| " << rows_names[r] << " |";
    for (size_t c = 0; c < col_names.size(); ++c) s << " " << m.at(r).at(c) << " |";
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
std::vector<RateCount> rate_counts(const DemoResults& r) {
  std::vector<RateCount> out;
  const ev::Classification& loo = r.leave_one_out;
  RateCount c{"1. leave-one-out classification", 0, 0, loo.paper, loo.target};
  for (size_t i = 0; i < loo.confusion.size(); ++i)
    for (size_t j = 0; j < loo.confusion[i].size(); ++j) {
      c.n += loo.confusion[i][j];
      if (i == j) c.k += loo.confusion[i][j];
    }
  out.push_back(c);
  const ev::Placements& rp = r.random_placements;
  c = {"2. random placements, trained objects", 0, rp.trials, rp.paper, rp.target};
  for (size_t i = 0; i < rp.confusion.size() && i < rp.confusion[i].size(); ++i) c.k += rp.confusion[i][i];
  out.push_back(c);
  c = {"3. novel objects taken for their similar class", 0, 0, r.novel_objects.paper, -1};
  for (const auto& [name, v] : r.novel_objects.association) {
    if (v.similar_to.empty()) continue;
    for (const auto& [cls, n] : v.taken_for) {
      c.n += uint64_t(n);
      if (cls == v.similar_to) c.k += uint64_t(n);
    }
  }
  out.push_back(c);
  const ev::Rotation& ro = r.rotation;
  out.push_back({"4. rotation within one step, asymmetric", ro.asymmetric.k, ro.asymmetric.n, ro.paper_asymmetric,
                 ro.target_asymmetric});
  out.push_back({"4. rotation within one step, partially symmetric", ro.partially_symmetric.k, ro.partially_symmetric.n,
                 ro.paper_partially_symmetric, ro.target_partially_symmetric});
  const auto sets = groups(r.grasp_success);
  for (size_t g = 0; g < sets.size(); ++g) {
    const ev::GraspTrials& e = sets[g].trials;
    out.push_back({kGraspRows[g], e.successes, e.trials, e.paper, e.target});
  }
  for (const PhysicsRow& p : kPhysicsRows) {
    const ev::GraspTrials& e = sets[size_t(p.group)].trials;
    if (e.physics)
      out.push_back({p.name, verdict(*e.physics, p.closed).successes, e.physics->trials, p.closed ? e.paper : -1, e.target});
  }
  // How often the geometric check says what each physics verdict says (no paper figure).
  for (const PhysicsRow& p : kPhysicsRows) {
    const ev::GraspTrials& e = sets[size_t(p.group)].trials;
    if (e.physics) out.push_back({p.agreement, verdict(*e.physics, p.closed).agreement.agree(), e.physics->trials, -1, -1});
  }
  return out;
}

using KofN = std::map<std::string, std::pair<uint64_t, uint64_t>>;

// Per object of one run: end-to-end grasps that held, and random placements classified right.
void add_per_object(const DemoResults& r, KofN& grasps, KofN& placements) {
  for (const NamedGroup& g : groups(r.grasp_success))
    for (const auto& [name, held] : g.trials.per_object_successes) {
      grasps[name].first += uint64_t(held);
      grasps[name].second += uint64_t(g.trials.trials_per_object);
    }
  const ev::Placements& rp = r.random_placements;
  const std::vector<std::string>& classes = r.leave_one_out.classes;
  for (size_t i = 0; i < rp.confusion.size() && i < classes.size(); ++i) {
    uint64_t row = 0;
    for (const uint32_t v : rp.confusion[i]) row += v;
    placements[classes[i]].first += i < rp.confusion[i].size() ? rp.confusion[i][i] : 0;
    placements[classes[i]].second += row;
  }
}

// Which layer lost each failed end-to-end grasp of one run, per object: layer 1 when the
// object was taken for a class other than its own (trained) or the one it resembles (similar
// novel); layer 2 when, taken for its own class, its rotation was off by more than one and a
// half view steps; else layer 3 and the execution, by the grasp check's reason. Completely
// novel objects have no expected class: their failures count by reason.
void add_failures_by_layer(const DemoResults& r, std::map<std::string, std::map<std::string, uint64_t>>& out) {
  const double step = r.rotation.step_deg;
  for (const NamedGroup& g : groups(r.grasp_success)) {
    for (const ev::FailedTrial& t : g.trials.failed_trials) {
      std::string expected;
      if (std::string(g.name) == "trained") expected = t.object;
      else if (const auto it = r.novel_objects.association.find(t.object); it != r.novel_objects.association.end())
        expected = it->second.similar_to;
      std::string layer;
      if (!expected.empty() && t.class_name != expected) layer = "layer 1 (taken for " + t.class_name + ")";
      else if (t.rotation_error_deg && !grasp_eval_within_step(*t.rotation_error_deg, step))
        layer = "layer 2 (rotation)";
      else layer = "layer 3 / execution (" + t.reason + ")";
      ++out[t.object][layer];
    }
  }
}

PooledRate pooled(uint64_t k, uint64_t n) {
  const grasp::Interval ci = grasp::wilson_interval(k, n);
  return {k, n, {ci.lo, ci.hi}};
}

std::string interval_text(const PooledRate& rate) {
  char b[64];
  std::snprintf(b, sizeof b, "%.1f–%.1f%%", 100 * rate.interval[0], 100 * rate.interval[1]);
  return b;
}

std::string seeds_table(const OverSeeds& os, bool markdown) {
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
  for (const SeedRow& row : os.rows) {
    std::string per_seed;
    for (const auto& x : row.per_seed) per_seed += (per_seed.empty() ? "" : " ") + pct(x);
    const std::string paper = row.paper ? pct(*row.paper) : "—";
    const bool has_target = row.target.has_value();
    const std::string target = has_target ? "≥ " + pct(*row.target) : "—";
    const std::string verdict = !has_target ? "" : row.met ? "met" : "**missed**";
    if (markdown)
      s << "| " << row.experiment << " | " << pct(row.pooled.rate()) << " | " << interval_text(row.pooled) << " | "
        << row.pooled.trials << " | " << per_seed << " | " << paper << " | " << target << " | " << verdict << " |\n";
    else {
      std::snprintf(line, sizeof line, "%-58s %9s %16s %7llu %9s %10s %s\n", row.experiment.c_str(),
                    pct(row.pooled.rate()).c_str(), interval_text(row.pooled).c_str(),
                    static_cast<unsigned long long>(row.pooled.trials), paper.c_str(), target.c_str(),
                    has_target && !row.met ? "  (missed at the lower bound)" : "");
      s << line;
    }
  }
  char b[200];
  std::snprintf(b, sizeof b, "6. time per grasp (median, total): mean of the seeds' medians %.3f ms, 95%% bootstrap "
                             "interval %.3f–%.3f ms (target ≤ %g ms: %s)\n",
                os.time_ms_mean, os.time_ms_interval[0], os.time_ms_interval[1], grasp::paper::target::kTotalMs,
                os.time_met ? "met" : "missed");
  s << (markdown ? "\n" : "") << b;
  return s.str();
}

// The end-to-end grasps as MuJoCo judged them (libgrasp_physics, include/grasp/physics.h), the
// geometric check's agreement with it per set (a 2x2 table) and the objects where they
// disagree most; or why there is none.
std::string physics_section(const DemoResults& r) {
  std::ostringstream md;
  md << "## 5b. End-to-end grasps judged in physics (MuJoCo)\n\n";
  if (!r.grasp_success.trained.physics) {
    md << (r.judge == "geometric (built without MuJoCo)"
               ? "Not judged in physics: this grasp was built without libgrasp_physics (MuJoCo, Debian's "
                 "libmujoco-dev, was not found); the grasps above are judged by the geometric grasp check alone.\n"
               : "Not judged in physics (`--judge geometric`); the grasps above are judged by the geometric grasp "
                 "check alone.\n");
    return md.str();
  }
  if (!r.physics_trial) throw Failure("the results hold physics verdicts without the physics trial's settings");
  const PhysicsTrial& pt = *r.physics_trial;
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
                (std::string(pt.hand == "barrett" ? "the Barrett BH8-280 (three fingers)" : "the parallel jaw") +
                 (pt.collision == "decomposed" ? ", objects as convex pieces" : ", objects as their convex hulls"))
                    .c_str(),
                100 * pt.approach_back_m, 100 * pt.approach_speed_m_s, pt.contact_force_n, pt.grip_force_n,
                pt.pad_friction, 100 * pt.lift_m, pt.lift_accel_m_s2, pt.hold_s, pt.density_kg_m3,
                100 * pt.max_slip_m);
  md << trial
     << "A trial that was not executed (no orientation, unreachable) fails every judge. The geometric check's "
        "agreement with each verdict is the share of trials on which they say the same.\n\n"
        "| set | physics closed | physics held | geometric check | check and held: both | check only | held only | "
        "neither | agreement with held | agreement with closed |\n"
        "|---|---|---|---|---|---|---|---|---|---|\n";
  std::map<std::string, uint64_t> disagree;
  auto agreement_share = [](const ev::Agreement& a) {
    const uint64_t n = a.trials();
    char b[32];
    std::snprintf(b, sizeof b, "%.1f%%", n ? 100.0 * double(a.agree()) / double(n) : 0.0);
    return std::string(b);
  };
  const auto sets = groups(r.grasp_success);
  for (const NamedGroup& g : sets) {
    if (!g.trials.physics) throw Failure(std::string("the results hold no physics verdicts of the ") + g.name + " objects");
    const ev::PhysicsVerdicts& p = *g.trials.physics;
    const ev::Agreement& a = p.agreement;
    md << "| " << g.name << " | " << pct(p.closed.success) << " | " << pct(p.success) << " | " << pct(g.trials.success)
       << " | " << a.both_hold << " | " << a.geometric_only << " | " << a.physics_only << " | " << a.neither << " | "
       << agreement_share(a) << " | " << agreement_share(p.closed.agreement) << " |\n";
    for (const auto& [name, k] : p.disagreements_per_object) disagree[name] += uint64_t(k);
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
  for (const NamedGroup& g : sets) md << " " << g.name << " " << nlohmann::json(g.trials.physics->failures).dump() << ";";
  md << "\nNot closed, by reason:";
  for (const NamedGroup& g : sets)
    md << " " << g.name << " " << nlohmann::json(g.trials.physics->closed.failures).dump() << ";";
  md << "\n";
  if (r.grasp_success.trained.physics->recorded) {
    md << "\n### Trials as MuJoCo ran them\n\n"
          "The first held and the first failed trial of each object, drawn by the simulator's renderer at the "
          "physics state (the end of the approach, closed, after the lift and hold; the hand's outline over it). "
          "Each strip's `.json` beside it holds the planned pose and every state at 20 ms to replay the trial.\n\n";
    for (const NamedGroup& g : sets) {
      if (!g.trials.physics->recorded) continue;
      for (const auto& [name, list] : *g.trials.physics->recorded)
        for (const ev::RecordedTrial& e : list) {
          char line[400];
          std::snprintf(line, sizeof line, "**%s**, turned %.0f°: %s ([trajectory](trials/%s))\n\n![%s](trials/%s)\n\n",
                        name.c_str(), e.theta_deg, e.reason.c_str(), e.json.c_str(), e.png.c_str(), e.png.c_str());
          md << line;
        }
    }
  }
  return md.str();
}

}  // namespace

OverSeeds over_seeds(const std::vector<DemoResults>& runs) {
  std::vector<RateCount> pooled_counts;
  std::vector<std::vector<std::optional<double>>> per_seed;
  KofN grasps, placements;
  std::map<std::string, std::map<std::string, uint64_t>> failures;
  OverSeeds out;
  for (const DemoResults& r : runs) {
    out.seeds.push_back(r.seed);
    out.time_ms_per_seed.push_back(r.timing_ms.total);
    const std::vector<RateCount> c = rate_counts(r);
    if (pooled_counts.empty()) {
      pooled_counts = c;
      for (auto& p : pooled_counts) p.k = p.n = 0;
      per_seed.resize(c.size());
    }
    if (c.size() != pooled_counts.size()) throw Failure("the seeds' runs do not give the same rows");
    for (size_t i = 0; i < c.size(); ++i) {
      pooled_counts[i].k += c[i].k;
      pooled_counts[i].n += c[i].n;
      per_seed[i].push_back(c[i].n ? std::optional<double>(double(c[i].k) / double(c[i].n)) : std::nullopt);
    }
    add_per_object(r, grasps, placements);
    add_failures_by_layer(r, failures);
  }
  for (size_t i = 0; i < pooled_counts.size(); ++i) {
    const RateCount& p = pooled_counts[i];
    SeedRow row;
    row.experiment = p.name;
    row.pooled = pooled(p.k, p.n);
    if (p.paper >= 0) row.paper = p.paper;
    if (p.target >= 0) row.target = p.target;
    row.met = p.target < 0 || (p.n > 0 && row.pooled.interval[0] >= p.target);
    row.per_seed = per_seed[i];
    out.rows.push_back(std::move(row));
  }
  for (const auto& [name, kn] : grasps) {
    ObjectOverSeeds& o = out.grasps[name];
    o.pooled = pooled(kn.first, kn.second);
    const auto it = failures.find(name);
    o.failures_by_layer = it != failures.end() ? it->second : std::map<std::string, uint64_t>{};
  }
  for (const auto& [name, kn] : placements) out.placements[name].pooled = pooled(kn.first, kn.second);
  for (double t : out.time_ms_per_seed) out.time_ms_mean += t / double(out.time_ms_per_seed.size());
  const grasp::Interval ti = grasp::bootstrap_mean_interval(out.time_ms_per_seed);
  out.time_ms_interval = {ti.lo, ti.hi};
  out.time_met = ti.hi <= grasp::paper::target::kTotalMs;
  return out;
}

void write_report(const DemoResults& r, const std::string& folder) {
  std::ostringstream md;
  md << "# grasp demo report\n\n"
     << "Balaguer & Carpin's method, reproduced in the built-in simulator"
     << (r.quick ? " (**quick run**: reduced sizes, figures not comparable with the paper's)" : "")
     << ". Arm: " << r.arm << ", seed " << r.seed << ", " << r.seconds << " s in all.\n\n"
     << "Every figure below was computed by this run (`grasp demo`); only the paper's own figures are typed in.\n\n";
  if (r.over_seeds) {
    const OverSeeds& os = *r.over_seeds;
    std::string list;
    for (const uint64_t x : os.seeds) list += (list.empty() ? "" : ", ") + std::to_string(x);
    md << "## Over " << os.seeds.size() << " seeds (" << list << ")\n\n"
       << "Each seed simulates its own training set and draws its own placements; a rate pools every seed's "
          "trials, its 95 % interval is Wilson's score interval over them, and a target is met when the "
          "interval's lower bound reaches it.\n\n"
       << seeds_table(os, true)
       << "\n| object | end-to-end grasps held | 95 % interval | failures by the layer that lost them |\n"
          "|---|---|---|---|\n";
    for (const auto& [name, v] : os.grasps) {
      std::string lost;
      if (v.failures_by_layer)
        for (const auto& [layer, n] : *v.failures_by_layer)
          lost += (lost.empty() ? "" : "; ") + layer + " " + std::to_string(n);
      md << "| " << name << " | " << v.pooled.successes << " of " << v.pooled.trials << " | " << interval_text(v.pooled)
         << " | " << lost << " |\n";
    }
    md << "\nThe sections below are seed " << r.seed << "'s run; every seed's figures are in "
       << "results.json (`per_seed`).\n\n## Seed " << r.seed << "\n\n";
  }
  md << table(r, true) << "\n";
  const TrainingSet& ts = r.training_set;
  const Training& tr = r.training;
  md << "## Training\n\n" << ts.views << " views and " << ts.demonstrations << " demonstrations of " << ts.objects.size()
     << " objects (paper: " << ts.paper_views << " views, " << thousands(ts.paper_demonstrations)
     << " demonstrations); trained in " << tr.seconds << " s. SVM chosen by cross-validation: polynomial degree "
     << tr.svm_degree << ", C " << tr.svm_c << ", coef0 " << tr.svm_coef0 << " (cross-validated accuracy "
     << pct(tr.cv_accuracy) << ", " << tr.support_vectors << " support vectors).";
  if (ts.physics_filter)
    md << " The teacher kept only demonstrations that hold (`--teacher-judge physics`): those the weight rule "
          "decides with room to spare, and of the rest those held in a MuJoCo trial ("
       << (*ts.physics_filter)[1] << " of " << (*ts.physics_filter)[0] << " trials).";
  md << " Demonstrations per class:";
  for (const auto& [name, n] : ts.demonstrations_per_class) md << " " << name << " " << n << ";";
  md << "\n\n";
  const std::vector<std::string>& classes = r.leave_one_out.classes;
  const ev::Placements& rp = r.random_placements;
  md << "## 1. Leave-one-out classification (paper Table 2)\n\n" << matrix_md(r.leave_one_out.confusion, classes, classes)
     << "\n## 2. Random placements (paper Table 3)\n\n"
     << "Each object at random (x, y, θ) on the table, x ∈ [" << GRASP_EVAL_PLACE_X_MIN << ", "
     << GRASP_EVAL_PLACE_X_MIN + GRASP_EVAL_PLACE_X_SPAN << "] m, y ∈ [" << signed_number(GRASP_EVAL_PLACE_Y_MIN) << ", "
     << signed_number(GRASP_EVAL_PLACE_Y_MIN + GRASP_EVAL_PLACE_Y_SPAN) << "] m, where the stereo camera "
     << "sees it: " << rp.redrawn_outside_stereo_view << " draws (of these and the "
     << "novel objects') had fewer than " << pct(rp.in_view_share)
     << " of the object's pixels measured — partly outside the right camera's view — and were drawn again.\n\n";
  std::vector<std::string> with_none = classes;
  with_none.push_back("none");
  md << matrix_md(rp.confusion, classes, with_none) << "\nRotation of correctly classified "
     << "placements within one step: asymmetric " << pct(rp.rotation_asymmetric) << ", partially symmetric "
     << pct(rp.rotation_partially_symmetric)
     << ".\n\n## 3. Novel objects (paper Table 4)\n\n| novel object | similar to | taken for |\n|---|---|---|\n";
  for (const auto& [name, v] : r.novel_objects.association) {
    std::string taken;
    for (const auto& [cls, n] : v.taken_for) taken += cls + " " + std::to_string(n) + ", ";
    if (!taken.empty()) taken.resize(taken.size() - 2);
    md << "| " << name << " | " << v.similar_to << " | " << taken << " |\n";
  }
  md << "\n## 4. Rotation (paper Fig. 9)\n\nLeave-one-out, error modulo each object's symmetry (solids of "
        "revolution excluded), one step = "
     << r.rotation.step_deg << "°. Errors per class (degrees) are in results.json.\n\n"
     << "## 5. End-to-end grasps\n\nThe chosen pose is executed in the simulator: inverse kinematics on the arm, a "
        "guarded approach along the tool axis, then the grasp check (no collision with table or object, contacts on "
        "both fingers inside the friction cone, width within the aperture). "
     << (r.fit_check
             ? "Layer 3 chose each demonstration with its fit check for the simulated hand "
               "(grasp_orient_options.hand_*: the nearest of 32 that spans the observed object within the "
               "aperture and meets contact patches facing the plates); `--no-fit-check` runs the paper's "
               "nearest demonstration."
             : "Layer 3 took the nearest demonstration, as the paper does (`--no-fit-check`).")
     << (r.prefer_centred ? " Of the first " + std::to_string(r.prefer_centred) +
                                " demonstrations that fit, layer 3 took the one whose closing axis passes nearest the "
                                "object's estimated centre of mass (`--prefer-centred`)."
                          : std::string())
     << (r.check_weight ? " The check (the teacher's too) also weighs the object (`--check-weight`): the pads' friction "
                          "carries its weight and resists its torque about the closing axis (grasp/sim.h, rule 7)."
                        : "")
     << "\n\n| set | success | failures |\n|---|---|---|\n";
  for (const NamedGroup& g : groups(r.grasp_success))
    md << "| " << g.name << " | " << pct(g.trials.success) << " of " << g.trials.trials << " | "
       << nlohmann::json(g.trials.failures).dump() << " |\n";
  md << "\n" << physics_section(r);
  const ev::Timing& t = r.timing_ms;
  md << "\n## 6. Time per grasp (paper Table 5, Matlab)\n\n| stage | ours (median of " << t.orients
     << ") | paper |\n|---|---|---|\n"
     << "| preprocessing (outlier removal) | " << ms(t.preprocess) << " | " << ms_1(t.paper.at("outlier_removal")) << " |\n"
     << "| classification | " << ms(t.classify) << " | " << ms_1(t.paper.at("classification")) << " |\n"
     << "| rotation (wrist) | " << ms(t.rotation) << " | " << ms_1(t.paper.at("wrist")) << " |\n"
     << "| nearest neighbour (approach) | " << ms(t.approach) << " | " << ms_1(t.paper.at("nearest_neighbour")) << " |\n"
     << "| inverse kinematics | " << ms(t.ik) << " | " << ms_1(t.paper.at("ik")) << " |\n"
     << "| total | " << ms(t.total) << " | " << ms_1(t.paper.at("total")) << " |\n\n"
     << "Timings are wall-clock medians on this machine, measured inside grasp_orient; `make bench` gives the "
        "benchmark figures.\n\n## Figures\n\n";
  if (r.figures)
    for (const std::string& f : *r.figures) md << "![" << f << "](" << f << ")\n\n";
  std::ofstream f(folder + "/report.md");
  f << md.str();
  if (!f) throw Failure("cannot write " + folder + "/report.md");
}

void print_summary(const DemoResults& r, const std::string& folder) {
  const std::string t = r.over_seeds ? "over " + std::to_string(r.over_seeds->seeds.size()) + " seeds:\n" +
                                           seeds_table(*r.over_seeds, false)
                                     : table(r, false);
  std::printf("\n%s\nreport: %s/report.md, results: %s/results.json\n", t.c_str(), folder.c_str(), folder.c_str());
}

}  // namespace cli
