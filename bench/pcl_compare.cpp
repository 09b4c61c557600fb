// Our preprocessing against the PCL pipeline a user would otherwise write, on the same real
// stereo cloud: PassThrough (z in [0, 1.5] m, as PCL's tutorials) + SACSegmentation plane
// removal (RANSAC, 1 cm: our ε_T) + StatisticalOutlierRemoval (mean K 50, 1σ, the tutorial's
// values). Prints median times over repetitions and the points each keeps and keep in common
// (organized pixel indices).
//   grasp_pcl_compare [CLOUD.pcd] [REPETITIONS]
// PCL is linked here only; libgrasp stays free of it.
#include <grasp/grasp.h>
#include <pcl/ModelCoefficients.h>
#include <pcl/filters/passthrough.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

namespace {
double now_ms() {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
int fail(int st, const char* what) {
  std::fprintf(stderr, "%s: %s (%s)\n", what, grasp_status_name(st), grasp_error_message());
  return 1;
}
}  // namespace

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1]
                                    : GRASP_BENCH_SOURCE_DIR "/data/clouds/pcl/table_scene_mug_stereo_textured.pcd";
  const int reps = argc > 2 ? std::atoi(argv[2]) : 21;
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  if (pcl::io::loadPCDFile<pcl::PointXYZ>(path, *cloud) != 0) {
    std::printf("SKIP: cannot read %s\n", path.c_str());
    return 0;
  }

  // PCL: PassThrough → plane RANSAC → remove inliers → SOR, all by indices into the organized cloud.
  std::vector<double> t_pcl;
  std::vector<int> pcl_kept;
  size_t pass_kept = 0, plane_inliers = 0;
  for (int r = 0; r < reps; ++r) {
    const double t0 = now_ms();
    pcl::PassThrough<pcl::PointXYZ> pass;
    pass.setInputCloud(cloud);
    pass.setFilterFieldName("z");
    pass.setFilterLimits(0.0f, 1.5f);
    pcl::IndicesPtr passed(new std::vector<int>);
    pass.filter(*passed);
    pcl::SACSegmentation<pcl::PointXYZ> seg;
    seg.setOptimizeCoefficients(true);
    seg.setModelType(pcl::SACMODEL_PLANE);
    seg.setMethodType(pcl::SAC_RANSAC);
    seg.setDistanceThreshold(0.01);
    seg.setMaxIterations(1000);
    seg.setInputCloud(cloud);
    seg.setIndices(passed);
    pcl::PointIndices inliers;
    pcl::ModelCoefficients coef;
    seg.segment(inliers, coef);
    std::vector<int> in = inliers.indices;
    std::sort(in.begin(), in.end());
    pcl::IndicesPtr rest(new std::vector<int>);
    std::set_difference(passed->begin(), passed->end(), in.begin(), in.end(), std::back_inserter(*rest));
    pcl::StatisticalOutlierRemoval<pcl::PointXYZ> sor;
    sor.setInputCloud(cloud);
    sor.setIndices(rest);
    sor.setMeanK(50);
    sor.setStddevMulThresh(1.0);
    std::vector<int> kept;
    sor.filter(kept);
    t_pcl.push_back(now_ms() - t0);
    pass_kept = passed->size();
    plane_inliers = in.size();
    pcl_kept = kept;
  }
  std::sort(pcl_kept.begin(), pcl_kept.end());

  // grasp: the frame through the camera_files driver, grasp_preprocess with no grasp point (the
  // largest object above the table), the same repetitions.
  grasp_camera* cam = nullptr;
  const std::string cfg = "{\"path\": \"" + path + "\"}";
  int st = grasp_camera_open("camera_files", cfg.c_str(), &cam);
  if (st != GRASP_OK) return fail(st, "grasp_camera_open");
  grasp_frame frame = GRASP_FRAME_INIT;
  if ((st = grasp_camera_capture(cam, &frame)) != GRASP_OK) return fail(st, "grasp_camera_capture");
  grasp_ctx* ctx = nullptr;
  if ((st = grasp_ctx_create(&ctx, GRASP_API_VERSION, nullptr)) != GRASP_OK) return fail(st, "grasp_ctx_create");
  std::vector<uint8_t> mask(size_t(frame.width) * frame.height);
  grasp_preprocess_result res;
  std::vector<double> t_ours;
  for (int r = 0; r < reps + 1; ++r) {  // the first call sizes the thread's scratch
    res.struct_size = sizeof res;
    const double t0 = now_ms();
    st = grasp_preprocess(ctx, &frame, nullptr, nullptr, &res, mask.data());
    if (r > 0) t_ours.push_back(now_ms() - t0);
    if (st != GRASP_OK) return fail(st, "grasp_preprocess");
  }
  size_t common = 0, ours = 0;
  for (size_t i = 0; i < mask.size(); ++i)
    if (mask[i]) {
      ++ours;
      common += std::binary_search(pcl_kept.begin(), pcl_kept.end(), int(i));
    }
  // And ours without isolation: every point above the table (what the PCL pipeline's kept set
  // is comparable to), from measured - removed_table - removed_outliers is not available
  // separately, so report the counts.
  std::printf("cloud %s: %u x %u, %u measured points\n", path.c_str(), frame.width, frame.height, res.measured);
  std::printf("PCL %d.%d.%d  PassThrough+SACSegmentation+SOR: median %.2f ms over %d runs; passthrough %zu, plane "
              "inliers %zu, kept %zu\n",
              PCL_MAJOR_VERSION, PCL_MINOR_VERSION, PCL_REVISION_VERSION, median(t_pcl), reps, pass_kept, plane_inliers,
              pcl_kept.size());
  std::printf("grasp_preprocess (table, isolation, IQR): median %.2f ms over %d runs; table %u, other clusters %u, "
              "outliers %u, kept %zu\n",
              median(t_ours), reps, res.removed_table, res.removed_isolation, res.removed_outliers, ours);
  std::printf("in common: %zu of grasp's %zu kept points are also kept by PCL (%.1f %%); PCL/grasp time ratio %.1fx\n",
              common, ours, ours ? 100.0 * double(common) / double(ours) : 0.0, median(t_pcl) / median(t_ours));
  grasp_ctx_destroy(ctx);
  grasp_camera_close(cam);
  return 0;
}
