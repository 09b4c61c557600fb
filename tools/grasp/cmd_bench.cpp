// grasp bench: the headline performance figures of issue 8 in one run, through the public C ABI
// (and the simulator's header): training on the simulator's paper-size set, model load, orient
// on simulated 640×480 frames (per stage from grasp_orient_result), a memory-pass reference over
// the same frames' floats, and the ratio. Medians; wall time and the calling thread's CPU time
// are both reported, with the load average, because the machine may be shared.
// The full benchmark suite is bench/ (`make bench`); this is the quick look a user can run.
#include <grasp/sim.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <unistd.h>
#include <vector>

#include "cli.h"
#include "core/paper.h"
#include "sim_objects.h"

namespace cli {

namespace {

double wall_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double cpu_s(clockid_t clock) {
  timespec t{};
  clock_gettime(clock, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  const size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + long(m), v.end());
  if (v.size() % 2) return v[m];
  return 0.5 * (v[m] + *std::max_element(v.begin(), v.begin() + long(m)));
}

// Wall and thread-CPU seconds of each call of `fn`.
struct Samples {
  std::vector<double> wall, cpu;
  template <typename Fn>
  void time(Fn&& fn) {
    const double w0 = wall_s(), c0 = cpu_s(CLOCK_THREAD_CPUTIME_ID);
    fn();
    cpu.push_back(cpu_s(CLOCK_THREAD_CPUTIME_ID) - c0);
    wall.push_back(wall_s() - w0);
  }
  nlohmann::json ms() const {
    return {{"wall_ms", 1e3 * median(wall)}, {"cpu_ms", 1e3 * median(cpu)}, {"runs", wall.size()}};
  }
};

// One simulated query: a noisy 640×480 frame of `object` at angle `alpha`, and a grasp point on
// it: the measured object point nearest the mean of the object's measured points.
struct SimQuery {
  std::string object;
  std::vector<float> xyz;
  uint32_t width = 0, height = 0;
  double grasp_point[3] = {0, 0, 0};

  grasp_frame frame() const {
    grasp_frame f = GRASP_FRAME_INIT;
    f.width = width;
    f.height = height;
    f.coords = GRASP_COORDS_BASE;
    f.xyz = xyz.data();
    return f;
  }
};

struct SceneDeleter {
  void operator()(grasp_sim_scene* s) const { grasp_sim_scene_destroy(s); }
};

SimQuery render_query(const std::string& object, double alpha, uint64_t seed) {
  const SimObject obj = builtin_object(object);
  grasp_sim_scene* raw = nullptr;
  check(grasp_sim_scene_create(&raw, nullptr), "scene");
  const std::unique_ptr<grasp_sim_scene, SceneDeleter> scene(raw);
  check(grasp_sim_scene_set_object(raw, obj.get(), 0.6, 0.0, alpha), "placing " + object);
  grasp_sim_camera cam = GRASP_SIM_CAMERA_INIT;
  check(grasp_sim_scene_get_camera(raw, &cam), "camera");
  SimQuery q;
  q.object = object;
  q.width = cam.width;
  q.height = cam.height;
  q.xyz.resize(size_t(q.width) * q.height * 3);
  std::vector<uint8_t> label(size_t(q.width) * q.height);
  grasp_sim_image img = GRASP_SIM_IMAGE_INIT;
  img.width = q.width;
  img.height = q.height;
  img.xyz = q.xyz.data();
  img.label = label.data();
  grasp_sim_noise noise = GRASP_SIM_NOISE_INIT;
  check(grasp_sim_render(raw, &noise, seed, &img, nullptr), "rendering " + object);
  double mean[3] = {0, 0, 0};
  size_t n = 0;
  auto object_point = [&](size_t i) -> const float* {
    const float* p = &q.xyz[3 * i];
    const bool ok = label[i] == GRASP_SIM_LABEL_OBJECT && std::isfinite(p[0]) && std::isfinite(p[1]) &&
                    std::isfinite(p[2]);
    return ok ? p : nullptr;
  };
  for (size_t i = 0; i < label.size(); ++i)
    if (const float* p = object_point(i)) {
      for (int k = 0; k < 3; ++k) mean[k] += p[k];
      ++n;
    }
  if (n == 0) throw Failure("the simulated " + object + " is not visible");
  double best = INFINITY;
  for (size_t i = 0; i < label.size(); ++i)
    if (const float* p = object_point(i)) {
      double d2 = 0;
      for (int k = 0; k < 3; ++k) d2 += (p[k] - mean[k] / double(n)) * (p[k] - mean[k] / double(n));
      if (d2 < best) {
        best = d2;
        for (int k = 0; k < 3; ++k) q.grasp_point[k] = p[k];
      }
    }
  return q;
}

// The floor: one pass over a frame's floats, counting the measured points as preprocessing must.
size_t memory_pass(const std::vector<float>& xyz, double* sum_out) {
  float sum = 0.f;
  size_t measured = 0;
  for (size_t i = 0; i + 2 < xyz.size(); i += 3) {
    const float x = xyz[i], y = xyz[i + 1], z = xyz[i + 2];
    if (std::isfinite(x) && std::isfinite(y) && std::isfinite(z)) {
      sum += x + y + z;
      ++measured;
    }
  }
  *sum_out = sum;
  return measured;
}

}  // namespace

int cmd_bench(int argc, char** argv) {
  const Args a(argc, argv, 2, {"--json", "--quick"}, {"--calls", "--loads", "--keep-model"});
  const bool quick = a.has("--quick");
  const long calls = a.integer("--calls", quick ? 3 : 30), loads = a.integer("--loads", quick ? 2 : 5);
  if (calls < 1 || loads < 1) throw UsageError("--calls and --loads must be at least 1");
  double load_before[3] = {NAN, NAN, NAN};
  getloadavg(load_before, 3);

  // Training set and training.
  std::fprintf(stderr, "grasp bench: generating the %s training set...\n", quick ? "quick" : "paper-size");
  grasp_sim_dataset_options so = GRASP_SIM_DATASET_OPTIONS_INIT;
  if (quick) {
    so.view_count = 12;
    so.demo_stride = 6;
  }
  grasp_dataset* raw_ds = nullptr;
  check(grasp_dataset_create(&raw_ds), "dataset");
  const Dataset ds(raw_ds);
  uint32_t views = 0, demos = 0;
  const double g0 = wall_s();
  check(grasp_sim_generate_dataset(ds.get(), nullptr, nullptr, 0, &so, &views, &demos), "simulation failed");
  const double generate_s = wall_s() - g0;
  uint32_t classes = 0;
  check(grasp_dataset_class_count(ds.get(), &classes), "dataset");

  std::fprintf(stderr, "grasp bench: training on %u views, %u demonstrations...\n", views, demos);
  Ctx ctx = make_context(1);
  const double t0 = wall_s(), tc0 = cpu_s(CLOCK_PROCESS_CPUTIME_ID);
  check(grasp_train(ctx.get(), ds.get(), nullptr, nullptr, nullptr), "training failed");
  const double train_wall = wall_s() - t0, train_cpu = cpu_s(CLOCK_PROCESS_CPUTIME_ID) - tc0;
  grasp_model_info mi{};
  mi.struct_size = sizeof mi;
  check(grasp_ctx_model_info(ctx.get(), &mi), "model info");

  // Model save and load.
  const std::string model_path = a.has("--keep-model")
                                     ? a.get("--keep-model")
                                     : "/tmp/grasp-bench-" + std::to_string(long(getpid())) + ".model";
  check(grasp_model_save(ctx.get(), model_path.c_str()), "cannot write " + model_path);
  long model_bytes = -1;
  if (FILE* fp = std::fopen(model_path.c_str(), "rb")) {
    std::fseek(fp, 0, SEEK_END);
    model_bytes = std::ftell(fp);
    std::fclose(fp);
  }
  std::fprintf(stderr, "grasp bench: loading the model %ld times...\n", loads);
  Samples load;
  {
    Ctx loader = make_context(1);
    for (long i = 0; i < loads; ++i)
      load.time([&] { check(grasp_model_load(loader.get(), model_path.c_str()), "cannot load " + model_path); });
  }
  if (!a.has("--keep-model")) std::remove(model_path.c_str());

  // Queries: the six training objects, each 5° off its nearest training view.
  std::vector<SimQuery> queries;
  const std::vector<std::string> names = builtin_names("training");
  for (size_t i = 0; i < names.size(); ++i)
    queries.push_back(render_query(names[i], (35.0 + 50.0 * double(i)) * M_PI / 180.0, 1000 + i));

  std::fprintf(stderr, "grasp bench: %ld orients on each of %zu frames...\n", calls, queries.size());
  Samples orient, pass;
  std::vector<double> pre, cls, rot, app;
  uint32_t correct = 0;
  grasp_orient_result r{};
  r.struct_size = sizeof r;
  for (const SimQuery& q : queries) {
    const grasp_frame f = q.frame();
    const std::string what = "orienting the " + q.object;
    check(grasp_orient(ctx.get(), &f, q.grasp_point, nullptr, &r), what);  // warm-up
    if (q.object == r.class_name) ++correct;
    for (long i = 0; i < calls; ++i) {
      int status = GRASP_OK;
      orient.time([&] { status = grasp_orient(ctx.get(), &f, q.grasp_point, nullptr, &r); });
      check(status, what);
      pre.push_back(double(r.ns_preprocess) / 1e6);
      cls.push_back(double(r.ns_classify) / 1e6);
      rot.push_back(double(r.ns_rotation) / 1e6);
      app.push_back(double(r.ns_approach) / 1e6);
      double sum = 0;
      size_t measured = 0;
      pass.time([&] { measured = memory_pass(q.xyz, &sum); });
      if (measured == 0 || !std::isfinite(sum)) throw Failure("the " + q.object + " frame has no measured point");
    }
  }
  double load_after[3] = {NAN, NAN, NAN};
  getloadavg(load_after, 3);

  const double orient_cpu = median(orient.cpu), pass_cpu = median(pass.cpu);
  const double orient_wall = median(orient.wall), pass_wall = median(pass.wall);
  const double paper_ms = grasp::paper::kTotalMs;  // the paper's Matlab prototype, Table 5
  nlohmann::json doc = {
      {"quick", quick},
      {"machine", {{"cpus", long(sysconf(_SC_NPROCESSORS_ONLN))},
                   {"load_average_1m_before", load_before[0]},
                   {"load_average_1m_after", load_after[0]}}},
      {"dataset", {{"classes", classes}, {"views", views}, {"demonstrations", demos}, {"generate_s", generate_s}}},
      {"train", {{"wall_s", train_wall},
                 {"cpu_s", train_cpu},
                 {"cv_accuracy", mi.cv_accuracy},
                 {"svm_degree", mi.svm_degree},
                 {"svm_c", mi.svm_c},
                 {"support_vectors", mi.support_vectors}}},
      {"model_load", {{"bytes", model_bytes}, {"wall_ms", 1e3 * median(load.wall)}, {"cpu_ms", 1e3 * median(load.cpu)},
                      {"runs", load.wall.size()}}},
      {"orient", {{"frames", queries.size()},
                  {"width", queries[0].width},
                  {"height", queries[0].height},
                  {"classified_correctly", correct},
                  {"wall_ms", 1e3 * orient_wall},
                  {"cpu_ms", 1e3 * orient_cpu},
                  {"runs", orient.wall.size()},
                  {"stages_wall_ms", {{"preprocess", median(pre)},
                                      {"classify", median(cls)},
                                      {"rotation", median(rot)},
                                      {"approach", median(app)}}}}},
      {"memory_pass", pass.ms()},
      {"ratio_to_memory_pass", {{"wall", orient_wall / pass_wall}, {"cpu", orient_cpu / pass_cpu}}},
      {"paper_ms", paper_ms},
      {"speedup_vs_paper", {{"wall", paper_ms / (1e3 * orient_wall)}, {"cpu", paper_ms / (1e3 * orient_cpu)}}},
  };
  doc["memory_pass"]["bytes"] = queries[0].xyz.size() * sizeof(float);
  if (a.has("--json")) {
    print_json(doc);
    return kExitOk;
  }
  std::printf("grasp bench%s: medians, wall [thread CPU]; load average %.2f before, %.2f after, %ld CPUs\n",
              quick ? " --quick (a smoke test, not the paper-size set)" : "", load_before[0], load_after[0],
              long(sysconf(_SC_NPROCESSORS_ONLN)));
  std::printf("  training set   %u classes, %u views, %u demonstrations (generated in %.1f s)\n", classes, views, demos,
              generate_s);
  std::printf("  grasp_train    %.3f s [%.3f s CPU], SVM degree %u, C %g, CV accuracy %.3f, %u support vectors\n",
              train_wall, train_cpu, mi.svm_degree, mi.svm_c, mi.cv_accuracy, mi.support_vectors);
  std::printf("  model load     %.1f ms [%.1f ms], %.1f MB\n", 1e3 * median(load.wall), 1e3 * median(load.cpu),
              double(model_bytes) / 1e6);
  std::printf("  grasp_orient   %.3f ms [%.3f ms] on %zu frames of %ux%u (%u of %zu classified correctly)\n",
              1e3 * orient_wall, 1e3 * orient_cpu, queries.size(), queries[0].width, queries[0].height, correct,
              queries.size());
  std::printf("    stages       preprocess %.3f, classify %.3f, rotation %.3f, approach %.4f ms (wall)\n", median(pre),
              median(cls), median(rot), median(app));
  std::printf("  memory pass    %.3f ms [%.3f ms] over %.1f MB of floats\n", 1e3 * pass_wall, 1e3 * pass_cpu,
              double(queries[0].xyz.size() * sizeof(float)) / 1e6);
  std::printf("  orient / pass  %.1fx [%.1fx]; the paper's %.1f ms / orient: %.0fx [%.0fx]\n", orient_wall / pass_wall,
              orient_cpu / pass_cpu, paper_ms, paper_ms / (1e3 * orient_wall), paper_ms / (1e3 * orient_cpu));
  return kExitOk;
}

}  // namespace cli
