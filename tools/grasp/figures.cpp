#include "figures.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cli.h"
#include "grasp/eval.h"

namespace cli {

namespace {

const cv::Scalar kInk(40, 40, 40), kBlue(180, 110, 30), kOrange(30, 130, 240), kGrey(200, 200, 200);

void text(cv::Mat& m, const std::string& s, cv::Point p, double scale = 0.45, cv::Scalar c = kInk, int thick = 1) {
  cv::putText(m, s, p, cv::FONT_HERSHEY_SIMPLEX, scale, c, thick, cv::LINE_AA);
}

void save(const cv::Mat& m, const std::string& path, std::vector<std::string>& written) {
  if (!cv::imwrite(path, m)) throw Failure("cannot write " + path);
  written.push_back(path.substr(path.find_last_of('/') + 1));
}

cv::Mat confusion(const ev::Confusion& m, const std::vector<std::string>& rows, const std::vector<std::string>& cols,
                  const std::string& title) {
  const int cell = 56, left = 150, top = 150;
  cv::Mat img(top + cell * int(rows.size()) + 30, left + cell * int(cols.size()) + 30, CV_8UC3, cv::Scalar(255, 255, 255));
  text(img, title, {10, 25}, 0.6, kInk, 1);
  for (size_t r = 0; r < rows.size(); ++r) {
    int total = 0;
    for (size_t c = 0; c < cols.size(); ++c) total += int(m.at(r).at(c));
    for (size_t c = 0; c < cols.size(); ++c) {
      const int v = int(m.at(r).at(c));
      const double f = total ? double(v) / total : 0;
      const cv::Rect box(left + int(c) * cell, top + int(r) * cell, cell - 2, cell - 2);
      cv::rectangle(img, box, cv::Scalar(255 - 200 * f, 255 - 120 * f, 255 - 40 * f), cv::FILLED);
      text(img, std::to_string(v), {box.x + 14, box.y + 34}, 0.55, f > 0.6 ? cv::Scalar(255, 255, 255) : kInk);
    }
    text(img, rows[r], {8, top + int(r) * cell + 34});
  }
  for (size_t c = 0; c < cols.size(); ++c) {
    cv::Mat label(20, 140, CV_8UC3, cv::Scalar(255, 255, 255));
    text(label, cols[c], {2, 15});
    cv::Mat rot;
    cv::rotate(label, rot, cv::ROTATE_90_COUNTERCLOCKWISE);
    rot.copyTo(img(cv::Rect(left + int(c) * cell + 18, 8, rot.cols, rot.rows)));
  }
  return img;
}

cv::Mat histogram(const std::map<std::string, std::vector<double>>& errors, double step, const std::string& title) {
  // Two series: asymmetric classes (the protocol's symmetry table: order 1) and partially
  // symmetric ones, 10° bins to 180°.
  const int bins = 18, w = 640, h = 360, left = 60, bottom = 300, right = 620;
  std::vector<int> a(bins, 0), p(bins, 0);
  for (const auto& [name, v] : errors) {
    const bool asym = grasp_eval_symmetry_order(name.c_str()) == 1;
    for (double e : v) (asym ? a : p)[std::min(bins - 1, int(e / 10))]++;
  }
  const int peak = std::max(1, std::max(*std::max_element(a.begin(), a.end()), *std::max_element(p.begin(), p.end())));
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  text(img, title, {10, 22}, 0.55);
  const double bw = double(right - left) / bins;
  for (int b = 0; b < bins; ++b) {
    const int ha = int(240.0 * a[size_t(b)] / peak), hp = int(240.0 * p[size_t(b)] / peak);
    cv::rectangle(img, cv::Rect(left + int(b * bw) + 2, bottom - ha, int(bw / 2) - 2, ha), kBlue, cv::FILLED);
    cv::rectangle(img, cv::Rect(left + int(b * bw + bw / 2), bottom - hp, int(bw / 2) - 2, hp), kOrange, cv::FILLED);
    if (b % 3 == 0) text(img, std::to_string(b * 10), {left + int(b * bw), bottom + 18}, 0.4);
  }
  cv::line(img, {left, bottom}, {right, bottom}, kInk);
  const int sx = left + int(step / 10 * bw * 1.5);
  cv::line(img, {sx, 40}, {sx, bottom}, kGrey, 1);
  text(img, "1.5 steps", {sx + 4, 52}, 0.4);
  text(img, "rotation error, degrees (modulo symmetry)", {left + 150, bottom + 42}, 0.45);
  cv::rectangle(img, cv::Rect(w - 230, 40, 12, 12), kBlue, cv::FILLED);
  text(img, "asymmetric", {w - 212, 51}, 0.4);
  cv::rectangle(img, cv::Rect(w - 230, 60, 12, 12), kOrange, cv::FILLED);
  text(img, "half-turn symmetric", {w - 212, 71}, 0.4);
  text(img, "peak " + std::to_string(peak), {8, 52}, 0.4);
  return img;
}

cv::Mat timing(const ev::Timing& t) {
  const std::vector<std::pair<std::string, std::pair<double, double>>> rows = {
      {"preprocessing", {t.preprocess, t.paper.at("outlier_removal")}},
      {"classification", {t.classify, t.paper.at("classification")}},
      {"rotation (wrist)", {t.rotation, t.paper.at("wrist")}},
      {"nearest neighbour", {t.approach, t.paper.at("nearest_neighbour")}},
      {"inverse kinematics", {t.ik, t.paper.at("ik")}},
      {"total", {t.total, t.paper.at("total")}}};
  const int w = 720, left = 170, right = 700, row = 46;
  cv::Mat img(70 + row * int(rows.size()), w, CV_8UC3, cv::Scalar(255, 255, 255));
  text(img, "time per grasp, ms (log scale): ours (blue) vs the paper's Matlab (orange)", {10, 22}, 0.5);
  auto x_of = [&](double ms) {  // log scale 0.001 ms .. 1000 ms
    const double l = (std::log10(std::max(ms, 1e-3)) + 3) / 6;
    return left + int(l * (right - left));
  };
  for (size_t i = 0; i < rows.size(); ++i) {
    const int y = 50 + row * int(i);
    text(img, rows[i].first, {8, y + 22});
    cv::rectangle(img, cv::Rect(left, y + 4, x_of(rows[i].second.first) - left, 14), kBlue, cv::FILLED);
    cv::rectangle(img, cv::Rect(left, y + 20, x_of(rows[i].second.second) - left, 14), kOrange, cv::FILLED);
    char b[64];
    std::snprintf(b, sizeof b, "%.3f", rows[i].second.first);
    text(img, b, {x_of(rows[i].second.first) + 4, y + 16}, 0.38);
    std::snprintf(b, sizeof b, "%.1f", rows[i].second.second);
    text(img, b, {x_of(rows[i].second.second) + 4, y + 32}, 0.38);
  }
  return img;
}

// Projects a base-frame point with the camera; false behind it.
bool project(const Snapshot& s, const double p[3], cv::Point* out) {
  const double* T = s.camera_pose;  // camera in base: p_cam = Rᵀ (p − t)
  const double d[3] = {p[0] - T[3], p[1] - T[7], p[2] - T[11]};
  const double x = T[0] * d[0] + T[4] * d[1] + T[8] * d[2], y = T[1] * d[0] + T[5] * d[1] + T[9] * d[2],
               z = T[2] * d[0] + T[6] * d[1] + T[10] * d[2];
  if (z <= 1e-6) return false;
  *out = cv::Point(int(std::lround(s.fx * x / z + s.cx)), int(std::lround(s.fy * y / z + s.cy)));
  return true;
}

cv::Mat frame(const Snapshot& s, bool with_caption = true) {
  cv::Mat rgb(int(s.height), int(s.width), CV_8UC3, const_cast<uint8_t*>(s.rgb.data()));
  cv::Mat img;
  cv::cvtColor(rgb, img, cv::COLOR_RGB2BGR);
  const double* P = s.tool_pose;
  auto at = [&](double along_y, double along_z, cv::Point* q) {
    double p[3];
    for (int r = 0; r < 3; ++r) p[r] = P[4 * r + 3] + along_y * P[4 * r + 1] + along_z * P[4 * r + 2];
    return project(s, p, q);
  };
  cv::Point palm_l, palm_r, tip_l, tip_r, back;
  const double h = s.aperture / 2, L = s.finger_length;
  if (!s.fingers.empty()) {
    // The simulated fingers: each a polyline base → knuckle → tip, the bases joined (the
    // palm), the approach axis behind the palm's centre.
    const cv::Scalar green(60, 200, 60);
    std::vector<cv::Point> bases;
    for (const auto& f : s.fingers) {
      cv::Point q[3];
      if (!project(s, f[0].data(), &q[0]) || !project(s, f[1].data(), &q[1]) || !project(s, f[2].data(), &q[2])) continue;
      cv::line(img, q[0], q[1], green, 3, cv::LINE_AA);
      cv::line(img, q[1], q[2], green, 3, cv::LINE_AA);
      bases.push_back(q[0]);
    }
    for (size_t i = 0; i + 1 < bases.size(); ++i) cv::line(img, bases[i], bases[i + 1], green, 3, cv::LINE_AA);
    cv::Point centre;
    if (at(0, 0, &centre) && at(0, -0.08, &back)) cv::line(img, back, centre, green, 2, cv::LINE_AA);
  } else if (at(h, 0, &palm_l) && at(-h, 0, &palm_r) && at(h, L, &tip_l) && at(-h, L, &tip_r) && at(0, -0.08, &back)) {
    const cv::Scalar green(60, 200, 60);
    cv::line(img, palm_l, palm_r, green, 3, cv::LINE_AA);
    cv::line(img, palm_l, tip_l, green, 3, cv::LINE_AA);
    cv::line(img, palm_r, tip_r, green, 3, cv::LINE_AA);
    cv::line(img, back, (palm_l + palm_r) / 2, green, 2, cv::LINE_AA);
  }
  if (with_caption) text(img, s.caption, {10, 24}, 0.6, cv::Scalar(255, 255, 255), 2);
  return img;
}

}  // namespace

void write_strip(const std::vector<Snapshot>& panels, const double centre[3], const std::string& path) {
  if (panels.empty()) throw Failure("no panels for " + path);
  const int w = 360, h = 300;
  std::vector<cv::Mat> cut;
  for (const Snapshot& s : panels) {
    cv::Mat img = frame(s, false);
    cv::Point c(int(s.width) / 2, int(s.height) / 2);
    project(s, centre, &c);
    const int x = std::clamp(c.x - w / 2, 0, std::max(0, img.cols - w)), y = std::clamp(c.y - h / 2, 0, std::max(0, img.rows - h));
    cv::Mat part = img(cv::Rect(x, y, std::min(w, img.cols), std::min(h, img.rows))).clone();
    cv::rectangle(part, cv::Rect(0, 0, part.cols, 30), cv::Scalar(40, 40, 40), cv::FILLED);
    text(part, s.caption, {6, 20}, 0.45, cv::Scalar(255, 255, 255), 1);
    cut.push_back(part);
  }
  cv::Mat strip;
  cv::hconcat(cut, strip);
  if (!cv::imwrite(path, strip)) throw Failure("cannot write " + path);
}

std::vector<std::string> write_figures(const DemoResults& r, const std::vector<Snapshot>& snapshots,
                                       const std::string& folder) {
  std::vector<std::string> written;
  const std::vector<std::string>& classes = r.leave_one_out.classes;
  save(confusion(r.leave_one_out.confusion, classes, classes, "leave-one-out classification"),
       folder + "/confusion_loo.png", written);
  std::vector<std::string> with_none = classes;
  with_none.push_back("none");
  save(confusion(r.random_placements.confusion, classes, with_none, "random placements"),
       folder + "/confusion_placements.png", written);
  save(histogram(r.rotation.errors_deg, r.rotation.step_deg, "rotation error, leave-one-out"),
       folder + "/rotation_errors.png", written);
  save(timing(r.timing_ms), folder + "/timing.png", written);
  for (size_t k = 0; k < snapshots.size(); ++k) save(frame(snapshots[k]), folder + "/frame_" + std::to_string(k) + ".png", written);
  return written;
}

}  // namespace cli
