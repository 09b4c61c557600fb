// Every stage of grasp_orient on its own, the whole call end to end (simulated 640x480 frames
// and the real stereo cloud), with the WAM arm, on two threads, and its allocations; training on
// the paper-size set and model load. Targets (issue 8) are in bench/RESULTS.md.
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <thread>
#include <time.h>
#include <limits>
#include <string>
#include <vector>

#include "alloc_hook.h"
#include "core/approach.h"
#include "core/feature.h"
#include "core/kdtree.h"
#include "core/model.h"
#include "core/preprocess.h"
#include "core/rotation.h"
#include "fixture.h"

namespace {

using bench::paper;
using bench::Query;

// The queries of the paper fixture, each preprocessed once (for the per-layer benchmarks).
struct Prepared {
  grasp::PreprocessResult object;
  grasp::FrameRef frame;
  grasp::CanonicalView view;
  std::vector<float> feature;
  Eigen::Vector3d grasp_point;
  grasp::SvmPrediction pred;
  double alpha_g = 0;
};

const std::vector<Prepared>& prepared() {
  static const std::vector<Prepared> v = [] {
    std::vector<Prepared> out;
    const grasp::Model& m = *paper().model;
    grasp::PreprocessWorkspace ws;
    std::vector<uint32_t> counts;
    std::vector<double> kernel;
    std::vector<uint32_t> votes;
    for (const Query& q : paper().queries) {
      Prepared p;
      p.grasp_point = Eigen::Vector3d(q.grasp_point[0], q.grasp_point[1], q.grasp_point[2]);
      grasp::preprocess(q.view(), &p.grasp_point, m.options.preprocess, m.seed, ws, p.object);
      p.feature.resize(grasp::feature_length(m.options.grid_size));
      p.frame = q.view();
      grasp::object_view(p.frame, p.object, p.view);
      grasp::grid_feature(p.view, m.options.grid_size, p.feature.data(), counts);
      p.pred = m.classifier.predict(p.feature.data(), kernel, votes);
      const grasp::ShapeSignature s = grasp::shape_signature(p.view, m.options.rotation.normalize_moments);
      std::vector<float> rf(grasp::rotation_feature_length(m.options.grid_size));
      grasp::rotation_feature(p.feature.data(), m.options.grid_size, rf.data());
      p.alpha_g = grasp::wrap_angle_2pi(
          grasp::estimate_rotation(s, rf.data(), m.rotation_views(p.pred.label), m.options.rotation).alpha +
          p.view.bearing);
      out.push_back(std::move(p));
    }
    return out;
  }();
  return v;
}

// ---------------------------------------------------------------------------------------------
// Stages

// Preprocessing of the simulated frames, in turn, with `options` (null: the model's).
void preprocess_sim(benchmark::State& state, const grasp_preprocess_options* options) {
  auto& P = paper();
  std::vector<grasp_frame> frames;
  for (const Query& q : P.queries) frames.push_back(q.frame());
  grasp_preprocess_result r;
  r.struct_size = sizeof r;
  size_t i = 0;
  uint64_t kept = 0;
  for (auto _ : state) {
    const size_t k = i++ % frames.size();
    bench::check(grasp_preprocess(P.ctx, &frames[k], P.queries[k].grasp_point, options, &r, nullptr), "grasp_preprocess");
    kept += r.kept;
  }
  state.counters["kept_points"] = double(kept) / double(state.iterations());
}

void BM_Preprocess_Sim640x480(benchmark::State& state) { preprocess_sim(state, nullptr); }
BENCHMARK(BM_Preprocess_Sim640x480)->Unit(benchmark::kMillisecond);

void BM_Preprocess_RealCloud(benchmark::State& state) {
  std::string why;
  const Query* q = bench::real_cloud(&why);
  if (!q) {
    state.SkipWithError(("real cloud " + why).c_str());
    return;
  }
  auto& P = paper();
  const grasp_frame f = q->frame();
  grasp_preprocess_result r;
  r.struct_size = sizeof r;
  for (auto _ : state) bench::check(grasp_preprocess(P.ctx, &f, q->grasp_point, nullptr, &r, nullptr), "grasp_preprocess");
  state.counters["kept_points"] = r.kept;
  state.counters["measured"] = r.measured;
}
BENCHMARK(BM_Preprocess_RealCloud)->Unit(benchmark::kMillisecond);

// The concavity cut (isolation in clutter, GRASP_CLUTTER_CONCAVITY_ANGLE): on the simulated frames (one
// object each), and on a real cluttered Kinect scene when ../shared's mOSD scenes are present
// (test57: 640 × 480, 16 objects; p_g on the box at pixel (460, 370)).
constexpr double kCut = GRASP_CLUTTER_CONCAVITY_ANGLE;

void BM_Preprocess_Sim640x480_ConcavityCut(benchmark::State& state) {
  grasp_preprocess_options o = GRASP_PREPROCESS_OPTIONS_INIT;
  o.concavity_angle = kCut;
  preprocess_sim(state, &o);
}
BENCHMARK(BM_Preprocess_Sim640x480_ConcavityCut)->Unit(benchmark::kMillisecond);

// The cluttered scene, read as `grasp segment --cloud` reads it; null (the reason in *why)
// when absent.
const Query* clutter_scene(std::string* why) {
  static std::string reason;
  static Query* q = []() -> Query* {
    auto* out = new Query;
    if (!bench::capture_query(GRASP_BENCH_SOURCE_DIR "/../shared/data/clouds/mosd/test57.pcd", "mosd_test57", out,
                              &reason)) {
      delete out;
      return nullptr;
    }
    const float* p = &out->xyz[(size_t(370) * out->width + 460) * 3];
    for (int k = 0; k < 3; ++k) out->grasp_point[k] = p[k];
    return out;
  }();
  if (!q && why) *why = reason;
  return q;
}

void preprocess_clutter(benchmark::State& state, double cut) {
  std::string why;
  const Query* q = clutter_scene(&why);
  if (!q) {
    state.SkipWithError(("clutter scene " + why).c_str());
    return;
  }
  auto& P = paper();
  const grasp_frame f = q->frame();
  grasp_preprocess_options o = GRASP_PREPROCESS_OPTIONS_INIT;
  o.concavity_angle = cut;
  grasp_preprocess_result r;
  r.struct_size = sizeof r;
  for (auto _ : state) bench::check(grasp_preprocess(P.ctx, &f, q->grasp_point, &o, &r, nullptr), "grasp_preprocess");
  state.counters["kept_points"] = r.kept;
  state.counters["measured"] = r.measured;
}
void BM_Preprocess_Clutter640x480(benchmark::State& state) { preprocess_clutter(state, 0); }
BENCHMARK(BM_Preprocess_Clutter640x480)->Unit(benchmark::kMillisecond);
void BM_Preprocess_Clutter640x480_ConcavityCut(benchmark::State& state) { preprocess_clutter(state, kCut); }
BENCHMARK(BM_Preprocess_Clutter640x480_ConcavityCut)->Unit(benchmark::kMillisecond);

void BM_Feature(benchmark::State& state) {
  const auto& pr = prepared();
  const grasp::Model& m = *paper().model;
  std::vector<float> f(grasp::feature_length(m.options.grid_size));
  std::vector<uint32_t> counts;
  grasp::CanonicalView view;
  size_t i = 0;
  for (auto _ : state) {  // the canonical view (viewpoint estimate included) and the grid
    const Prepared& p = pr[i++ % pr.size()];
    grasp::object_view(p.frame, p.object, view);
    grasp::grid_feature(view, m.options.grid_size, f.data(), counts);
    benchmark::DoNotOptimize(f.data());
  }
}
BENCHMARK(BM_Feature)->Unit(benchmark::kMicrosecond);

void BM_Classify(benchmark::State& state) {
  const auto& pr = prepared();
  const grasp::Model& m = *paper().model;
  std::vector<double> kernel;
  std::vector<uint32_t> votes;
  size_t i = 0;
  for (auto _ : state) {
    const Prepared& p = pr[i++ % pr.size()];
    benchmark::DoNotOptimize(m.classifier.predict(p.feature.data(), kernel, votes));
  }
  state.counters["support_vectors"] = double(m.classifier.support_vector_count());
}
BENCHMARK(BM_Classify)->Unit(benchmark::kMicrosecond);

void BM_FeatureAndClassify(benchmark::State& state) {  // what orient's ns_classify covers
  const auto& pr = prepared();
  const grasp::Model& m = *paper().model;
  std::vector<float> f(grasp::feature_length(m.options.grid_size));
  std::vector<uint32_t> counts, votes;
  std::vector<double> kernel;
  grasp::CanonicalView view;
  size_t i = 0;
  for (auto _ : state) {
    const Prepared& p = pr[i++ % pr.size()];
    grasp::object_view(p.frame, p.object, view);
    grasp::grid_feature(view, m.options.grid_size, f.data(), counts);
    benchmark::DoNotOptimize(m.classifier.predict(f.data(), kernel, votes));
  }
}
BENCHMARK(BM_FeatureAndClassify)->Unit(benchmark::kMicrosecond);

void BM_Rotation(benchmark::State& state) {
  const auto& pr = prepared();
  const grasp::Model& m = *paper().model;
  std::vector<float> rf(grasp::rotation_feature_length(m.options.grid_size));
  size_t i = 0;
  for (auto _ : state) {
    const Prepared& p = pr[i++ % pr.size()];
    const grasp::ShapeSignature s = grasp::shape_signature(p.view, m.options.rotation.normalize_moments);
    grasp::rotation_feature(p.feature.data(), m.options.grid_size, rf.data());  // as orient does
    benchmark::DoNotOptimize(grasp::estimate_rotation(s, rf.data(), m.rotation_views(p.pred.label), m.options.rotation));
  }
}
BENCHMARK(BM_Rotation)->Unit(benchmark::kMicrosecond);

void BM_Approach(benchmark::State& state) {
  const auto& pr = prepared();
  const grasp::Model& m = *paper().model;
  size_t i = 0;
  for (auto _ : state) {
    const Prepared& p = pr[i++ % pr.size()];
    benchmark::DoNotOptimize(m.approach.lookup({p.pred.label, p.alpha_g, p.grasp_point, p.object.mean}));
  }
}
BENCHMARK(BM_Approach)->Unit(benchmark::kMicrosecond);

// Layer 3 with the fit check for the Barrett (grasp_orient_options.hand_*): the normals of the
// sampled object points, then candidates tried (each measured, shifted, measured again) until
// one fits (up to 32, then up to 48 turned ones), as orient does. Arg: the aperture in mm
// (150: the Barrett; 20: a hand nothing fits, the worst case). Counters: the mean number
// tried, and the share of lookups that found a fit.
void BM_ApproachFitCheck(benchmark::State& state) {
  const auto& pr = prepared();
  const grasp::Model& m = *paper().model;
  grasp::HandFit hand;
  hand.max_aperture = double(state.range(0)) / 1000;
  hand.friction = 0.5;
  std::vector<Eigen::Vector3f> points;
  std::vector<uint32_t> pixels;
  size_t i = 0, tried = 0, fits = 0, calls = 0;
  for (auto _ : state) {
    const Prepared& p = pr[i++ % pr.size()];
    const Eigen::Vector3d* viewpoint = p.view.from_viewpoint ? &p.view.viewpoint : nullptr;
    const grasp::FitCloud cloud = grasp::fit_samples(p.object, points, pixels);
    const grasp::FrameNormals normals(p.frame, p.object, viewpoint, cloud.points, cloud.pixels);
    const grasp::ApproachResult r = grasp::approach(m.approach, {p.pred.label, p.alpha_g, p.grasp_point, p.object.mean}, hand,
                                                    {cloud.points, cloud.count, &normals, viewpoint});
    tried += r.fit_tried;
    fits += r.fits;
    ++calls;
    benchmark::DoNotOptimize(r);
  }
  state.counters["tried"] = double(tried) / double(std::max<size_t>(calls, 1));
  state.counters["fit_share"] = double(fits) / double(std::max<size_t>(calls, 1));
}
BENCHMARK(BM_ApproachFitCheck)->Arg(150)->Arg(20)->Unit(benchmark::kMicrosecond);

void BM_RotationAndApproach(benchmark::State& state) {
  const auto& pr = prepared();
  const grasp::Model& m = *paper().model;
  std::vector<float> rf(grasp::rotation_feature_length(m.options.grid_size));
  size_t i = 0;
  for (auto _ : state) {
    const Prepared& p = pr[i++ % pr.size()];
    const grasp::ShapeSignature s = grasp::shape_signature(p.view, m.options.rotation.normalize_moments);
    grasp::rotation_feature(p.feature.data(), m.options.grid_size, rf.data());
    const grasp::RotationEstimate r =
        grasp::estimate_rotation(s, rf.data(), m.rotation_views(p.pred.label), m.options.rotation);
    const double alpha_g = grasp::wrap_angle_2pi(r.alpha + p.view.bearing);  // as orient does
    benchmark::DoNotOptimize(m.approach.lookup({p.pred.label, alpha_g, p.grasp_point, p.object.mean}));
  }
}
BENCHMARK(BM_RotationAndApproach)->Unit(benchmark::kMicrosecond);

// kd-tree vs brute force over every demonstration position of the model (24k points), the
// queries being the demonstrations' own positions jittered by 1 cm.
struct NnSet {
  std::vector<Eigen::Vector3f> points, queries;
  grasp::KdTree3 tree;
};
const NnSet& nn_set(size_t n) {
  static std::vector<std::unique_ptr<NnSet>> cache;
  for (auto& c : cache)
    if (c->points.size() == n) return *c;
  auto s = std::make_unique<NnSet>();
  const auto& recs = paper().model->approach.records();
  uint64_t x = 88172645463325252ull;
  auto rnd = [&] {
    x ^= x << 13, x ^= x >> 7, x ^= x << 17;
    return float(double(x >> 11) / double(1ull << 53)) - 0.5f;
  };
  for (size_t i = 0; i < n; ++i) {
    const auto& r = recs[i % recs.size()];
    s->points.push_back(r.relative_position.cast<float>() + Eigen::Vector3f(rnd(), rnd(), rnd()) * (i < recs.size() ? 0.f : 0.02f));
  }
  for (size_t i = 0; i < 1024; ++i)
    s->queries.push_back(s->points[(i * 7919) % n] + Eigen::Vector3f(rnd(), rnd(), rnd()) * 0.02f);
  s->tree = grasp::KdTree3(s->points);
  cache.push_back(std::move(s));
  return *cache.back();
}

void BM_KdTreeNearest(benchmark::State& state) {
  const NnSet& s = nn_set(size_t(state.range(0)));
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(s.tree.nearest(s.queries[i++ & 1023]));
}
BENCHMARK(BM_KdTreeNearest)->Arg(2000)->Arg(24004)->Arg(240040)->Unit(benchmark::kMicrosecond);

void BM_BruteForceNearest(benchmark::State& state) {
  const NnSet& s = nn_set(size_t(state.range(0)));
  size_t i = 0;
  for (auto _ : state) {
    const Eigen::Vector3f& q = s.queries[i++ & 1023];
    float best = std::numeric_limits<float>::infinity();
    int64_t bi = -1;
    for (size_t k = 0; k < s.points.size(); ++k) {
      const float d = (s.points[k] - q).squaredNorm();
      if (d < best) best = d, bi = int64_t(k);
    }
    benchmark::DoNotOptimize(bi);
  }
}
BENCHMARK(BM_BruteForceNearest)->Arg(2000)->Arg(24004)->Arg(240040)->Unit(benchmark::kMicrosecond);

// ---------------------------------------------------------------------------------------------
// IK on the WAM preset: the poses orient chose for the queries (reachable ones), seeded with the
// arm's current joints; and an unreachable pose (2 m away), which runs to the iteration cap.

grasp_arm* wam() {
  static grasp_arm* arm = [] {
    grasp_arm* a = nullptr;
    bench::check(grasp_arm_open("arm_dh", "{\"preset\": \"wam7\"}", &a), "grasp_arm_open(arm_dh, wam7)");
    return a;
  }();
  return arm;
}

struct IkPoses {
  std::vector<std::vector<double>> reachable;  // 16 each
  uint32_t dof = 0;
};
const IkPoses& ik_poses() {
  static const IkPoses p = [] {
    IkPoses out;
    auto& P = paper();
    grasp_arm_info info = GRASP_ARM_INFO_INIT;
    bench::check(grasp_arm_describe(wam(), &info), "grasp_arm_describe");
    out.dof = info.dof;
    std::vector<double> q(info.dof);
    for (const Query& qu : P.queries) {
      grasp_orient_result r;
      r.struct_size = sizeof r;
      const grasp_frame f = qu.frame();
      bench::check(grasp_orient(P.ctx, &f, qu.grasp_point, nullptr, &r), "grasp_orient");
      if (grasp_arm_ik(wam(), r.pose, nullptr, q.data(), info.dof) == GRASP_OK)
        out.reachable.emplace_back(r.pose, r.pose + 16);
    }
    return out;
  }();
  return p;
}

void BM_IK_Wam7(benchmark::State& state) {
  const IkPoses& p = ik_poses();
  if (p.reachable.empty()) {
    state.SkipWithError("no reachable pose among the queries");
    return;
  }
  std::vector<double> q(p.dof);
  size_t i = 0;
  for (auto _ : state)
    bench::check(grasp_arm_ik(wam(), p.reachable[i++ % p.reachable.size()].data(), nullptr, q.data(), p.dof), "grasp_arm_ik");
  state.counters["poses"] = double(p.reachable.size());
}
BENCHMARK(BM_IK_Wam7)->Unit(benchmark::kMicrosecond);

void BM_IK_Wam7_UnreachableCap(benchmark::State& state) {
  const IkPoses& p = ik_poses();
  double pose[16] = {1, 0, 0, 2.5, 0, 1, 0, 0, 0, 0, 1, 0.3, 0, 0, 0, 1};
  std::vector<double> q(p.dof);
  for (auto _ : state) {
    const int st = grasp_arm_ik(wam(), pose, nullptr, q.data(), p.dof);
    if (st != GRASP_E_UNREACHABLE) {
      state.SkipWithError("the 2.5 m pose was not reported unreachable");
      return;
    }
  }
}
BENCHMARK(BM_IK_Wam7_UnreachableCap)->Unit(benchmark::kMillisecond)->Iterations(3);

// ---------------------------------------------------------------------------------------------
// End to end

// The paper-size model trained with the concavity cut (orient uses the model's preprocessing).
grasp_ctx* cut_ctx() {
  static grasp_ctx* ctx = [] {
    auto& P = paper();
    grasp_ctx* c = nullptr;
    bench::check(grasp_ctx_create(&c, GRASP_API_VERSION, nullptr), "grasp_ctx_create");
    grasp_preprocess_options pre = GRASP_PREPROCESS_OPTIONS_INIT;
    pre.concavity_angle = kCut;
    grasp_train_options t = GRASP_TRAIN_OPTIONS_INIT;
    t.preprocess = &pre;
    bench::check(grasp_train(c, P.dataset, &t, nullptr, nullptr), "grasp_train (concavity cut)");
    return c;
  }();
  return ctx;
}

void orient_loop(benchmark::State& state, const std::vector<const Query*>& qs, const grasp_orient_options* oo,
                 grasp_ctx* ctx = nullptr) {
  auto& P = paper();
  if (!ctx) ctx = P.ctx;
  std::vector<grasp_frame> frames;
  for (const Query* q : qs) frames.push_back(q->frame());
  grasp_orient_result r;
  r.struct_size = sizeof r;
  size_t i = 0;
  uint64_t pre = 0, cls = 0, rot = 0, app = 0, ik = 0;
  for (auto _ : state) {
    const size_t k = i++ % frames.size();
    bench::check(grasp_orient(ctx, &frames[k], qs[k]->grasp_point, oo, &r), "grasp_orient");
    pre += r.ns_preprocess, cls += r.ns_classify, rot += r.ns_rotation, app += r.ns_approach, ik += r.ns_ik;
  }
  const double n = double(state.iterations()) * 1e3;  // → µs per call
  state.counters["us_preprocess"] = double(pre) / n;
  state.counters["us_classify"] = double(cls) / n;
  state.counters["us_rotation"] = double(rot) / n;
  state.counters["us_approach"] = double(app) / n;
  if (oo) state.counters["us_ik"] = double(ik) / n;
}

std::vector<const Query*> sim_queries() {
  std::vector<const Query*> v;
  for (const Query& q : paper().queries) v.push_back(&q);
  return v;
}

void BM_Orient_Sim640x480(benchmark::State& state) { orient_loop(state, sim_queries(), nullptr); }
BENCHMARK(BM_Orient_Sim640x480)->Unit(benchmark::kMillisecond);

void BM_Orient_Sim640x480_ConcavityCut(benchmark::State& state) {
  orient_loop(state, sim_queries(), nullptr, cut_ctx());
}
BENCHMARK(BM_Orient_Sim640x480_ConcavityCut)->Unit(benchmark::kMillisecond);

void BM_Orient_Clutter640x480_ConcavityCut(benchmark::State& state) {
  std::string why;
  const Query* q = clutter_scene(&why);
  if (!q) {
    state.SkipWithError(("clutter scene " + why).c_str());
    return;
  }
  orient_loop(state, {q}, nullptr, cut_ctx());
}
BENCHMARK(BM_Orient_Clutter640x480_ConcavityCut)->Unit(benchmark::kMillisecond);

void BM_Orient_Sim640x480_Wam7(benchmark::State& state) {
  grasp_orient_options oo = GRASP_ORIENT_OPTIONS_INIT;
  oo.arm = wam();
  orient_loop(state, sim_queries(), &oo);
}
BENCHMARK(BM_Orient_Sim640x480_Wam7)->Unit(benchmark::kMillisecond);

void BM_Orient_RealCloud(benchmark::State& state) {
  std::string why;
  const Query* q = bench::real_cloud(&why);
  if (!q) {
    state.SkipWithError(("real cloud " + why).c_str());
    return;
  }
  paper();
  orient_loop(state, {q}, nullptr);
}
BENCHMARK(BM_Orient_RealCloud)->Unit(benchmark::kMillisecond);

// Throughput on one shared context: items_per_second with 1 and 2 threads (real time).
void BM_Orient_Threads(benchmark::State& state) {
  // The fixture is built before any benchmark starts (bench_main.cpp).
  auto& P = paper();
  std::vector<grasp_frame> frames;
  for (const Query& q : P.queries) frames.push_back(q.frame());
  grasp_orient_result r;
  r.struct_size = sizeof r;
  size_t i = size_t(state.thread_index());
  for (auto _ : state) {
    const size_t k = i++ % frames.size();
    bench::check(grasp_orient(P.ctx, &frames[k], P.queries[k].grasp_point, nullptr, &r), "grasp_orient");
  }
  state.SetItemsProcessed(int64_t(state.iterations()));
}
BENCHMARK(BM_Orient_Threads)->Threads(1)->Threads(2)->UseRealTime()->Unit(benchmark::kMillisecond);

// The same as one unambiguous ratio: K calls on one thread against K calls on each of two
// threads at once (std::thread, each warmed up first, released together), on one context:
// speedup = 2 t1 / t2. Reported as the counter `speedup` (target ≥ 1.8). Beside it, what the
// machine gives at that moment: the same ratio for a loop of pure arithmetic (no memory, nothing
// shared) — `machine_speedup` —, for reads of a private L2-sized and of a private 64 MB buffer
// (`cache_speedup`, `memory_speedup`; buffer_unit below), and each thread's CPU time per call
// with one and with two threads: shared-state contention (a lock, a bouncing cache line) would
// raise the CPU time per call or open a gap between speedup and the machine's ratios; a machine
// that cannot give a second core (or its caches and memory) shows neither and lowers them all.
struct ThreadRun {
  double wall_s = 0;
  double cpu_s_per_unit = 0;  // mean over threads of thread CPU time / units
};

double thread_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

// `threads` threads each run `units` calls of work(thread, unit), released together.
template <typename Work>
ThreadRun run_threads(int threads, int units, Work work) {
  std::atomic<int> ready{0};
  std::atomic<bool> go{false};
  std::vector<double> cpu(size_t(threads), 0.0);
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t)
    pool.emplace_back([&, t] {
      work(t, -1);  // warm-up
      ready.fetch_add(1);
      while (!go.load()) std::this_thread::yield();
      const double c0 = thread_cpu_s();
      for (int i = 0; i < units; ++i) work(t, i);
      cpu[size_t(t)] = thread_cpu_s() - c0;
    });
  while (ready.load() < threads) std::this_thread::yield();
  const auto t0 = std::chrono::steady_clock::now();
  go.store(true);
  for (auto& th : pool) th.join();
  ThreadRun r;
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (double c : cpu) r.cpu_s_per_unit += c / double(units) / double(threads);
  return r;
}

void orient_unit(int thread, int unit) {
  auto& P = paper();
  thread_local std::vector<grasp_frame> frames;
  if (frames.empty())
    for (const Query& q : P.queries) frames.push_back(q.frame());
  grasp_orient_result r;
  r.struct_size = sizeof r;
  if (unit < 0) {  // warm-up: every frame once on this thread
    for (size_t k = 0; k < frames.size(); ++k)
      bench::check(grasp_orient(P.ctx, &frames[k], P.queries[k].grasp_point, nullptr, &r), "grasp_orient");
    return;
  }
  const size_t k = size_t(unit + thread) % frames.size();
  bench::check(grasp_orient(P.ctx, &frames[k], P.queries[k].grasp_point, nullptr, &r), "grasp_orient");
}

// ~1 ms of dependent floating-point arithmetic: no memory traffic, nothing shared.
void arithmetic_unit(int, int) {
  double x = 1.0;
  for (int i = 0; i < 400000; ++i) x = x * 1.0000001 + 1e-9;
  benchmark::DoNotOptimize(x);
}

// Reads of a private buffer, one float per 64-byte line, nothing shared between the threads:
// 1 MB stays in the core's L2 (`cache_speedup`), 64 MB streams from memory (`memory_speedup`),
// as orient streams its 3.7 MB frames. What two threads can gain on code that touches memory
// at all: a dependent arithmetic chain (machine_speedup) leaves a shared core's units idle,
// these do not.
template <size_t Bytes, int Passes>
void buffer_unit(int, int unit) {
  thread_local std::vector<float> buffer;
  if (buffer.empty()) buffer.assign(Bytes / sizeof(float), 1.0f);
  if (unit < 0) return;
  float s = 0;
  for (int p = 0; p < Passes; ++p)
    for (size_t i = 0; i < buffer.size(); i += 16) s += buffer[i];
  benchmark::DoNotOptimize(s);
}

void BM_Orient_TwoThreadSpeedup(benchmark::State& state) {
  double speedup = 0, machine = 0, cache = 0, memory = 0, cpu1 = 0, cpu2 = 0;
  for (auto _ : state) {
    const ThreadRun o1 = run_threads(1, 120, orient_unit), o2 = run_threads(2, 120, orient_unit);
    const ThreadRun a1 = run_threads(1, 120, arithmetic_unit), a2 = run_threads(2, 120, arithmetic_unit);
    constexpr size_t kL2 = size_t(1) << 20, kDram = size_t(64) << 20;
    const ThreadRun c1 = run_threads(1, 60, buffer_unit<kL2, 40>), c2 = run_threads(2, 60, buffer_unit<kL2, 40>);
    const ThreadRun m1 = run_threads(1, 20, buffer_unit<kDram, 1>), m2 = run_threads(2, 20, buffer_unit<kDram, 1>);
    speedup = 2 * o1.wall_s / o2.wall_s;
    machine = 2 * a1.wall_s / a2.wall_s;
    cache = 2 * c1.wall_s / c2.wall_s;
    memory = 2 * m1.wall_s / m2.wall_s;
    cpu1 = o1.cpu_s_per_unit;
    cpu2 = o2.cpu_s_per_unit;
    state.SetIterationTime(o1.wall_s + o2.wall_s);
  }
  state.counters["speedup"] = speedup;
  state.counters["machine_speedup"] = machine;
  state.counters["cache_speedup"] = cache;
  state.counters["memory_speedup"] = memory;
  state.counters["cpu_ms_per_call_1t"] = 1e3 * cpu1;
  state.counters["cpu_ms_per_call_2t"] = 1e3 * cpu2;
}
BENCHMARK(BM_Orient_TwoThreadSpeedup)->Iterations(1)->UseManualTime()->Unit(benchmark::kSecond);

// The only state two orienting threads share for writing: the context's model pointer, read
// with std::atomic_load (libstdc++: a lock from a global pool of mutexes, then a reference
// count increment; the release decrements it). Its cost per orient call, with one thread and
// with two threads hammering the same pointer.
void BM_ModelPointerLoad(benchmark::State& state) {
  static std::shared_ptr<const int> shared = std::make_shared<const int>(1);
  for (auto _ : state) {
    std::shared_ptr<const int> p = std::atomic_load(&shared);
    benchmark::DoNotOptimize(p);
  }
}
BENCHMARK(BM_ModelPointerLoad)->Threads(1)->Threads(2)->UseRealTime();

// Heap allocations inside grasp_orient after the first call on this thread (target: 0).
// Arg 0: no arm; 1: the WAM (IK); 2: the WAM and the fit check for the Barrett; 3: the same,
// on fresh threads whose first calls had no hand (options changing between calls).
void BM_Orient_Allocations(benchmark::State& state) {
  auto& P = paper();
  grasp_orient_result r;
  r.struct_size = sizeof r;
  std::vector<grasp_frame> frames;
  for (const Query& q : P.queries) frames.push_back(q.frame());
  grasp_orient_options oo = GRASP_ORIENT_OPTIONS_INIT;
  oo.arm = state.range(0) ? wam() : nullptr;
  const auto hand = [&] {
    oo.hand_aperture = 0.15;
    oo.hand_friction = 0.5;
  };
  if (state.range(0) == 2) hand();
  for (size_t k = 0; k < frames.size(); ++k)  // warm-up: the first call on this thread
    bench::check(grasp_orient(P.ctx, &frames[k], P.queries[k].grasp_point, &oo, &r), "grasp_orient");
  uint64_t allocs = 0, calls = 0;
  if (state.range(0) == 3) {
    // Each iteration on a fresh thread (a fresh workspace): first calls without a hand, then
    // counted calls with one.
    for (auto _ : state) {
      std::thread t([&] {
        grasp_orient_options plain = oo;
        grasp_orient_result rt;
        rt.struct_size = sizeof rt;
        for (size_t k = 0; k < frames.size(); ++k)
          bench::check(grasp_orient(P.ctx, &frames[k], P.queries[k].grasp_point, &plain, &rt), "grasp_orient");
        grasp_orient_options with_hand = oo;
        with_hand.hand_aperture = 0.15;
        with_hand.hand_friction = 0.5;
        for (size_t k = 0; k < frames.size(); ++k) {
          bench::alloc_count_start();
          const int st = grasp_orient(P.ctx, &frames[k], P.queries[k].grasp_point, &with_hand, &rt);
          allocs += bench::alloc_count_stop();
          bench::check(st, "grasp_orient");
          ++calls;
        }
      });
      t.join();
    }
    state.counters["allocs_per_call"] = double(allocs) / double(calls);
    return;
  }
  size_t i = 0;
  for (auto _ : state) {
    const size_t k = i++ % frames.size();
    bench::alloc_count_start();
    const int st = grasp_orient(P.ctx, &frames[k], P.queries[k].grasp_point, &oo, &r);
    allocs += bench::alloc_count_stop();
    bench::check(st, "grasp_orient");
    ++calls;
  }
  state.counters["allocs_per_call"] = double(allocs) / double(calls);
}
BENCHMARK(BM_Orient_Allocations)->Arg(0)->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond);

// ---------------------------------------------------------------------------------------------
// Training and model files

void BM_Train_PaperSet(benchmark::State& state) {
  auto& P = paper();
  grasp_ctx* ctx = nullptr;
  bench::check(grasp_ctx_create(&ctx, GRASP_API_VERSION, nullptr), "grasp_ctx_create");
  for (auto _ : state) bench::check(grasp_train(ctx, P.dataset, nullptr, nullptr, nullptr), "grasp_train");
  grasp_model_info mi;
  mi.struct_size = sizeof mi;
  bench::check(grasp_ctx_model_info(ctx, &mi), "grasp_ctx_model_info");
  state.counters["views"] = mi.views;
  state.counters["demonstrations"] = mi.demonstrations;
  state.counters["cv_accuracy"] = mi.cv_accuracy;
  state.counters["degree"] = mi.svm_degree;
  state.counters["C"] = mi.svm_c;
  grasp_ctx_destroy(ctx);
}
BENCHMARK(BM_Train_PaperSet)->Unit(benchmark::kSecond)->Iterations(1);

void BM_ModelLoad(benchmark::State& state) {
  auto& P = paper();
  grasp_ctx* ctx = nullptr;
  bench::check(grasp_ctx_create(&ctx, GRASP_API_VERSION, nullptr), "grasp_ctx_create");
  for (auto _ : state) bench::check(grasp_model_load(ctx, P.model_path.c_str()), "grasp_model_load");
  grasp_ctx_destroy(ctx);
}
BENCHMARK(BM_ModelLoad)->Unit(benchmark::kMillisecond);

}  // namespace
