// Isolation of the object at p_g in clutter, scored on labelled real scenes, beside PCL's LCCP
// segmentation on the same scenes in the same run.
//
//   grasp_segment_scenes [FOLDER] [--repetitions N] [--no-pcl] [--json FILE]
//                        [--concavity-angle DEG] [--normal-radius N]
//
// FOLDER holds labelled PCD scenes in the convention of the Object Segmentation Database
// (OSD; A. Richtsfeld, TU Wien) as modified by S. Alexandrov (mOSD, distributed with PCL's data
// repository, segmentation/mOSD): FIELDS label x y z rgba, camera frame, Kinect 640 × 480;
// label 0 unmeasured, 1–9 the table, 10k..10k+9 the parts of object k. Default FOLDER:
// ../shared/data/clouds/mosd beside the source tree (a copy that may not be redistributed:
// read from there, never copied into the repository). An unorganized scene (HEIGHT 1) is
// projected through the Kinect's nominal intrinsics (fx = fy = 525, cx 319.5, cy 239.5), as
// `grasp segment --intrinsics` would with the same numbers.
//
// Per object k: p_g is the object's point nearest the mean of its points ("a point on the object
// near its centre", camera frame); grasp_preprocess (the frame through the camera_files driver
// as `grasp segment --cloud` reads it) returns the object mask, with the default options (no
// concavity cut) and with the cut for clutter (GRASP_CLUTTER_CONCAVITY_ANGLE and the default
// normal_radius, or as given: `grasp segment --concavity-angle 40`); against the pixels labelled k: precision, recall,
// IoU. An object whose preprocessing fails scores 0. PCL: SupervoxelClustering + LCCPSegmentation with the parameters of PCL's own
// example (example_lccp_segmentation.cpp: voxel 0.0075 m, seed 0.03 m, colour 0, spatial 1,
// normal 4, concavity tolerance 10°, the single-camera transform), over all the scene's measured
// points, plain and with the example's extended convexity and sanity criterion (-ec -sc: k 1,
// both shown, as neither is better everywhere); its object is the segment of the point nearest
// p_g that LCCP labels.
// Times: median over the repetitions (grasp_preprocess: after one warm-up call), one run.
// Categories: by scene number, the OSD's own grouping (boxes 0–16, stacked 17–24, occluded
// 25–32, cylinders 33–42, mixed 43–54, complex 55–); and by set, the file name's prefix
// ("learn", "test"): isolation's constants were chosen on the learn scenes only.
#include <grasp/grasp.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>
#include <pcl/segmentation/lccp_segmentation.h>
#include <pcl/segmentation/supervoxel_clustering.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <dirent.h>
#include <fstream>
#include <map>
#include <string>
#include <vector>

namespace {

constexpr uint32_t kWidth = 640, kHeight = 480;
constexpr double kFx = 525, kFy = 525, kCx = 319.5, kCy = 239.5;

double now_ms() {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
double median(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return std::isnan(x); }), v.end());
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string category_of(const std::string& name) {
  const size_t digit = name.find_first_of("0123456789");
  if (digit == std::string::npos) return "other";
  const int n = std::atoi(name.c_str() + digit);
  if (n <= 16) return "boxes";
  if (n <= 24) return "stacked";
  if (n <= 32) return "occluded";
  if (n <= 42) return "cylinders";
  if (n <= 54) return "mixed";
  return "complex";
}

struct Score {
  double precision = 0, recall = 0, iou = 0;
};
Score score(const std::vector<uint8_t>& predicted, const std::vector<int>& object_of, int k) {
  size_t tp = 0, pred = 0, truth = 0;
  for (size_t i = 0; i < predicted.size(); ++i) {
    const bool t = object_of[i] == k;
    truth += t;
    pred += predicted[i] != 0;
    tp += t && predicted[i];
  }
  Score s;
  if (pred) s.precision = double(tp) / double(pred);
  if (truth) s.recall = double(tp) / double(truth);
  if (pred + truth > tp) s.iou = double(tp) / double(pred + truth - tp);
  return s;
}

// A time for JSON: null when the call failed (NaN is not JSON).
std::string ms_text(double ms) {
  if (std::isnan(ms)) return "null";
  char b[32];
  std::snprintf(b, sizeof b, "%.3f", ms);
  return b;
}

struct Row {
  std::string scene, category, set;
  int object = 0;
  size_t points = 0;
  Score plain, ours, pcl, pcl_ec;  // grasp without and with the cut, LCCP plain and -ec -sc
  std::string failure;             // ours (with the cut)
  double ms_plain = NAN, ms_ours = NAN;
};

}  // namespace

int main(int argc, char** argv) {
  std::string folder = GRASP_BENCH_SOURCE_DIR "/../shared/data/clouds/mosd", json_out;
  int reps = 5;
  bool with_pcl = true;
  double cut_deg = GRASP_CLUTTER_CONCAVITY_ANGLE * 180 / M_PI;
  uint32_t normal_radius = grasp_preprocess_options(GRASP_PREPROCESS_OPTIONS_INIT).normal_radius;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--repetitions" && i + 1 < argc) reps = std::max(1, std::atoi(argv[++i]));
    else if (a == "--no-pcl") with_pcl = false;
    else if (a == "--json" && i + 1 < argc) json_out = argv[++i];
    else if (a == "--concavity-angle" && i + 1 < argc) cut_deg = std::atof(argv[++i]);
    else if (a == "--normal-radius" && i + 1 < argc) normal_radius = uint32_t(std::atoi(argv[++i]));
    else if (!a.empty() && a[0] != '-') folder = a;
    else {
      std::fprintf(stderr, "usage: grasp_segment_scenes [FOLDER] [--repetitions N] [--no-pcl] [--json FILE] "
                           "[--concavity-angle DEG] [--normal-radius N]\n");
      return 2;
    }
  }
  std::vector<std::string> scenes;
  if (DIR* d = ::opendir(folder.c_str())) {
    while (const dirent* e = ::readdir(d)) {
      const std::string n = e->d_name;
      if (n.size() > 4 && n.substr(n.size() - 4) == ".pcd") scenes.push_back(n);
    }
    ::closedir(d);
  }
  if (scenes.empty()) {
    std::printf("SKIP: no .pcd scenes in %s\n", folder.c_str());
    return 0;
  }
  std::sort(scenes.begin(), scenes.end(), [](const std::string& a, const std::string& b) {
    const auto num = [](const std::string& s) { return std::atoi(s.c_str() + s.find_first_of("0123456789")); };
    return num(a) != num(b) ? num(a) < num(b) : a < b;
  });
  pcl::console::setVerbosityLevel(pcl::console::L_ERROR);
  grasp_ctx* ctx = nullptr;
  if (grasp_ctx_create(&ctx, GRASP_API_VERSION, nullptr) != GRASP_OK) return 1;
  std::vector<Row> rows;
  std::map<std::string, std::vector<double>> pcl_ms;
  for (const std::string& name : scenes) {
    const std::string path = folder + "/" + name;
    pcl::PointCloud<pcl::PointXYZRGBL>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZRGBL>);
    if (pcl::io::loadPCDFile(path, *cloud) != 0) {
      std::fprintf(stderr, "cannot read %s\n", path.c_str());
      return 1;
    }
    // The label of every pixel of the image the driver makes of the scene (an unorganized
    // scene: projected as camera_files projects it; the nearest point wins a pixel).
    const bool organized = cloud->height >= 2 && cloud->width >= 2;
    if (organized && (cloud->width != kWidth || cloud->height != kHeight)) {
      std::fprintf(stderr, "%s: %ux%u, not the Kinect's 640x480\n", name.c_str(), cloud->width, cloud->height);
      return 1;
    }
    const size_t pixels = size_t(kWidth) * kHeight;
    std::vector<int> object_of(pixels, -1);  // object id, 0 table, -1 nothing
    std::vector<float> depth(pixels, INFINITY);
    for (size_t i = 0; i < cloud->size(); ++i) {
      const auto& p = (*cloud)[i];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) || p.label == 0) continue;
      size_t j = i;
      if (!organized) {
        if (!(p.z > 0)) continue;
        const double u = std::round(kFx * p.x / p.z + kCx), v = std::round(kFy * p.y / p.z + kCy);
        if (!(u >= 0 && u < kWidth && v >= 0 && v < kHeight)) continue;
        j = size_t(v) * kWidth + size_t(u);
        if (depth[j] <= p.z) continue;
      }
      depth[j] = p.z;
      object_of[j] = p.label >= 10 ? int(p.label / 10) : 0;
    }
    // The frame, as `grasp segment --cloud` reads it.
    grasp_camera* cam = nullptr;
    std::string cfg = "{\"path\": \"" + path + "\"";
    if (!organized)
      cfg += ", \"intrinsics\": {\"width\": " + std::to_string(kWidth) + ", \"height\": " + std::to_string(kHeight) +
             ", \"fx\": " + std::to_string(kFx) + ", \"fy\": " + std::to_string(kFy) + ", \"cx\": " + std::to_string(kCx) +
             ", \"cy\": " + std::to_string(kCy) + "}";
    cfg += "}";
    grasp_frame frame = GRASP_FRAME_INIT;
    if (grasp_camera_open("camera_files", cfg.c_str(), &cam) != GRASP_OK || grasp_camera_capture(cam, &frame) != GRASP_OK) {
      std::fprintf(stderr, "%s: %s\n", name.c_str(), grasp_error_message());
      return 1;
    }
    // Objects and their p_g.
    std::map<int, std::vector<size_t>> members;
    for (size_t j = 0; j < pixels; ++j)
      if (object_of[j] > 0) members[object_of[j]].push_back(j);
    auto xyz = [&](size_t j) {
      return reinterpret_cast<const float*>(reinterpret_cast<const char*>(frame.xyz) + (j / kWidth) * frame.xyz_stride) +
             3 * (j % kWidth);
    };
    std::map<int, std::array<double, 3>> p_g;
    for (const auto& [k, js] : members) {
      double m[3] = {0, 0, 0};
      for (size_t j : js)
        for (int a = 0; a < 3; ++a) m[a] += xyz(j)[a] / double(js.size());
      double best = INFINITY;
      for (size_t j : js) {
        const float* p = xyz(j);
        const double d = std::hypot(p[0] - m[0], p[1] - m[1], p[2] - m[2]);
        if (d < best) {
          best = d;
          p_g[k] = {p[0], p[1], p[2]};
        }
      }
    }
    // PCL LCCP over the scene's measured points.
    std::map<int, std::vector<uint8_t>> pcl_masks[2];
    if (with_pcl) {
      pcl::PointCloud<pcl::PointXYZRGBA>::Ptr points(new pcl::PointCloud<pcl::PointXYZRGBA>);
      std::vector<size_t> pixel_of_point;
      for (size_t j = 0; j < pixels; ++j) {
        const float* p = xyz(j);
        if (std::isnan(p[0])) continue;
        pcl::PointXYZRGBA q;
        q.x = p[0];
        q.y = p[1];
        q.z = p[2];
        points->push_back(q);
        pixel_of_point.push_back(j);
      }
      for (int variant = 0; variant < 2; ++variant) {
        std::vector<uint32_t> segment_of_point;
        for (int r = 0; r < reps; ++r) {
          const double t0 = now_ms();
          pcl::SupervoxelClustering<pcl::PointXYZRGBA> super(0.0075f, 0.03f);
          super.setUseSingleCameraTransform(true);
          super.setInputCloud(points);
          super.setColorImportance(0.0f);
          super.setSpatialImportance(1.0f);
          super.setNormalImportance(4.0f);
          std::map<std::uint32_t, pcl::Supervoxel<pcl::PointXYZRGBA>::Ptr> clusters;
          super.extract(clusters);
          std::multimap<std::uint32_t, std::uint32_t> adjacency;
          super.getSupervoxelAdjacency(adjacency);
          pcl::LCCPSegmentation<pcl::PointXYZRGBA> lccp;
          lccp.setConcavityToleranceThreshold(10.0f);
          if (variant == 1) {
            lccp.setKFactor(1);
            lccp.setSanityCheck(true);
          }
          lccp.setInputSupervoxels(clusters, adjacency);
          lccp.segment();
          pcl::PointCloud<pcl::PointXYZL>::Ptr labelled = super.getLabeledCloud();
          lccp.relabelCloud(*labelled);
          if (variant == 0) pcl_ms[name].push_back(now_ms() - t0);
          segment_of_point.assign(labelled->size(), 0);
          for (size_t i = 0; i < labelled->size(); ++i) segment_of_point[i] = (*labelled)[i].label;
        }
        for (const auto& [k, g] : p_g) {
          size_t nearest = 0;
          double best = INFINITY;
          for (size_t i = 0; i < points->size(); ++i) {
            if (segment_of_point[i] == 0) continue;
            const auto& p = (*points)[i];
            const double d = std::hypot(p.x - g[0], p.y - g[1], p.z - g[2]);
            if (d < best) best = d, nearest = i;
          }
          std::vector<uint8_t> mask(pixels, 0);
          for (size_t i = 0; i < points->size(); ++i)
            if (segment_of_point[i] == segment_of_point[nearest]) mask[pixel_of_point[i]] = 1;
          pcl_masks[variant][k] = std::move(mask);
        }
      }
    }
    for (const auto& [k, g] : p_g) {
      Row row;
      row.scene = name.substr(0, name.size() - 4);
      row.category = category_of(name);
      row.set = name.compare(0, 5, "learn") == 0 ? "learn" : name.compare(0, 4, "test") == 0 ? "test" : "other";
      row.object = k;
      row.points = members[k].size();
      for (int cut = 0; cut < 2; ++cut) {
        grasp_preprocess_options options = GRASP_PREPROCESS_OPTIONS_INIT;
        if (cut) {
          options.concavity_angle = cut_deg * M_PI / 180;
          options.normal_radius = normal_radius;
        }
        std::vector<uint8_t> mask(pixels, 0);
        std::vector<double> t;
        std::string failure;
        for (int r = 0; r <= reps; ++r) {
          grasp_preprocess_result res;
          res.struct_size = sizeof res;
          const double t0 = now_ms();
          const int st = grasp_preprocess(ctx, &frame, g.data(), &options, &res, mask.data());
          if (r > 0) t.push_back(now_ms() - t0);
          if (st != GRASP_OK) {
            failure = grasp_error_message();
            std::fill(mask.begin(), mask.end(), 0);
            break;
          }
        }
        (cut ? row.ms_ours : row.ms_plain) = median(t);
        (cut ? row.ours : row.plain) = score(mask, object_of, k);
        if (cut) row.failure = failure;
      }
      if (with_pcl) {
        row.pcl = score(pcl_masks[0][k], object_of, k);
        row.pcl_ec = score(pcl_masks[1][k], object_of, k);
      }
      rows.push_back(row);
    }
    grasp_camera_close(cam);
  }
  grasp_ctx_destroy(ctx);

  std::printf("scenes: %s (%zu), objects: %zu; grasp_preprocess vs PCL %d.%d.%d LCCP (plain; -ec -sc); times median of "
              "%d\n\n",
              folder.c_str(), scenes.size(), rows.size(), PCL_MAJOR_VERSION, PCL_MINOR_VERSION, PCL_REVISION_VERSION,
              reps);
  std::printf("| scene | object | points | plain IoU | grasp P | R | IoU | ms | LCCP P | R | IoU | LCCP-ec P | R | IoU |\n"
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Row& r : rows)
    std::printf("| %s | %d | %zu | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f |%s%s\n",
                r.scene.c_str(), r.object, r.points, r.plain.iou, r.ours.precision, r.ours.recall, r.ours.iou,
                r.ms_ours, r.pcl.precision, r.pcl.recall, r.pcl.iou, r.pcl_ec.precision, r.pcl_ec.recall,
                r.pcl_ec.iou, r.failure.empty() ? "" : " failed: ", r.failure.c_str());
  std::printf("\nMedians per object (plain: grasp's default isolation; grasp: with the concavity cut, %g°, normal "
              "radius %u):\n\n"
              "| scenes | objects | plain P | R | IoU | ms | grasp P | R | IoU | ms | LCCP P | R | IoU | ms | "
              "LCCP-ec P | R | IoU |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
              cut_deg, normal_radius);
  std::vector<std::string> order;
  for (const Row& r : rows)
    if (std::find(order.begin(), order.end(), r.category) == order.end()) order.push_back(r.category);
  order.insert(order.end(), {"learn", "test", "all"});
  for (const std::string& c : order) {
    constexpr int kColumns = 14;
    std::vector<double> v[kColumns], lms;
    std::vector<std::string> seen;
    for (const Row& r : rows) {
      if (c != "all" && r.category != c && r.set != c) continue;
      const double x[kColumns] = {r.plain.precision, r.plain.recall, r.plain.iou,   r.ms_plain,
                                  r.ours.precision,  r.ours.recall,  r.ours.iou,    r.ms_ours,
                                  r.pcl.precision,   r.pcl.recall,   r.pcl.iou,     r.pcl_ec.precision,
                                  r.pcl_ec.recall,   r.pcl_ec.iou};
      for (int k = 0; k < kColumns; ++k) v[k].push_back(x[k]);
      if (std::find(seen.begin(), seen.end(), r.scene) == seen.end()) {
        seen.push_back(r.scene);
        if (with_pcl) lms.push_back(median(pcl_ms[r.scene + ".pcd"]));
      }
    }
    if (v[0].empty()) continue;
    const std::string label = c == "learn" ? "learn (tuned on)" : c == "test" ? "test (held out)" : c;
    std::printf("| %s | %zu |", label.c_str(), v[0].size());
    for (int k = 0; k < 11; ++k) std::printf(k == 3 || k == 7 ? " %.2f |" : " %.2f |", median(v[k]));
    std::printf(" %.0f |", median(lms));
    for (int k = 11; k < kColumns; ++k) std::printf(" %.2f |", median(v[k]));
    std::printf("\n");
  }
  if (!json_out.empty()) {
    std::ofstream out(json_out);
    out << "[\n";
    for (size_t i = 0; i < rows.size(); ++i) {
      const Row& r = rows[i];
      char line[512];
      std::snprintf(line, sizeof line,
                    "  {\"scene\": \"%s\", \"category\": \"%s\", \"object\": %d, \"points\": %zu, \"plain_iou\": %.4f, "
                    "\"precision\": %.4f, "
                    "\"recall\": %.4f, \"iou\": %.4f, \"ms\": %s, \"lccp_precision\": %.4f, \"lccp_recall\": %.4f, "
                    "\"lccp_iou\": %.4f, \"lccp_ec_iou\": %.4f, \"failed\": %s}%s\n",
                    r.scene.c_str(), r.category.c_str(), r.object, r.points, r.plain.iou, r.ours.precision, r.ours.recall, r.ours.iou,
                    ms_text(r.ms_ours).c_str(), r.pcl.precision, r.pcl.recall, r.pcl.iou, r.pcl_ec.iou, r.failure.empty() ? "false" : "true",
                    i + 1 < rows.size() ? "," : "");
      out << line;
    }
    out << "]\n";
  }
  return 0;
}
