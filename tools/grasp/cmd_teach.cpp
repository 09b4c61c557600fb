// grasp teach: a person teaches grasp in a browser, without a robot. The command serves a page
// on 127.0.0.1 (web/teach: three.js, from npm, served from here: nothing from another host)
// showing the view's points and the hand (the grasp_sim_hand preset's geometry), which the
// person places with the mouse (a move/rotate gizmo) and the keyboard; the library's fit check
// (grasp_fit_check) judges every placement live; record / undo / capture view / next view /
// save go to a teaching session on the dataset folder (grasp_teach_*: every step on disk when
// it returns, the folder locked while the command runs).
//
// The page's state lives here, not in the page: several tabs, or a reload, show the same
// session. Requests are served one at a time (one mutex), on the server's threads.
#include <signal.h>
#include <sys/stat.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <httplib.h>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <vector>

#include "camera_rig.h"
#include "cli.h"

namespace cli {

namespace {

// Where the page's files are: --web-dir, else $GRASP_WEB_DIR, else the source tree's web/ (a
// build tree) or the installed share/grasp/web.
std::string web_dir(const Args& a) {
  if (a.has("--web-dir")) return a.get("--web-dir");
  if (const char* env = std::getenv("GRASP_WEB_DIR"); env && *env) return env;
  struct stat st;
  for (const char* dir : {GRASP_SOURCE_WEB_DIR, GRASP_INSTALLED_WEB_DIR})
    if (::stat((std::string(dir) + "/teach/index.html").c_str(), &st) == 0) return dir;
  return GRASP_INSTALLED_WEB_DIR;
}

// The files the page loads: URL path → file under the web folder, and its type.
struct Asset {
  const char* url;
  const char* file;
  const char* type;
};
constexpr Asset kAssets[] = {
    {"/", "teach/index.html", "text/html; charset=utf-8"},
    {"/teach.js", "teach/teach.js", "text/javascript"},
    {"/three/three.module.js", "node_modules/three/build/three.module.js", "text/javascript"},
    {"/three/three.core.js", "node_modules/three/build/three.core.js", "text/javascript"},
    {"/three/addons/controls/OrbitControls.js", "node_modules/three/examples/jsm/controls/OrbitControls.js",
     "text/javascript"},
    {"/three/addons/controls/TransformControls.js", "node_modules/three/examples/jsm/controls/TransformControls.js",
     "text/javascript"},
};

// A frame the page shows, owned (packed), in base coordinates.
struct OwnedFrame {
  uint32_t width = 0, height = 0;
  std::vector<float> xyz;
  std::vector<uint8_t> rgb;
  grasp_frame view() const {
    grasp_frame f = GRASP_FRAME_INIT;
    f.width = width;
    f.height = height;
    f.coords = GRASP_COORDS_BASE;
    f.xyz = xyz.data();
    f.rgb = rgb.empty() ? nullptr : rgb.data();
    return f;
  }
};

// A request the page got wrong: 400 with the message.
struct BadRequest : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Teaching {
 public:
  Teaching(Camera camera, Teach teach, const grasp_sim_hand& hand, const std::string& folder, uint64_t seed)
      : camera_(std::move(camera)), teach_(std::move(teach)), hand_(hand), folder_(folder), ctx_(make_context(seed)) {
    next_view();
  }

  // A new frame from the camera, in base coordinates: the view the page shows next. A capture
  // without extrinsics is put in the frame its table implies (z up, origin on the table below
  // the camera: grasp_preprocess's working frame), which then is the dataset's base frame.
  void next_view() {
    grasp_frame f = GRASP_FRAME_INIT;
    check(grasp_camera_capture(camera_.get(), &f), "capture");
    OwnedFrame o;
    o.width = f.width;
    o.height = f.height;
    o.xyz.resize(size_t(f.width) * f.height * 3);
    const size_t xs = f.xyz_stride ? f.xyz_stride : size_t(f.width) * 12;
    for (uint32_t v = 0; v < f.height; ++v)
      std::memcpy(&o.xyz[size_t(v) * f.width * 3], reinterpret_cast<const uint8_t*>(f.xyz) + v * xs, size_t(f.width) * 12);
    if (f.rgb) {
      o.rgb.resize(size_t(f.width) * f.height * 3);
      const size_t rs = f.rgb_stride ? f.rgb_stride : size_t(f.width) * 3;
      for (uint32_t v = 0; v < f.height; ++v) std::memcpy(&o.rgb[size_t(v) * f.width * 3], f.rgb + v * rs, size_t(f.width) * 3);
    }
    if (f.coords != GRASP_COORDS_BASE) {
      grasp_frame sensor = o.view();
      sensor.coords = f.coords;
      grasp_preprocess_result pre{};
      pre.struct_size = sizeof pre;
      check(grasp_preprocess(ctx_.get(), &sensor, nullptr, nullptr, &pre, nullptr),
            "finding the table (the capture has no extrinsics; its table gives the base frame)");
      const double* m = pre.working_from_frame;
      for (size_t i = 0; i < o.xyz.size(); i += 3) {
        const double p[3] = {o.xyz[i], o.xyz[i + 1], o.xyz[i + 2]};
        for (int r = 0; r < 3; ++r)
          o.xyz[i + size_t(r)] = float(m[4 * r] * p[0] + m[4 * r + 1] * p[1] + m[4 * r + 2] * p[2] + m[4 * r + 3]);
      }
      if (!in_table_frame_) std::fprintf(stderr, "grasp teach: the capture has no extrinsics: the base frame is its table's\n");
      in_table_frame_ = true;
    }
    frame_ = std::move(o);
    ++frame_revision_;
    captured_ = false;
    ++revision_;
  }

  nlohmann::json state() const {
    const grasp_dataset* ds = dataset();
    uint32_t views = 0, demos = 0, classes = 0;
    check(grasp_dataset_view_count(ds, &views), "views");
    check(grasp_dataset_demonstration_count(ds, &demos), "demonstrations");
    check(grasp_dataset_class_count(ds, &classes), "classes");
    nlohmann::json j;
    j["revision"] = revision_;
    j["frame_revision"] = frame_revision_;
    j["dataset"] = folder_;
    j["captured"] = captured_;
    j["table_frame"] = in_table_frame_;
    j["demonstrations"] = demos;
    j["views"] = nlohmann::json::array();
    std::string current_class;
    double current_alpha = 0;
    for (uint32_t i = 0; i < views; ++i) {
      uint32_t cls = 0, n = 0;
      double alpha = 0;
      const char* name = nullptr;
      check(grasp_dataset_get_view(ds, i, &cls, &alpha, nullptr), "view");
      check(grasp_dataset_class_name(ds, cls, &name), "class");
      check(grasp_teach_view_demonstrations(teach_.get(), i, &n), "view demonstrations");
      j["views"].push_back({{"class", name}, {"alpha_deg", alpha * 180 / M_PI}, {"demonstrations", n}});
      current_class = name;
      current_alpha = alpha;
    }
    j["current_view"] = int(views) - 1;
    // The current view's demonstrations (drawn as ghosts when the page shows that view).
    j["current_poses"] = nlohmann::json::array();
    for (uint32_t i = 0; i < demos && views > 0; ++i) {
      grasp_demonstration d = GRASP_DEMONSTRATION_INIT;
      check(grasp_dataset_get_demonstration(ds, i, &d), "demonstration");
      if (d.class_name != current_class || d.alpha != current_alpha) continue;
      j["current_poses"].push_back(std::vector<double>(d.pose, d.pose + 16));
    }
    j["hand"] = {{"max_aperture", hand_.max_aperture}, {"finger_length", hand_.finger_length},
                 {"finger_width", hand_.finger_width}, {"finger_thickness", hand_.finger_thickness},
                 {"palm_width", hand_.palm_width},     {"palm_depth", hand_.palm_depth},
                 {"friction", hand_.friction}};
    return j;
  }

  // The shown frame's measured points, every `stride`-th: x y z r g b as little-endian float32
  // (colour 0..1; grey without colour).
  std::string points() const {
    const size_t n = size_t(frame_.width) * frame_.height;
    const size_t stride = std::max<size_t>(1, n / kMaxPoints + (n % kMaxPoints ? 1 : 0));
    std::string out;
    for (size_t i = 0; i < n; i += stride) {
      const float* p = &frame_.xyz[3 * i];
      if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) continue;
      float rec[6] = {p[0], p[1], p[2], 0.7f, 0.7f, 0.7f};
      if (!frame_.rgb.empty())
        for (int c = 0; c < 3; ++c) rec[3 + c] = frame_.rgb[3 * i + size_t(c)] / 255.0f;
      out.append(reinterpret_cast<const char*>(rec), sizeof rec);
    }
    return out;
  }

  nlohmann::json fit(const double pose[16]) const {
    grasp_frame f = frame_.view();
    grasp_orient_options h = GRASP_ORIENT_OPTIONS_INIT;
    h.hand_aperture = hand_.max_aperture;
    h.hand_finger_length = hand_.finger_length;
    h.hand_finger_width = hand_.finger_width;
    h.hand_palm_width = hand_.palm_width;
    h.hand_friction = hand_.friction;
    grasp_fit_result r{};
    r.struct_size = sizeof r;
    const int rc = grasp_fit_check(ctx_.get(), &f, pose, &h, &r);
    if (rc == GRASP_E_NO_OBJECT) return {{"object", false}, {"message", "no object near the hand"}};
    if (rc == GRASP_E_INVALID_ARGUMENT) throw BadRequest(grasp_error_message());
    check(rc, "fit check");
    return {{"object", true},       {"fits", r.fits != 0},   {"touches", r.touches != 0}, {"facing", r.facing != 0},
            {"advance", r.advance}, {"width", r.width},      {"y_min", r.y_min},          {"y_max", r.y_max},
            {"between", r.points_between}, {"aperture", hand_.max_aperture}};
  }

  void capture(const std::string& cls, double alpha_deg) {
    if (captured_) throw BadRequest("this view is captured already: take the next view first");
    grasp_frame f = frame_.view();
    const int rc = grasp_teach_add_view(teach_.get(), cls.c_str(), alpha_deg * M_PI / 180, &f, nullptr);
    if (rc == GRASP_E_INVALID_ARGUMENT) throw BadRequest(grasp_error_message());
    check(rc, "capturing the view");
    captured_ = true;
    ++revision_;
  }

  void record(const double pose[16]) {
    if (!captured_) throw BadRequest("capture the view shown before recording demonstrations of it");
    const int rc = grasp_teach_add_demonstration(teach_.get(), pose, nullptr);
    if (rc == GRASP_E_INVALID_ARGUMENT) throw BadRequest(grasp_error_message());
    check(rc, "recording the demonstration");
    ++revision_;
  }

  std::string undo() {
    uint32_t undid = 0;
    check(grasp_teach_undo(teach_.get(), &undid), "undo");
    // Undoing the shown view's capture shows it uncaptured again.
    if (undid == GRASP_TEACH_UNDID_VIEW && captured_) captured_ = false;
    ++revision_;
    return undid == GRASP_TEACH_UNDID_DEMONSTRATION ? "demonstration" : undid == GRASP_TEACH_UNDID_VIEW ? "view" : "nothing";
  }

  // Reads the folder back and checks it holds what the session does.
  nlohmann::json save() const {
    const auto [views, demos] = dataset_counts(folder_);
    uint32_t v = 0, d = 0;
    check(grasp_dataset_view_count(dataset(), &v), "views");
    check(grasp_dataset_demonstration_count(dataset(), &d), "demonstrations");
    if (views != v || demos != d) throw Failure("the folder holds other counts than the session");
    return {{"saved", true}, {"views", views}, {"demonstrations", demos}, {"dataset", folder_}};
  }

 private:
  static constexpr size_t kMaxPoints = 200000;
  const grasp_dataset* dataset() const {
    const grasp_dataset* ds = nullptr;
    check(grasp_teach_dataset(teach_.get(), &ds), "dataset");
    return ds;
  }
  Camera camera_;
  Teach teach_;
  grasp_sim_hand hand_;
  std::string folder_;
  Ctx ctx_;
  OwnedFrame frame_;
  uint64_t revision_ = 0, frame_revision_ = 0;
  bool captured_ = false, in_table_frame_ = false;
};

// A pose of 16 finite numbers from a request body's "pose".
void pose_of(const nlohmann::json& body, double out[16]) {
  const auto it = body.find("pose");
  if (it == body.end() || !it->is_array() || it->size() != 16) throw BadRequest("\"pose\" must be 16 numbers (row-major 4x4)");
  for (size_t i = 0; i < 16; ++i) {
    if (!(*it)[i].is_number()) throw BadRequest("\"pose\" must be 16 numbers (row-major 4x4)");
    out[i] = (*it)[i].get<double>();
    if (!std::isfinite(out[i])) throw BadRequest("\"pose\" has a non-finite number");
  }
}

}  // namespace

int cmd_teach(int argc, char** argv) {
  std::vector<std::string> values = kCameraFlags;
  values.insert(values.end(), {"--dataset", "--port", "--hand", "--web-dir", "--seed"});
  const Args a(argc, argv, 2, {}, values);
  const std::string folder = a.require("--dataset");
  const long port = a.integer("--port", 0);
  if (port < 0 || port > 65535) throw UsageError("--port is 0 (a free one) to 65535");
  grasp_sim_hand hand = GRASP_SIM_HAND_INIT;
  check(grasp_sim_hand_preset(&hand, a.get("--hand", "barrett").c_str()), "--hand " + a.get("--hand", "barrett"));
  const std::string web = web_dir(a);
  for (const Asset& asset : kAssets) {
    std::ifstream probe(web + "/" + asset.file);
    if (!probe)
      throw Failure(web + "/" + asset.file + " is missing: the page's files (web/teach) and three.js (npm, " +
                    "web/package-lock.json; scripts/install-deps installs it) must be there (--web-dir)");
  }
  Camera camera = open_camera(a);
  Teaching teaching(std::move(camera), open_teaching(folder), hand, folder, uint64_t(a.integer("--seed", 1)));
  std::mutex lock;

  httplib::Server server;
  server.set_payload_max_length(1 << 16);
  auto json_reply = [](httplib::Response& res, const nlohmann::json& j, int status = 200) {
    res.status = status;
    res.set_content(j.dump(), "application/json");
  };
  // Only this machine's pages talk to the session: a request must name this server as its Host
  // (a page elsewhere reaching 127.0.0.1 through a DNS name it controls names that name), and a
  // POST must carry JSON (a page of another origin cannot send that without the browser first
  // asking this server, which grants nothing).
  int bound = 0;
  server.set_pre_routing_handler([&](const httplib::Request& req, httplib::Response& res) {
    const std::string host = req.get_header_value("Host"), here_port = ":" + std::to_string(bound);
    const bool here = host == "127.0.0.1" + here_port || host == "localhost" + here_port;
    const bool json = req.method != "POST" || req.get_header_value("Content-Type").rfind("application/json", 0) == 0;
    if (here && json) return httplib::Server::HandlerResponse::Unhandled;
    json_reply(res, {{"error", here ? "a POST must be application/json" : "this server answers 127.0.0.1" + here_port + " only"}},
               403);
    return httplib::Server::HandlerResponse::Handled;
  });
  // Every API request: the body parsed (POST), the handler under the lock, errors as JSON.
  auto api = [&](auto handler) {
    return [&, handler](const httplib::Request& req, httplib::Response& res) {
      try {
        nlohmann::json body = nlohmann::json::object();
        if (req.method == "POST" && !req.body.empty()) {
          body = nlohmann::json::parse(req.body, nullptr, false);
          if (body.is_discarded() || !body.is_object()) throw BadRequest("the body must be a JSON object");
        }
        const std::lock_guard<std::mutex> hold(lock);
        handler(body, res);
      } catch (const BadRequest& e) {
        json_reply(res, {{"error", e.what()}}, 400);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "grasp teach: %s\n", e.what());
        json_reply(res, {{"error", e.what()}}, 500);
      }
    };
  };
  for (const Asset& asset : kAssets) {
    const std::string path = web + "/" + asset.file, type = asset.type;
    server.Get(asset.url, [path, type](const httplib::Request&, httplib::Response& res) {
      res.set_content(read_text(path), type.c_str());
      res.set_header("Cache-Control", "no-cache");
    });
  }
  server.Get("/api/state", api([&](const nlohmann::json&, httplib::Response& res) { json_reply(res, teaching.state()); }));
  server.Get("/api/points", api([&](const nlohmann::json&, httplib::Response& res) {
    res.set_content(teaching.points(), "application/octet-stream");
  }));
  server.Post("/api/fit", api([&](const nlohmann::json& body, httplib::Response& res) {
    double pose[16];
    pose_of(body, pose);
    json_reply(res, teaching.fit(pose));
  }));
  server.Post("/api/capture", api([&](const nlohmann::json& body, httplib::Response& res) {
    const auto cls = body.find("class"), alpha = body.find("alpha_deg");
    if (cls == body.end() || !cls->is_string()) throw BadRequest("\"class\" must be the object's class name");
    if (alpha == body.end() || !alpha->is_number() || !std::isfinite(alpha->get<double>()))
      throw BadRequest("\"alpha_deg\" must be the object's rotation in degrees");
    teaching.capture(cls->get<std::string>(), alpha->get<double>());
    json_reply(res, teaching.state());
  }));
  server.Post("/api/record", api([&](const nlohmann::json& body, httplib::Response& res) {
    double pose[16];
    pose_of(body, pose);
    teaching.record(pose);
    json_reply(res, teaching.state());
  }));
  server.Post("/api/undo", api([&](const nlohmann::json&, httplib::Response& res) {
    nlohmann::json j = {{"undid", teaching.undo()}};
    j["state"] = teaching.state();
    json_reply(res, j);
  }));
  server.Post("/api/next", api([&](const nlohmann::json&, httplib::Response& res) {
    teaching.next_view();
    json_reply(res, teaching.state());
  }));
  server.Post("/api/save", api([&](const nlohmann::json&, httplib::Response& res) { json_reply(res, teaching.save()); }));

  // Loopback only: nothing listens on another interface.
  bound = port == 0 ? server.bind_to_any_port("127.0.0.1") : (server.bind_to_port("127.0.0.1", int(port)) ? int(port) : -1);
  if (bound <= 0) throw Failure("cannot listen on 127.0.0.1:" + std::to_string(port));
  // SIGINT / SIGTERM stop the server (everything is already on disk).
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);
  std::thread stopper([&] {
    int sig = 0;
    sigwait(&stop_signals, &sig);
    server.stop();
  });
  std::printf("grasp teach: http://127.0.0.1:%d/ (teaching into %s; Ctrl-C stops)\n", bound, folder.c_str());
  std::fflush(stdout);
  server.listen_after_bind();
  if (stopper.joinable()) {
    pthread_kill(stopper.native_handle(), SIGTERM);  // when listening ended otherwise
    stopper.join();
  }
  return kExitOk;
}

}  // namespace cli
