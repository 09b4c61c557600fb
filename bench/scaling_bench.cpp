// Scaling of grasp_orient (issue 8 §4): with the image size (320x240 → 1280x960, the simulator's
// camera intrinsics scaled with the image; the paper model trained at 640x480), with the number
// of classes (6 → 60: each class duplicated into perturbed copies, see scaled_classes_model) and
// with the number of demonstrations (24k → 240k: the simulator's demo_scale 10, retrained).
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/model.h"
#include "fixture.h"

namespace {

using bench::Query;

void orient_queries(benchmark::State& state, grasp_ctx* ctx, const std::vector<Query>& qs) {
  std::vector<grasp_frame> frames;
  for (const Query& q : qs) frames.push_back(q.frame());
  grasp_orient_result r;
  r.struct_size = sizeof r;
  uint64_t pre = 0, cls = 0;
  size_t i = 0;
  for (auto _ : state) {
    const size_t k = i++ % frames.size();
    bench::check(grasp_orient(ctx, &frames[k], qs[k].grasp_point, nullptr, &r), "grasp_orient");
    pre += r.ns_preprocess, cls += r.ns_classify;
  }
  state.counters["us_preprocess"] = double(pre) / double(state.iterations()) / 1e3;
  state.counters["us_classify"] = double(cls) / double(state.iterations()) / 1e3;
}

// Image size.
const std::vector<Query>& sized_queries(uint32_t width) {
  static std::map<uint32_t, std::vector<Query>> cache;
  auto it = cache.find(width);
  if (it != cache.end()) return it->second;
  std::vector<Query> qs;
  const char* objects[] = {"mug", "drill", "detergent"};
  for (int i = 0; i < 3; ++i) {
    Query q;
    if (!bench::render_query(objects[i], (35.0 + 100.0 * i) * M_PI / 180.0, width, width * 3 / 4, 2000 + uint64_t(i), &q)) {
      std::fprintf(stderr, "scaling: no query of %s at width %u (render_query says why)\n", objects[i], width);
      continue;
    }
    // Keep the queries the pipeline finds an object in (reported: the counter `queries`).
    grasp_orient_result r;
    r.struct_size = sizeof r;
    const grasp_frame f = q.frame();
    if (grasp_orient(bench::paper().ctx, &f, q.grasp_point, nullptr, &r) == GRASP_OK) {
      q.classified_correctly = q.name == r.class_name;
      qs.push_back(std::move(q));
    }
    else
      std::fprintf(stderr, "scaling: %s at %ux%u: %s\n", objects[i], width, width * 3 / 4, grasp_error_message());
  }
  return cache[width] = std::move(qs);
}

void BM_Scale_ImageSize(benchmark::State& state) {
  const uint32_t w = uint32_t(state.range(0));
  const std::vector<Query>& qs = sized_queries(w);
  if (qs.empty()) {
    state.SkipWithError("no query found its object at this size");
    return;
  }
  orient_queries(state, bench::paper().ctx, qs);
  state.counters["queries"] = double(qs.size());
  state.counters["pixels"] = double(w) * (w * 3 / 4);
  // Not a performance figure: how many of the queries the 640x480-trained model classifies right.
  double correct = 0;
  for (const Query& q : qs) correct += q.classified_correctly ? 1 : 0;
  state.counters["correct"] = correct;
}
BENCHMARK(BM_Scale_ImageSize)->Arg(320)->Arg(640)->Arg(960)->Arg(1280)->Unit(benchmark::kMillisecond);

// Classes: the paper model with each class copied (copies - 1) times. A copy's view features
// are the original's plus Gaussian noise of 10 % of the features' overall standard deviation
// (so the copies are near, not identical, and the SVM has to separate 60 classes on 2160 views);
// its shape signatures, α and demonstrations are the original's. The SVM is retrained on all
// views with the paper model's kernel parameters (no model selection), and the model is saved
// and loaded into a context through the C ABI.
grasp_ctx* scaled_classes_ctx(uint32_t copies) {
  static std::map<uint32_t, grasp_ctx*> cache;
  if (cache.count(copies)) return cache[copies];
  const grasp::Model& base = *bench::paper().model;
  auto m = std::make_shared<grasp::Model>();
  m->options = base.options;
  m->seed = base.seed;
  const uint32_t c0 = base.class_count();
  const Eigen::Index n0 = base.view_features.rows(), d = base.view_features.cols();
  const double mean = double(base.view_features.mean());
  const double sd = std::sqrt((base.view_features.array().cast<double>() - mean).square().mean());
  uint64_t x = 0x243f6a8885a308d3ull + copies;
  auto gauss = [&] {  // Box-Muller over xorshift
    auto u = [&] {
      x ^= x << 13, x ^= x >> 7, x ^= x << 17;
      return (double(x >> 11) + 0.5) / double(1ull << 53);
    };
    return std::sqrt(-2 * std::log(u())) * std::cos(2 * M_PI * u());
  };
  m->view_features.resize(n0 * copies, d);
  m->class_view_begin.assign(1, 0);
  std::vector<uint32_t> labels;
  for (uint32_t k = 0; k < copies; ++k)
    for (uint32_t c = 0; c < c0; ++c) {
      m->class_names.push_back(base.class_names[c] + (k ? "#" + std::to_string(k) : ""));
      for (uint32_t v = base.class_view_begin[c]; v < base.class_view_begin[c + 1]; ++v) {
        const Eigen::Index row = Eigen::Index(labels.size());
        m->view_features.row(row) = base.view_features.row(v);
        if (k)
          for (Eigen::Index j = 0; j < d; ++j) m->view_features(row, j) += float(0.1 * sd * gauss());
        m->view_shapes.push_back(base.view_shapes[v]);
        m->view_alphas.push_back(base.view_alphas[v]);
        m->view_bearings.push_back(base.view_bearings[v]);
        m->view_dataset_index.push_back(uint32_t(labels.size()));
        labels.push_back(k * c0 + c);
      }
      m->class_view_begin.push_back(uint32_t(labels.size()));
    }
  m->index_views();
  grasp::SvmOptions so;
  so.select = false;
  so.params = base.classifier.params();
  const auto t0 = std::chrono::steady_clock::now();
  m->classifier = grasp::SvmClassifier::train(m->view_features, labels, c0 * copies, so, 1, nullptr, nullptr);
  const double train_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::vector<grasp::ApproachRecord> recs;
  for (uint32_t k = 0; k < copies; ++k)
    for (grasp::ApproachRecord r : base.approach.records()) {
      r.class_id += k * c0;
      recs.push_back(r);
    }
  m->approach = grasp::ApproachTable(std::move(recs), c0 * copies);
  const std::string path = bench::paper().model_path + ".classes" + std::to_string(c0 * copies);
  grasp::save_model(*m, path);
  grasp_ctx* ctx = nullptr;
  bench::check(grasp_ctx_create(&ctx, GRASP_API_VERSION, nullptr), "grasp_ctx_create");
  bench::check(grasp_model_load(ctx, path.c_str()), "grasp_model_load");
  std::fprintf(stderr, "scaling: %u classes, %ld views, SVM (fixed parameters) trained in %.1f s, %zu support vectors\n",
               c0 * copies, long(labels.size()), train_s, m->classifier.support_vector_count());
  return cache[copies] = ctx;
}

void BM_Scale_Classes(benchmark::State& state) {
  grasp_ctx* ctx = scaled_classes_ctx(uint32_t(state.range(0)) / 6);
  orient_queries(state, ctx, bench::paper().queries);
  grasp_model_info mi;
  mi.struct_size = sizeof mi;
  bench::check(grasp_ctx_model_info(ctx, &mi), "grasp_ctx_model_info");
  state.counters["classes"] = mi.classes;
  state.counters["views"] = mi.views;
  state.counters["support_vectors"] = mi.support_vectors;
}
BENCHMARK(BM_Scale_Classes)->Arg(6)->Arg(12)->Arg(30)->Arg(60)->Unit(benchmark::kMillisecond);

// Demonstrations: the simulator's training set with demo_scale 10 (~240k demonstrations),
// trained with the defaults (model selection included).
grasp_ctx* scaled_demos_ctx(double scale) {
  static std::map<double, grasp_ctx*> cache;
  if (cache.count(scale)) return cache[scale];
  if (scale == 1.0) return cache[scale] = bench::paper().ctx;
  grasp_dataset* ds = nullptr;
  bench::check(grasp_dataset_create(&ds), "grasp_dataset_create");
  grasp_sim_dataset_options so = GRASP_SIM_DATASET_OPTIONS_INIT;
  so.demo_scale = scale;
  uint32_t views = 0, demos = 0;
  bench::check(grasp_sim_generate_dataset(ds, nullptr, nullptr, 0, &so, &views, &demos), "grasp_sim_generate_dataset");
  grasp_ctx* ctx = nullptr;
  bench::check(grasp_ctx_create(&ctx, GRASP_API_VERSION, nullptr), "grasp_ctx_create");
  const auto t0 = std::chrono::steady_clock::now();
  bench::check(grasp_train(ctx, ds, nullptr, nullptr, nullptr), "grasp_train");
  const double train_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  grasp_dataset_destroy(ds);
  std::fprintf(stderr, "scaling: demo_scale %g: %u views, %u demonstrations, grasp_train %.2f s\n", scale, views, demos,
               train_s);
  return cache[scale] = ctx;
}

void BM_Scale_Demonstrations(benchmark::State& state) {
  grasp_ctx* ctx = scaled_demos_ctx(double(state.range(0)));
  orient_queries(state, ctx, bench::paper().queries);
  grasp_model_info mi;
  mi.struct_size = sizeof mi;
  bench::check(grasp_ctx_model_info(ctx, &mi), "grasp_ctx_model_info");
  state.counters["demonstrations"] = mi.demonstrations;
}
BENCHMARK(BM_Scale_Demonstrations)->Arg(1)->Arg(10)->Unit(benchmark::kMillisecond);

}  // namespace
