// Shared, built-once state of the benchmarks: the paper-size simulated training set (216 views,
// ~24k demonstrations), a context trained on it, its model file, simulated query frames and the
// real stereo cloud. Everything is created on first use and kept for the whole process, so no
// benchmark pays for it inside its timing loop.
#pragma once

#include <grasp/grasp.h>
#include <grasp/sim.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/model.h"

namespace bench {

// A frame and the grasp point on its object, owning the pixels.
struct Query {
  std::string name;
  uint32_t width = 0, height = 0;
  uint32_t coords = GRASP_COORDS_BASE;
  std::vector<float> xyz;
  std::vector<uint8_t> rgb;
  double grasp_point[3] = {0, 0, 0};
  bool classified_correctly = false;  // set by the scaling benchmark (grasp_orient's class == name)
  grasp_frame frame() const;
  grasp::FrameRef view() const;
};

struct Paper {
  grasp_dataset* dataset = nullptr;  // the paper-size training set
  uint32_t views = 0, demonstrations = 0;
  double generate_seconds = 0;
  grasp_ctx* ctx = nullptr;          // trained on `dataset`
  double train_seconds = 0;          // the first training (the one that built ctx)
  std::string model_path;            // ctx's model, saved
  std::shared_ptr<const grasp::Model> model;  // the same file, loaded into the C++ core
  std::vector<Query> queries;        // simulated 640x480 frames of training objects at unseen α
};

// The paper-size set and its model (built on first call: ~10-20 s).
Paper& paper();

// Renders object `object` at rotation alpha (radians) at (0.6, 0) with the default noisy
// camera scaled to width x height (intrinsics scaled with the image); the grasp point is the
// measured object pixel nearest the object's pixel centroid. Returns false on failure.
bool render_query(const char* object, double alpha, uint32_t width, uint32_t height,
                  uint64_t seed, Query* out);

// The recording at `path` (a .pcd file or an RGB-D capture folder) read through the camera_files
// driver as `grasp segment` reads it, into *out (its grasp point untouched); false with the
// reason in *why when it is absent or cannot be read.
bool capture_query(const std::string& path, const std::string& name, Query* out, std::string* why);

// The real stereo cloud read through the camera_files driver; null when the file is absent or
// the pipeline finds no object in it (the reason in *why).
const Query* real_cloud(std::string* why);

// Path of the real cloud.
std::string real_cloud_path();

// Aborts the process with the call's error message when status is not GRASP_OK (benchmarks
// set-up must not fail silently).
void check(int status, const char* what);

}  // namespace bench
