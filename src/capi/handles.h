// The C handles' definitions, shared by the shims that use them.
#pragma once

#include <memory>

#include "core/context.h"
#include "core/dataset.h"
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
};

struct grasp_dataset {
  grasp::Dataset impl;
};
