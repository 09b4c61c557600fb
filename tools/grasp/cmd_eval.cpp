// grasp eval: the paper's protocol on any labelled dataset.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "cli.h"
#include "eval/results.h"
#include "grasp/eval.h"

namespace cli {

namespace {

struct Scores {
  std::vector<std::string> classes;
  std::vector<uint32_t> truth, predicted;
  std::vector<double> rotation_error_deg;  // |α estimate − α|, degrees
};

nlohmann::json to_json(const Scores& s, const std::string& protocol) {
  const size_t k = s.classes.size();
  std::vector<std::vector<uint32_t>> confusion(k, std::vector<uint32_t>(k, 0));
  size_t right = 0;
  for (size_t i = 0; i < s.truth.size(); ++i) {
    if (s.predicted[i] < k) ++confusion[s.truth[i]][s.predicted[i]];
    right += s.truth[i] == s.predicted[i];
  }
  nlohmann::json per_class = nlohmann::json::object();
  for (size_t c = 0; c < k; ++c) {
    std::vector<double> errs;
    for (size_t i = 0; i < s.truth.size(); ++i)
      if (s.truth[i] == c) errs.push_back(s.rotation_error_deg[i]);
    size_t within = 0;
    for (double e : errs) within += e <= 10.0 + 1e-6;
    per_class[s.classes[c]] = {{"views", errs.size()},
                               {"rotation_within_one_step", errs.empty() ? 0.0 : double(within) / double(errs.size())}};
  }
  return {{"protocol", protocol},
          {"views", s.truth.size()},
          {"accuracy", s.truth.empty() ? 0.0 : double(right) / double(s.truth.size())},
          {"classes", s.classes},
          {"confusion", confusion},
          {"rotation_error_deg", s.rotation_error_deg},
          {"per_class", per_class}};
}

void print_text(const nlohmann::json& j) {
  std::printf("%s: %zu views, classification accuracy %.2f%%\n", j["protocol"].get<std::string>().c_str(),
              j["views"].get<size_t>(), 100 * j["accuracy"].get<double>());
  const auto& classes = j["classes"];
  std::printf("confusion (rows: true class, columns: predicted)\n%16s", "");
  for (size_t c = 0; c < classes.size(); ++c) std::printf(" %5zu", c);
  std::printf("\n");
  for (size_t r = 0; r < classes.size(); ++r) {
    std::printf("%2zu %-13.13s", r, classes[r].get<std::string>().c_str());
    for (size_t c = 0; c < classes.size(); ++c) std::printf(" %5u", j["confusion"][r][c].get<uint32_t>());
    std::printf("   rotation within 10°: %5.1f%%\n",
                100 * j["per_class"][classes[r].get<std::string>()]["rotation_within_one_step"].get<double>());
  }
}

// ---- grasp eval --captures: a model judged on labelled real captures -----------------------

int eval_captures(const Args& a) {
  const std::string dir = a.get("--captures");
  if (!a.has("--model")) throw UsageError("--captures needs --model MODEL (the model to judge)");
  if (a.has("--dataset") || a.has("--folds")) throw UsageError("--captures judges a model: not with --dataset or --folds");
  Ctx ctx = make_context(uint64_t(a.integer("--seed", 1)));
  const std::string model = a.get("--model");
  check(grasp_model_load(ctx.get(), model.c_str()), "cannot load " + model);
  // The library's experiment (grasp_eval_real_captures): the folder's labels, each capture read,
  // its object picked and oriented, counted.
  grasp_eval_document* doc = nullptr;
  const int rc = grasp_eval_real_captures(ctx.get(), dir.c_str(), min_probability_option(a), &doc);
  if (rc == GRASP_E_INVALID_ARGUMENT) throw UsageError(std::string("--captures: ") + grasp_error_message());
  if (rc != GRASP_OK) throw Failure(std::string("--captures: ") + grasp_error_message(), rc);
  nlohmann::json j = nlohmann::json::parse(grasp_eval_document_json(doc));
  grasp_eval_document_destroy(doc);
  grasp::eval::RealCaptures r;
  try {
    r = j.get<grasp::eval::RealCaptures>();
  } catch (const nlohmann::json::exception& e) {
    throw Failure(std::string("--captures: the library's document is not of this grasp's version (") + e.what() + ")");
  }
  for (const auto& u : r.unlabelled) std::fprintf(stderr, "grasp eval: %s: skipped\n", u.c_str());
  // Every capture failed: nothing was judged, and the exit status says so.
  const bool all_failed = r.failed == r.captures.size();
  if (all_failed) std::fprintf(stderr, "grasp eval: every capture of %s failed (see each one's error)\n", dir.c_str());
  if (a.has("--json")) {
    j["model"] = model;
    print_json(j);
    return all_failed ? kExitFailure : kExitOk;
  }
  using Outcome = grasp::eval::CaptureResult::Outcome;
  std::printf("%-16s %-20s %-20s %11s %10s %8s\n", "capture", "label", "predicted", "probability", "vote share", "ms");
  for (const auto& e : r.captures) {
    const std::string label = e.label + (e.trained ? "" : " (untrained)");
    if (e.outcome != Outcome::kOriented) {
      std::printf("%-16s %-20s %s: %s\n", e.capture.c_str(), label.c_str(),
                  e.outcome == Outcome::kFailed ? "failed" : "unknown", e.why.c_str());
      continue;
    }
    std::printf("%-16s %-20s %-20s %11.2f %10.2f %8.2f%s\n", e.capture.c_str(), label.c_str(), e.predicted.c_str(),
                e.class_probability, e.confidence, e.time_ms, e.camera_mismatch ? "  (camera unlike the training camera)" : "");
  }
  const std::vector<std::string>& classes = r.classes;
  const size_t judged = r.judged, right = r.correct;
  std::printf("\n%zu of %zu captures of trained classes right", right, judged);
  if (judged) std::printf(" (%.1f%%)", 100.0 * double(right) / double(judged));
  std::printf("; %zu of untrained classes\n", r.captures.size() - judged);
  std::printf("confusion (rows: label, columns: predicted)\n%22s", "");
  for (size_t c = 0; c < classes.size(); ++c) std::printf(" %4zu", c);
  std::printf("  unkn fail\n");
  for (size_t row = 0; row < r.rows.size(); ++row) {
    std::printf("%2s %-19.19s", row < classes.size() ? std::to_string(row).c_str() : "-", r.rows[row].c_str());
    for (size_t c = 0; c < classes.size() + 2; ++c)
      std::printf(c == classes.size() ? "  %4u" : " %4u", r.confusion.at(row).at(c));
    std::printf("\n");
  }
  return all_failed ? kExitFailure : kExitOk;
}

}  // namespace

int cmd_eval(int argc, char** argv) {
  const Args a(argc, argv, 2, {"--json"},
               {"--dataset", "--model", "--folds", "--seed", "--grid", "--degree", "--c", "--coef0", "--captures",
                "--min-probability", "--concavity-angle", "--size-weight"});
  if (a.has("--captures")) return eval_captures(a);
  const std::string folder = a.require("--dataset");
  Ctx ctx = make_context(uint64_t(a.integer("--seed", 1)));
  Dataset ds = load_dataset(folder);
  uint32_t views = 0, classes = 0;
  check(grasp_dataset_view_count(ds.get(), &views), "dataset");
  check(grasp_dataset_class_count(ds.get(), &classes), "dataset");
  Scores s;
  for (uint32_t c = 0; c < classes; ++c) {
    const char* name = nullptr;
    check(grasp_dataset_class_name(ds.get(), c, &name), "dataset");
    s.classes.push_back(name);
  }
  std::vector<double> alpha(views);
  s.truth.resize(views);
  for (uint32_t i = 0; i < views; ++i)
    check(grasp_dataset_get_view(ds.get(), i, &s.truth[i], &alpha[i], nullptr), "dataset view");
  std::string protocol;
  if (!a.has("--model")) {
    grasp_preprocess_options pre;
    const grasp_train_options o = train_options(a, &pre);
    const uint32_t folds = uint32_t(a.integer("--folds", 0));
    s.predicted.resize(views);
    std::vector<double> estimated(views);
    grasp_cv_result r = {};
    r.struct_size = sizeof r;
    Progress bar("evaluating");
    check(grasp_cross_validate(ctx.get(), ds.get(), &o, folds, s.predicted.data(), nullptr, estimated.data(), &r,
                               Progress::callback, &bar),
          "evaluation failed");
    for (uint32_t i = 0; i < views; ++i) s.rotation_error_deg.push_back(std::abs(wrap_pi(estimated[i] - alpha[i])) * 180 / M_PI);
    protocol = folds == 0 ? "leave-one-out" : std::to_string(folds) + "-fold";
  } else {
    const std::string model = a.get("--model");
    check(grasp_model_load(ctx.get(), model.c_str()), "cannot load " + model);
    // The model's classes, mapped to the dataset's by name.
    const std::vector<std::string> model_classes = class_names(ctx.get());
    std::vector<uint32_t> to_dataset(model_classes.size(), uint32_t(classes));
    for (size_t c = 0; c < model_classes.size(); ++c)
      for (uint32_t d = 0; d < classes; ++d)
        if (s.classes[d] == model_classes[c]) to_dataset[c] = d;
    Progress bar("evaluating");
    for (uint32_t i = 0; i < views; ++i) {
      grasp_frame f = GRASP_FRAME_INIT;
      check(grasp_dataset_get_view(ds.get(), i, nullptr, nullptr, &f), "dataset view");
      // p_g: the mean of the view's largest object (the point the tool is asked to grasp).
      grasp_preprocess_result pre = {};
      pre.struct_size = sizeof pre;
      grasp_orient_result r = {};
      r.struct_size = sizeof r;
      if (grasp_preprocess(ctx.get(), &f, nullptr, nullptr, &pre, nullptr) != GRASP_OK ||
          grasp_orient(ctx.get(), &f, pre.object_mean, nullptr, &r) != GRASP_OK) {
        std::fprintf(stderr, "view %u: %s\n", i, grasp_error_message());
        s.predicted.push_back(uint32_t(classes));  // counted as wrong
        s.rotation_error_deg.push_back(180);
      } else {
        s.predicted.push_back(to_dataset[r.class_id]);
        s.rotation_error_deg.push_back(std::abs(wrap_pi(r.alpha_g - alpha[i])) * 180 / M_PI);
      }
      bar.update(double(i + 1) / views);
    }
    protocol = "model " + model;
  }
  const nlohmann::json j = to_json(s, protocol);
  if (a.has("--json")) print_json(j);
  else print_text(j);
  return kExitOk;
}

}  // namespace cli
