// The C handles' definitions, shared by the shims that use them.
#pragma once

#include <memory>

#include "core/context.h"
#include "core/error.h"
#include "core/dataset.h"
#include "core/dataset_io.h"
#include "core/model.h"
#include "grasp/grasp.h"

struct grasp_ctx {
  explicit grasp_ctx(grasp::ContextOptions o) : impl(std::move(o)) {}
  grasp::Context impl;
  // The trained model; replaced whole by train/load (atomic_store), read by orient
  // (atomic_load), so a reader always sees one complete model.
  std::shared_ptr<const grasp::Model> model;

  std::shared_ptr<const grasp::Model> current() const { return std::atomic_load(&model); }
  void replace(std::shared_ptr<const grasp::Model> m) { std::atomic_store(&model, std::move(m)); }
  // The model, or Error(kNotTrained).
  std::shared_ptr<const grasp::Model> trained() const {
    auto m = current();
    if (!m) grasp::fail(grasp::Status::kNotTrained, "the context has no model: call grasp_train or grasp_model_load first");
    return m;
  }
  // Preprocessing as the model does it; the defaults while untrained.
  grasp::PreprocessOptions preprocess_options() const {
    const auto m = current();
    return m ? m->options.preprocess : grasp::PreprocessOptions();
  }
};

struct grasp_dataset {
  grasp::Dataset impl;
};

// A teaching session: its dataset (what grasp_teach_dataset lends) and the folder holding it.
struct grasp_teach {
  explicit grasp_teach(const std::string& path) : folder(path, dataset.impl) {}
  grasp_dataset dataset;
  grasp::TeachFolder folder;
};
