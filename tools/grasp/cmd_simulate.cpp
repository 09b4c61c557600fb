// grasp simulate: a training dataset folder from the simulator.
#include <cstdio>

#include "cli.h"
#include "sim_objects.h"

namespace cli {

int cmd_simulate(int argc, char** argv) {
  const Args a(argc, argv, 2, {"--json", "--ideal"}, {"--out", "--objects", "--mesh-dir", "--views", "--demo-stride", "--demo-scale", "--seed"});
  const std::string out = a.require("--out");
  std::vector<SimObject> objects = a.has("--mesh-dir") ? objects_from_mesh_dir(a.get("--mesh-dir"))
                                                       : objects_from_list(a.get("--objects", "builtin"));
  std::vector<const grasp_sim_object*> ptrs;
  for (const auto& o : objects) ptrs.push_back(o.get());
  grasp_sim_dataset_options o = GRASP_SIM_DATASET_OPTIONS_INIT;
  o.view_count = uint32_t(a.integer("--views", o.view_count));
  o.demo_stride = uint32_t(a.integer("--demo-stride", o.demo_stride));
  o.demo_scale = a.number("--demo-scale", o.demo_scale);
  o.seed = uint64_t(a.integer("--seed", 1));
  o.noisy = a.has("--ideal") ? 0 : 1;
  Progress bar("simulating");
  o.progress = [](uint32_t done, uint32_t total, void* user) {
    static_cast<Progress*>(user)->update(total ? double(done) / total : 1.0);
    return 0;
  };
  o.progress_user_data = &bar;
  grasp_dataset* raw = nullptr;
  check(grasp_dataset_create(&raw), "dataset");
  Dataset ds(raw);
  uint32_t views = 0, demos = 0;
  check(grasp_sim_generate_dataset(ds.get(), ptrs.data(), nullptr, uint32_t(ptrs.size()), &o, &views, &demos),
        "simulation failed");
  check(grasp_dataset_save(ds.get(), out.c_str()), "cannot write " + out);
  if (a.has("--json")) {
    print_json({{"dataset", out}, {"objects", objects.size()}, {"views", views}, {"demonstrations", demos}});
  } else {
    std::printf("%zu objects: %u views, %u demonstrations → %s\n", objects.size(), views, demos, out.c_str());
  }
  return kExitOk;
}

}  // namespace cli
