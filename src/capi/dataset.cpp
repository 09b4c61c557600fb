#include <Eigen/Core>
#include <cmath>
#include <memory>
#include <vector>

#include "capi/handles.h"
#include "capi/camera_geometry.h"
#include "capi/structs.h"
#include "core/dataset_io.h"
#include "core/dataset.h"

namespace {

constexpr grasp_demonstration kDefaultDemo = GRASP_DEMONSTRATION_INIT;

const grasp::Dataset& checked(const grasp_dataset* ds) {
  grasp::capi::require_arg(ds, "dataset");
  return ds->impl;
}

void check_index(uint32_t index, size_t count, const char* what) {
  grasp::require(index < count, std::string(what) + " index " + std::to_string(index) +
                                    " is out of range (the dataset has " +
                                    std::to_string(count) + ")");
}

}  // namespace

extern "C" {

GRASP_API int grasp_dataset_create(grasp_dataset** out) {
  GRASP_CAPI_BEGIN
  grasp::capi::require_arg(out, "out");
  *out = new grasp_dataset();
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API void grasp_dataset_destroy(grasp_dataset* dataset) { delete dataset; }

GRASP_API int grasp_dataset_add_view(grasp_dataset* dataset, const char* class_name, double alpha,
                                     const grasp_frame* frame, uint32_t* out_index) {
  GRASP_CAPI_BEGIN
  grasp::capi::require_arg(dataset, "dataset");
  grasp::capi::require_arg(class_name, "class_name");
  const grasp::FrameRef view = grasp::capi::frame_view(frame);
  const uint32_t index = dataset->impl.add_view(class_name, alpha, view);
  if (out_index) *out_index = index;
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_demonstration_init(grasp_demonstration* demo, uint32_t struct_size) {
  GRASP_CAPI_BEGIN
  grasp::capi::init_versioned(demo, struct_size, kDefaultDemo, "demo");
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_dataset_add_demonstration(grasp_dataset* dataset,
                                              const grasp_demonstration* demo,
                                              uint32_t* out_index) {
  GRASP_CAPI_BEGIN
  grasp::capi::require_arg(dataset, "dataset");
  const grasp_demonstration d = grasp::capi::read_versioned(demo, kDefaultDemo, "demo");
  grasp::capi::require_arg(d.class_name, "demo->class_name");
  const Eigen::Matrix4d pose = Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(d.pose);
  const Eigen::Vector3d mean(d.object_mean[0], d.object_mean[1], d.object_mean[2]);
  const uint32_t index = dataset->impl.add_demonstration(
      d.class_name, d.alpha, pose, static_cast<grasp::DemoReference>(d.reference), mean);
  if (out_index) *out_index = index;
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_dataset_class_count(const grasp_dataset* dataset, uint32_t* out_count) {
  GRASP_CAPI_BEGIN
  const grasp::Dataset& ds = checked(dataset);
  grasp::capi::require_arg(out_count, "out_count");
  *out_count = static_cast<uint32_t>(ds.class_count());
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_dataset_view_count(const grasp_dataset* dataset, uint32_t* out_count) {
  GRASP_CAPI_BEGIN
  const grasp::Dataset& ds = checked(dataset);
  grasp::capi::require_arg(out_count, "out_count");
  *out_count = static_cast<uint32_t>(ds.view_count());
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_dataset_demonstration_count(const grasp_dataset* dataset,
                                                uint32_t* out_count) {
  GRASP_CAPI_BEGIN
  const grasp::Dataset& ds = checked(dataset);
  grasp::capi::require_arg(out_count, "out_count");
  *out_count = static_cast<uint32_t>(ds.demonstration_count());
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_dataset_class_name(const grasp_dataset* dataset, uint32_t index,
                                       const char** out_name) {
  GRASP_CAPI_BEGIN
  const grasp::Dataset& ds = checked(dataset);
  grasp::capi::require_arg(out_name, "out_name");
  check_index(index, ds.class_count(), "class");
  *out_name = ds.class_name(index).c_str();
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_dataset_get_view(const grasp_dataset* dataset, uint32_t index,
                                     uint32_t* out_class, double* out_alpha,
                                     grasp_frame* out_frame) {
  GRASP_CAPI_BEGIN
  const grasp::Dataset& ds = checked(dataset);
  check_index(index, ds.view_count(), "view");
  if (out_frame) grasp::capi::check_out_size<grasp_frame>(out_frame->struct_size, "out_frame");
  const grasp::ViewRecord& v = ds.view(index);
  if (out_frame) {
    grasp_frame f = GRASP_FRAME_INIT;
    f.width = v.frame.width();
    f.height = v.frame.height();
    f.coords = static_cast<uint32_t>(v.frame.coords());
    f.xyz = v.frame.xyz().data();
    f.xyz_stride = size_t(f.width) * 3 * sizeof(float);
    f.rgb = v.frame.rgb().empty() ? nullptr : v.frame.rgb().data();
    f.rgb_stride = f.rgb ? size_t(f.width) * 3 : 0;
    grasp::capi::write_versioned(f, out_frame, out_frame->struct_size);
  }
  if (out_class) *out_class = v.class_id;
  if (out_alpha) *out_alpha = v.alpha;
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_dataset_set_camera(grasp_dataset* dataset, const grasp_camera_geometry* camera) {
  GRASP_CAPI_BEGIN
  grasp::capi::require_arg(dataset, "dataset");
  if (!camera) {
    dataset->impl.set_camera(grasp::CameraGeometry());
    return GRASP_OK;
  }
  const grasp_camera_geometry defaults = grasp::capi::to_c(grasp::CameraGeometry());
  const grasp_camera_geometry c = grasp::capi::read_versioned(camera, defaults, "camera");
  dataset->impl.set_camera(grasp::capi::recorded_from_c(c));
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_dataset_get_camera(const grasp_dataset* dataset, grasp_camera_geometry* out) {
  GRASP_CAPI_BEGIN
  const grasp::Dataset& ds = checked(dataset);
  grasp::capi::require_arg(out, "out");
  grasp::capi::check_out_size<grasp_camera_geometry>(out->struct_size, "out");
  grasp::capi::write_versioned(grasp::capi::to_c(ds.camera()), out, out->struct_size);
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_dataset_get_demonstration(const grasp_dataset* dataset, uint32_t index,
                                              grasp_demonstration* out_demo) {
  GRASP_CAPI_BEGIN
  const grasp::Dataset& ds = checked(dataset);
  grasp::capi::require_arg(out_demo, "out_demo");
  check_index(index, ds.demonstration_count(), "demonstration");
  grasp::capi::check_out_size<grasp_demonstration>(out_demo->struct_size, "out_demo");
  const grasp::Demonstration& d = ds.demonstration(index);
  grasp_demonstration o = kDefaultDemo;
  o.reference = static_cast<uint32_t>(d.reference);
  o.class_name = ds.class_name(d.class_id).c_str();
  o.alpha = d.alpha;
  Eigen::Map<Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(o.pose) = d.pose;
  for (int i = 0; i < 3; ++i) o.object_mean[i] = d.object_mean[i];
  grasp::capi::write_versioned(o, out_demo, out_demo->struct_size);
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_frame_write_pcd(const grasp_frame* frame, const uint8_t* mask, const char* path) {
  GRASP_CAPI_BEGIN
  grasp::capi::require_arg(path, "path");
  const grasp::FrameRef view = grasp::capi::frame_view(frame);
  if (!mask) {
    grasp::write_pcd(view, path);
    return GRASP_OK;
  }
  grasp::Frame copy(view);
  std::vector<float> xyz = copy.xyz();
  for (size_t i = 0; i < view.pixel_count(); ++i)
    if (!mask[i]) xyz[3 * i] = xyz[3 * i + 1] = xyz[3 * i + 2] = NAN;
  const grasp::Frame masked(copy.width(), copy.height(), copy.coords(), std::move(xyz), copy.rgb());
  grasp::write_pcd(masked.view(), path);
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_dataset_save(const grasp_dataset* dataset, const char* folder) {
  GRASP_CAPI_BEGIN
  const grasp::Dataset& ds = checked(dataset);
  grasp::capi::require_arg(folder, "folder");
  grasp::save_dataset(ds, folder);
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_dataset_load(const char* folder, grasp_dataset** out) {
  GRASP_CAPI_BEGIN
  grasp::capi::require_arg(folder, "folder");
  grasp::capi::require_arg(out, "out");
  auto ds = std::make_unique<grasp_dataset>();
  ds->impl = grasp::load_dataset(folder);
  *out = ds.release();
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_teach_open(const char* folder, grasp_teach** out) {
  GRASP_CAPI_BEGIN
  grasp::capi::require_arg(folder, "folder");
  grasp::capi::require_arg(out, "out");
  *out = new grasp_teach(folder);
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API void grasp_teach_close(grasp_teach* teach) { delete teach; }

GRASP_API int grasp_teach_add_view(grasp_teach* teach, const char* class_name, double alpha, const grasp_frame* frame,
                                   uint32_t* out_index) {
  GRASP_CAPI_BEGIN
  grasp::capi::require_arg(teach, "teach");
  grasp::capi::require_arg(class_name, "class_name");
  const uint32_t index = teach->folder.add_view(class_name, alpha, grasp::capi::frame_view(frame));
  if (out_index) *out_index = index;
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_teach_add_demonstration(grasp_teach* teach, const double pose[16], uint32_t* out_index) {
  GRASP_CAPI_BEGIN
  grasp::capi::require_arg(teach, "teach");
  grasp::capi::require_arg(pose, "pose");
  const uint32_t index = teach->folder.add_demonstration(Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(pose));
  if (out_index) *out_index = index;
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_teach_undo(grasp_teach* teach, uint32_t* out_undid) {
  GRASP_CAPI_BEGIN
  grasp::capi::require_arg(teach, "teach");
  const grasp::TeachFolder::Undone u = teach->folder.undo();
  if (out_undid)
    *out_undid = u == grasp::TeachFolder::Undone::kDemonstration ? GRASP_TEACH_UNDID_DEMONSTRATION
                 : u == grasp::TeachFolder::Undone::kView        ? GRASP_TEACH_UNDID_VIEW
                                                                 : GRASP_TEACH_UNDID_NOTHING;
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_teach_dataset(const grasp_teach* teach, const grasp_dataset** out) {
  GRASP_CAPI_BEGIN
  grasp::capi::require_arg(teach, "teach");
  grasp::capi::require_arg(out, "out");
  *out = &teach->dataset;
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_teach_view_demonstrations(const grasp_teach* teach, uint32_t view, uint32_t* out_count) {
  GRASP_CAPI_BEGIN
  grasp::capi::require_arg(teach, "teach");
  grasp::capi::require_arg(out_count, "out_count");
  const std::vector<uint32_t> n = teach->folder.demonstrations_per_view();
  check_index(view, n.size(), "view");
  *out_count = n[view];
  return GRASP_OK;
  GRASP_CAPI_END
}

}  // extern "C"
