// grasp version, grasp info MODEL, grasp train.
#include <cstdio>
#include <iostream>

#include "camera_rig.h"
#include "cli.h"

namespace cli {


int cmd_version(int argc, char** argv) {
  const Args a(argc, argv, 2, {"--json"}, {});
  if (a.has("--json")) {
    print_json({{"version", grasp_version()}, {"abi", grasp_abi_version()}, {"api", grasp_api_version()}});
  } else {
    std::printf("grasp %s (ABI %u, API %u)\n", grasp_version(), grasp_abi_version(), grasp_api_version());
  }
  return kExitOk;
}

int cmd_info(int argc, char** argv) {
  const Args a(argc, argv, 2, {"--json"}, {}, 1);
  if (a.positional().size() != 1) throw UsageError("give one model file");
  Ctx ctx = make_context(1);
  const std::string path = a.positional()[0];
  check(grasp_model_load(ctx.get(), path.c_str()), "cannot load " + path);
  grasp_model_info info = {};
  info.struct_size = sizeof info;
  check(grasp_ctx_model_info(ctx.get(), &info), "model info");
  const nlohmann::json classes = class_names(ctx.get());
  grasp_camera_geometry camera;
  check(grasp_camera_geometry_init(&camera, sizeof camera), "camera geometry");
  check(grasp_ctx_training_camera(ctx.get(), &camera), "training camera");
  if (a.has("--json")) {
    print_json({{"model", path},
                {"training_camera", camera_json(camera)},
                {"classes", classes},
                {"views", info.views},
                {"demonstrations", info.demonstrations},
                {"grid_size", info.grid_size},
                {"svm", {{"degree", info.svm_degree}, {"c", info.svm_c}, {"coef0", info.svm_coef0},
                         {"gamma", info.svm_gamma}, {"support_vectors", info.support_vectors},
                         {"cv_accuracy", info.cv_accuracy}}},
                {"class_probabilities", info.class_probabilities != 0},
                {"concavity_angle_deg", info.concavity_angle * 180 / M_PI},
                {"size_weight", info.size_weight}});
  } else {
    std::printf("%s: %u classes, %u views, %u demonstrations, grid %u×%u\n", path.c_str(), info.classes,
                info.views, info.demonstrations, info.grid_size, info.grid_size);
    std::printf("  classes: ");
    for (size_t i = 0; i < classes.size(); ++i) std::printf("%s%s", i ? ", " : "", classes[i].get<std::string>().c_str());
    std::printf("\n  SVM: polynomial degree %u, C %g, coef0 %g, gamma %g, %u support vectors", info.svm_degree,
                info.svm_c, info.svm_coef0, info.svm_gamma, info.support_vectors);
    if (info.cv_accuracy >= 0) std::printf(", cross-validated accuracy %.2f%%", 100 * info.cv_accuracy);
    std::printf("\n  class probabilities: %s\n", info.class_probabilities
                                                  ? "yes"
                                                  : "no (a model file older than format 5: retrain it for "
                                                    "class_probability and --min-probability)");
    std::printf("  training camera: %s\n", camera_line(camera).c_str());
    if (info.concavity_angle > 0)
      std::printf("  isolation in clutter: concave folds sharper than %.1f° cut\n", info.concavity_angle * 180 / M_PI);
    if (info.size_weight > 0) std::printf("  layer 1 sees size: extents × %g appended to the grid feature\n", info.size_weight);
  }
  return kExitOk;
}

// Training options from the command line (shared by train and eval).
grasp_train_options train_options(const Args& a, grasp_preprocess_options* preprocess) {
  grasp_train_options o = GRASP_TRAIN_OPTIONS_INIT;
  *preprocess = preprocess_options(a);
  o.preprocess = preprocess;
  o.grid_size = uint32_t(a.integer("--grid", o.grid_size));
  if (a.has("--degree") || a.has("--c") || a.has("--coef0")) o.svm_select = 0;
  o.svm_degree = uint32_t(a.integer("--degree", o.svm_degree));
  o.svm_c = a.number("--c", o.svm_c);
  o.svm_coef0 = a.number("--coef0", o.svm_coef0);
  o.svm_folds = uint32_t(a.integer("--folds", o.svm_folds));
  o.size_weight = a.number("--size-weight", 0.0);
  if (!(o.size_weight >= 0 && o.size_weight <= 1e6))
    throw UsageError("--size-weight is the metric-size block's weight, [0, 1e6] (0: the paper's feature)");
  return o;
}

int cmd_train(int argc, char** argv) {
  const Args a(argc, argv, 2, {"--json", "--skip-unusable-views"},
               {"--dataset", "--out", "--grid", "--degree", "--c", "--coef0", "--folds", "--seed", "--concavity-angle",
                "--size-weight"});
  const std::string dataset = a.require("--dataset"), out = a.require("--out");
  grasp_preprocess_options pre;
  grasp_train_options o = train_options(a, &pre);
  o.skip_unusable_views = a.has("--skip-unusable-views") ? 1u : 0u;
  Ctx ctx = make_context(uint64_t(a.integer("--seed", 1)));
  Dataset ds = load_dataset(dataset);
  {
    Progress bar("training");
    check(grasp_train(ctx.get(), ds.get(), &o, Progress::callback, &bar), "training on " + dataset + " failed");
  }
  check(grasp_model_save(ctx.get(), out.c_str()), "cannot write " + out);
  grasp_model_info info = {};
  info.struct_size = sizeof info;
  check(grasp_ctx_model_info(ctx.get(), &info), "model info");
  nlohmann::json skipped = nlohmann::json::array();
  for (uint32_t i = 0; i < info.skipped_views; ++i) {
    uint32_t view = 0;
    const char* reason = nullptr;
    check(grasp_ctx_skipped_view(ctx.get(), i, &view, &reason), "skipped view");
    skipped.push_back({{"view", view}, {"reason", reason}});
  }
  if (a.has("--json")) {
    print_json({{"model", out}, {"classes", info.classes}, {"views", info.views},
                {"demonstrations", info.demonstrations}, {"skipped_views", skipped},
                {"skipped_demonstrations", info.skipped_demonstrations},
                {"svm", {{"degree", info.svm_degree}, {"c", info.svm_c}, {"coef0", info.svm_coef0},
                         {"cv_accuracy", info.cv_accuracy}}}});
  } else {
    std::printf("trained on %u views and %u demonstrations of %u classes → %s\n", info.views, info.demonstrations,
                info.classes, out.c_str());
    if (info.skipped_views > 0) {
      std::printf("left out %u unusable views and %u of their demonstrations:\n", info.skipped_views,
                  info.skipped_demonstrations);
      for (const auto& s : skipped) std::printf("  %s\n", s["reason"].get<std::string>().c_str());
    }
    std::printf("SVM: degree %u, C %g, coef0 %g", info.svm_degree, info.svm_c, info.svm_coef0);
    if (info.cv_accuracy >= 0) std::printf(" (cross-validated accuracy %.2f%%)", 100 * info.cv_accuracy);
    std::printf("\n");
  }
  return kExitOk;
}

}  // namespace cli
