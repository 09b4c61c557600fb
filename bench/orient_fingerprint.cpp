// grasp_orient_fingerprint: one line per check of what the pipeline computes, for comparing two
// builds bit for bit (a refactoring must not change a single result).
//
// It builds the benchmarks' paper-size training set and model (bench/fixture.h), then prints
// FNV-1a hashes of: the model file's bytes; the dataset folder's dataset.json; and, over every
// built-in object rendered at 4 rotations plus the real stereo cloud, each grasp_preprocess
// result and mask and each grasp_orient result (every field but the timings and the class
// name's pointer) with four option sets — defaults, the paper's position, layer 3's fit check
// for the Barrett hand with friction, and the WAM arm's IK. The last line hashes all of them.
//
//   grasp_orient_fingerprint [--verbose]     (--verbose: one line per frame and option set)
#include <grasp/grasp.h>
#include <grasp/sim.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "fixture.h"

namespace {

struct Fnv {
  uint64_t h = 1469598103934665603ull;
  void add(const void* data, size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  }
  template <class T>
  void add(const T& v) {
    add(&v, sizeof v);
  }
};

std::string file_bytes(const std::string& path) {
  std::string s;
  if (FILE* f = std::fopen(path.c_str(), "rb")) {
    char buf[65536];
    for (size_t k; (k = std::fread(buf, 1, sizeof buf, f)) > 0;) s.append(buf, k);
    std::fclose(f);
  }
  return s;
}

// Every field of an orient result but the timings, the name pointer and the struct size.
void add_result(Fnv& f, const grasp_orient_result& r) {
  grasp_orient_result c = r;
  c.class_name = nullptr;
  c.ns_preprocess = c.ns_classify = c.ns_rotation = c.ns_approach = c.ns_total = c.ns_ik = 0;
  f.add(c);
  f.add(r.class_name, std::strlen(r.class_name));
}

}  // namespace

int main(int argc, char** argv) {
  const bool verbose = argc > 1 && std::strcmp(argv[1], "--verbose") == 0;
  bench::Paper& P = bench::paper();
  Fnv all;

  Fnv model;
  const std::string model_bytes = file_bytes(P.model_path);
  model.add(model_bytes.data(), model_bytes.size());
  std::printf("model file           %016llx (%zu bytes)\n", static_cast<unsigned long long>(model.h), model_bytes.size());
  all.add(model.h);

  const std::string folder = std::string(GRASP_BENCH_BUILD_DIR) + "/fingerprint_dataset";
  bench::check(grasp_dataset_save(P.dataset, folder.c_str()), "grasp_dataset_save");
  // The index names its views by a fresh generation token: hash it with the token blanked.
  std::string index = file_bytes(folder + "/dataset.json");
  const size_t at = index.find("\"generation\": \"");
  if (at != std::string::npos) index.replace(at + 15, 12, 12, '-');
  for (size_t p; (p = index.find("views/")) != std::string::npos;) index.replace(p, 18, "VIEW");
  Fnv dataset;
  dataset.add(index.data(), index.size());
  std::printf("dataset.json         %016llx (%zu bytes, tokens blanked)\n", static_cast<unsigned long long>(dataset.h),
              index.size());
  all.add(dataset.h);

  // The frames: every built-in object at 4 rotations, and the real stereo cloud.
  std::vector<bench::Query> frames;
  uint32_t builtins = 0;
  bench::check(grasp_sim_builtin_count(&builtins), "grasp_sim_builtin_count");
  for (uint32_t b = 0; b < builtins; ++b) {
    grasp_sim_builtin_info info = {};
    info.struct_size = sizeof info;
    bench::check(grasp_sim_builtin_info_get(b, &info), "grasp_sim_builtin_info_get");
    for (int k = 0; k < 4; ++k) {
      bench::Query q;
      if (bench::render_query(info.name, 0.4 + 1.3 * k, 640, 480, 100 + 7 * b + k, &q)) frames.push_back(q);
    }
  }
  std::string why;
  if (const bench::Query* real = bench::real_cloud(&why)) frames.push_back(*real);
  else std::fprintf(stderr, "the real cloud is left out: %s\n", why.c_str());

  grasp_arm* arm = nullptr;
  bench::check(grasp_arm_open("arm_dh", "{\"preset\": \"wam7\"}", &arm), "grasp_arm_open");
  const char* option_names[] = {"defaults", "paper position", "fit check", "WAM IK"};
  Fnv pre_all, orient_all;
  size_t orients = 0, failures = 0;
  for (const bench::Query& q : frames) {
    const grasp_frame frame = q.frame();
    grasp_preprocess_result pr = {};
    pr.struct_size = sizeof pr;
    std::vector<uint8_t> mask(size_t(frame.width) * frame.height);
    Fnv pre;
    const int prc = grasp_preprocess(P.ctx, &frame, q.grasp_point, nullptr, &pr, mask.data());
    pre.add(prc);
    if (prc == GRASP_OK) {
      pre.add(pr);
      pre.add(mask.data(), mask.size());
    }
    pre_all.add(pre.h);
    for (int o = 0; o < 4; ++o) {
      if (o == 3 && frame.coords != GRASP_COORDS_BASE) continue;  // IK needs the base frame
      grasp_orient_options oo = GRASP_ORIENT_OPTIONS_INIT;
      if (o == 1) oo.paper_position = 1;
      if (o == 2) {
        oo.hand_aperture = 0.15;
        oo.hand_friction = 0.5;
      }
      if (o == 3) oo.arm = arm;
      grasp_orient_result r;
      std::memset(&r, 0, sizeof r);
      r.struct_size = sizeof r;
      Fnv one;
      const int rc = grasp_orient(P.ctx, &frame, q.grasp_point, &oo, &r);
      one.add(rc);
      if (rc == GRASP_OK) add_result(one, r);
      else ++failures;
      orient_all.add(one.h);
      ++orients;
      if (verbose)
        std::printf("  %-22s %-15s %016llx %s\n", q.name.c_str(), option_names[o], static_cast<unsigned long long>(one.h),
                    rc == GRASP_OK ? r.class_name : grasp_status_name(rc));
    }
  }
  grasp_arm_close(arm);
  std::printf("preprocess           %016llx (%zu frames)\n", static_cast<unsigned long long>(pre_all.h), frames.size());
  std::printf("orient               %016llx (%zu calls, %zu refused)\n", static_cast<unsigned long long>(orient_all.h),
              orients, failures);
  all.add(pre_all.h);
  all.add(orient_all.h);
  std::printf("all                  %016llx\n", static_cast<unsigned long long>(all.h));
  return 0;
}
