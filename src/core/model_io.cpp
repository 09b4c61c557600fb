// Model file format, version 6 (all integers and floats little-endian):
//
//   "GRASPMDL"            8 bytes magic
//   u32 format_version    6 (5: the same without the concavity cut's two options at the end of
//                            META's preprocessing options and the size weight after the view
//                            match tolerance — read with the cut off and the paper's feature,
//                            as trained;
//                            4: also without the probability sigmoids at the end of SVM —
//                            read without class probabilities; 3: also without the training camera at the end of META —
//                            read as unknown; 2: also without the smallest object's height and
//                            pixels in META's preprocessing options — read with their defaults; 1: before
//                            the canonical view of core/view.h — its features are not
//                            comparable with today's, so it is refused: retrain)
//   u32 section_count     4
//   section × count:      u32 tag, u32 crc32 of payload, u64 payload length, payload
//   nothing after the last section
//
// Sections, in this order: 1 META (seed, options, class names, training camera), 2 SVM (kernel parameters,
// support vectors, pair coefficients; u32 has_probability, then per pair the sigmoid's a and b
// when 1), 3 VIEWS (per-class view signatures, α and camera bearing), 4 DEMOS
// (approach records). Every count is bounded and every value checked on load.
#include <cmath>
#include <cstring>
#include <string>

#include "core/file_io.h"
#include "core/error.h"
#include "core/model.h"

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "model files assume a little-endian host");

namespace grasp {

namespace {

constexpr char kMagic[8] = {'G', 'R', 'A', 'S', 'P', 'M', 'D', 'L'};
constexpr uint32_t kFormatVersion = 6;
enum Tag : uint32_t { kMeta = 1, kSvm = 2, kViews = 3, kDemos = 4 };

// CRC-32 (IEEE, reflected), slicing by 8 on little-endian hosts: eight table lookups per 8
// bytes instead of one per byte (profile of grasp_model_load: the bytewise loop was a large
// share of loading a 14.6 MB paper-size model). Same value as the bytewise definition.
uint32_t crc32(const char* data, size_t n) {
  static uint32_t t[8][256];
  static const bool init = [] {
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[0][i] = c;
    }
    for (int k = 1; k < 8; ++k)
      for (uint32_t i = 0; i < 256; ++i) t[k][i] = (t[k - 1][i] >> 8) ^ t[0][t[k - 1][i] & 0xFF];
    return true;
  }();
  (void)init;
  uint32_t c = 0xFFFFFFFFu;
  size_t i = 0;
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
  for (; i + 8 <= n; i += 8) {
    uint32_t lo, hi;
    std::memcpy(&lo, data + i, 4);
    std::memcpy(&hi, data + i + 4, 4);
    lo ^= c;
    c = t[7][lo & 0xFF] ^ t[6][(lo >> 8) & 0xFF] ^ t[5][(lo >> 16) & 0xFF] ^ t[4][lo >> 24] ^
        t[3][hi & 0xFF] ^ t[2][(hi >> 8) & 0xFF] ^ t[1][(hi >> 16) & 0xFF] ^ t[0][hi >> 24];
  }
#endif
  for (; i < n; ++i) c = t[0][(c ^ uint8_t(data[i])) & 0xFF] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

class Writer {
 public:
  template <class T>
  void put(T v) {
    static_assert(std::is_trivially_copyable<T>::value);
    buf_.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void put_bytes(const void* p, size_t n) { buf_.append(static_cast<const char*>(p), n); }
  void put_string(const std::string& s) {
    put<uint32_t>(uint32_t(s.size()));
    buf_ += s;
  }
  std::string& str() { return buf_; }

 private:
  std::string buf_;
};

class Reader {
 public:
  Reader(const char* p, size_t n, const char* what) : p_(p), n_(n), what_(what) {}
  template <class T>
  T get() {
    T v;
    need(sizeof v);
    std::memcpy(&v, p_ + off_, sizeof v);
    off_ += sizeof v;
    return v;
  }
  void get_bytes(void* out, size_t n) {
    need(n);
    std::memcpy(out, p_ + off_, n);
    off_ += n;
  }
  std::string get_string(size_t max_len) {
    const uint32_t len = get<uint32_t>();
    check(len <= max_len, "string longer than allowed");
    need(len);
    std::string s(p_ + off_, len);
    off_ += len;
    return s;
  }
  double get_finite() {
    const double v = get<double>();
    check(std::isfinite(v), "non-finite value");
    return v;
  }
  uint32_t get_count(uint64_t max, size_t bytes_each) {
    const uint32_t c = get<uint32_t>();
    check(c <= max, "count out of range");
    check(uint64_t(c) * bytes_each <= n_ - off_, "count larger than the section");
    return c;
  }
  void check(bool ok, const char* why) const {
    if (!ok) fail(Status::kCorrupt, std::string("model file section ") + what_ + ": " + why);
  }
  void finish() const { check(off_ == n_, "unexpected trailing bytes"); }

 private:
  void need(size_t n) const { check(n <= n_ - off_, "truncated"); }
  const char* p_;
  size_t n_, off_ = 0;
  const char* what_;
};

// One option in a model file: doubles as 8 bytes (finite), counts as 4, switches as 1.
void put_field(Writer& w, double v) { w.put(v); }
void put_field(Writer& w, uint32_t v) { w.put(v); }
void put_field(Writer& w, bool v) { w.put<uint8_t>(v); }
void get_field(Reader& r, double& v) { v = r.get_finite(); }
void get_field(Reader& r, uint32_t& v) { v = r.get<uint32_t>(); }
void get_field(Reader& r, bool& v) { v = r.get<uint8_t>() != 0; }

void put_preprocess(Writer& w, const PreprocessOptions& o) {
#define GRASP_PUT_FIELD(field, since) put_field(w, o.field);
  GRASP_PREPROCESS_OPTION_FIELDS(GRASP_PUT_FIELD)
#undef GRASP_PUT_FIELD
}

// The options a file of `format_version` holds; the later ones keep their defaults.
PreprocessOptions get_preprocess(Reader& r, uint32_t format_version) {
  PreprocessOptions o;
#define GRASP_GET_FIELD(field, since) \
  if (format_version >= since) get_field(r, o.field);
  GRASP_PREPROCESS_OPTION_FIELDS(GRASP_GET_FIELD)
#undef GRASP_GET_FIELD
  return o;
}

// The training camera (format 4): u32 source, then for a known one u32 width, height and
// f64 fx, fy, cx, cy, skew, reprojection_rms, height_above_table, pitch, roll,
// object_distance, min_depth, max_depth, camera_in_object (12: its top three rows).
void put_camera(Writer& w, const CameraGeometry& g) {
  w.put<uint32_t>(static_cast<uint32_t>(g.source));
  if (g.source == CameraSource::kNone) return;
  w.put(g.width);
  w.put(g.height);
  for (double x : {g.fx, g.fy, g.cx, g.cy, g.skew, g.reprojection_rms, g.height_above_table, g.pitch, g.roll,
                   g.object_distance, g.min_depth, g.max_depth})
    w.put(x);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) w.put(g.camera_in_object.matrix()(r, c));
}

CameraGeometry get_camera(Reader& r) {
  CameraGeometry g;
  const uint32_t source = r.get<uint32_t>();
  r.check(source <= 2, "unknown camera source");
  g.source = static_cast<CameraSource>(source);
  if (g.source == CameraSource::kNone) return g;
  g.width = r.get<uint32_t>();
  g.height = r.get<uint32_t>();
  for (double* x : {&g.fx, &g.fy, &g.cx, &g.cy, &g.skew, &g.reprojection_rms, &g.height_above_table, &g.pitch,
                    &g.roll, &g.object_distance, &g.min_depth, &g.max_depth})
    *x = r.get_finite();
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  for (int row = 0; row < 3; ++row)
    for (int c = 0; c < 4; ++c) m(row, c) = r.get_finite();
  g.camera_in_object.matrix() = m;
  validate_recorded(g);
  return g;
}

void put_section(Writer& file, Tag tag, const std::string& payload) {
  file.put<uint32_t>(tag);
  file.put<uint32_t>(crc32(payload.data(), payload.size()));
  file.put<uint64_t>(payload.size());
  file.put_bytes(payload.data(), payload.size());
}

}  // namespace

std::string serialize_model(const Model& m) {
  Writer meta;
  meta.put<uint64_t>(m.seed);
  put_preprocess(meta, m.options.preprocess);
  meta.put(m.options.grid_size);
  meta.put(m.options.rotation.candidates);
  meta.put<uint8_t>(m.options.rotation.normalize_moments);
  meta.put<uint32_t>(static_cast<uint32_t>(m.options.rotation.method));
  meta.put(m.options.view_match_tolerance);
  meta.put(m.options.size_weight);
  meta.put<uint32_t>(m.class_count());
  for (const std::string& name : m.class_names) meta.put_string(name);
  meta.put(m.report.svm.cv_accuracy);
  meta.put(m.report.svm.candidates_tried);
  put_camera(meta, m.training_camera);

  Writer svm;
  const SvmClassifier::State& s = m.classifier.state();
  svm.put(s.params.degree);
  svm.put(s.params.c);
  svm.put(s.params.coef0);
  svm.put(s.params.gamma);
  svm.put(s.classes);
  svm.put<uint32_t>(uint32_t(s.support.rows()));
  svm.put<uint32_t>(uint32_t(s.support.cols()));
  svm.put_bytes(s.support.data(), sizeof(float) * size_t(s.support.size()));
  for (double r : s.rho) svm.put(r);
  for (Eigen::Index p = 0; p < s.coef.rows(); ++p)
    for (Eigen::Index j = 0; j < s.coef.cols(); ++j) svm.put(s.coef(p, j));
  svm.put<uint32_t>(s.prob_a.empty() ? 0u : 1u);
  for (size_t p = 0; p < s.prob_a.size(); ++p) {
    svm.put(s.prob_a[p]);
    svm.put(s.prob_b[p]);
  }

  Writer views;
  for (uint32_t b : m.class_view_begin) views.put(b);
  for (size_t i = 0; i < m.view_shapes.size(); ++i) {
    views.put_bytes(m.view_shapes[i].normal.data(), sizeof(float) * 3);
    views.put_bytes(m.view_shapes[i].moments, sizeof(float) * 4);
    views.put(m.view_alphas[i]);
    views.put(m.view_bearings[i]);
    views.put(m.view_dataset_index[i]);
  }
  views.put_bytes(m.view_features.data(), sizeof(float) * size_t(m.view_features.size()));

  Writer demos;
  const auto& recs = m.approach.records();
  demos.put<uint32_t>(uint32_t(recs.size()));
  for (const ApproachRecord& r : recs) {
    demos.put(r.class_id);
    demos.put(r.alpha);
    demos.put_bytes(r.relative_position.data(), sizeof(double) * 3);
    demos.put_bytes(r.rotation.data(), sizeof(double) * 9);
    demos.put(r.demonstration);
  }

  Writer file;
  file.put_bytes(kMagic, sizeof kMagic);
  file.put<uint32_t>(kFormatVersion);
  file.put<uint32_t>(4);
  put_section(file, kMeta, meta.str());
  put_section(file, kSvm, svm.str());
  put_section(file, kViews, views.str());
  put_section(file, kDemos, demos.str());
  return std::move(file.str());
}

std::shared_ptr<const Model> deserialize_model(const std::string& bytes) {
  Reader head(bytes.data(), bytes.size(), "header");
  char magic[8];
  head.get_bytes(magic, 8);
  if (std::memcmp(magic, kMagic, 8) != 0) fail(Status::kCorrupt, "not a grasp model file (bad magic)");
  const uint32_t version = head.get<uint32_t>();
  if (version > kFormatVersion)
    fail(Status::kVersion, "model file format " + std::to_string(version) +
                               " is newer than this library's " + std::to_string(kFormatVersion));
  if (version == 1)
    fail(Status::kVersion, "model file format 1 was written by an older grasp whose layer-1 features "
                           "are not comparable with this library's (canonical views); train the model again");
  head.check(version >= 2 && version <= kFormatVersion, "unknown format version");
  head.check(head.get<uint32_t>() == 4, "unexpected section count");

  // Sections, in order, each checked against its CRC before it is parsed.
  const char* names[4] = {"META", "SVM", "VIEWS", "DEMOS"};
  std::string payload[4];
  size_t off = 16;
  for (uint32_t i = 0; i < 4; ++i) {
    Reader sh(bytes.data() + off, bytes.size() - off, names[i]);
    sh.check(sh.get<uint32_t>() == i + 1, "section out of order");
    const uint32_t crc = sh.get<uint32_t>();
    const uint64_t len = sh.get<uint64_t>();
    sh.check(len <= bytes.size() - off - 16, "truncated");
    payload[i].assign(bytes.data() + off + 16, size_t(len));
    if (crc32(payload[i].data(), payload[i].size()) != crc)
      fail(Status::kCorrupt, std::string("model file section ") + names[i] + ": checksum mismatch");
    off += 16 + size_t(len);
  }
  if (off != bytes.size()) fail(Status::kCorrupt, "model file has trailing bytes after the last section");

  auto m = std::make_shared<Model>();
  try {
    Reader r(payload[0].data(), payload[0].size(), "META");
    m->seed = r.get<uint64_t>();
    m->options.preprocess = get_preprocess(r, version);
    m->options.grid_size = r.get<uint32_t>();
    m->options.rotation.candidates = r.get<uint32_t>();
    m->options.rotation.normalize_moments = r.get<uint8_t>() != 0;
    m->options.rotation.method = static_cast<RotationMethod>(r.get<uint32_t>());
    m->options.view_match_tolerance = r.get_finite();
    if (version >= 6) m->options.size_weight = r.get_finite();
    m->options.svm.select = false;
    m->options.validate();
    const uint32_t classes = r.get_count(kMaxClasses, 4);
    r.check(classes >= 1, "no classes");
    for (uint32_t c = 0; c < classes; ++c) {
      m->class_names.push_back(r.get_string(kMaxNameLength));
      validate_class_name(m->class_names.back());  // kInvalidArgument: refused as kCorrupt below
    }
    m->report.svm.cv_accuracy = r.get<double>();
    m->report.svm.candidates_tried = r.get<uint32_t>();
    if (version >= 4) m->training_camera = get_camera(r);
    r.finish();
  } catch (const Error& e) {
    if (e.status() == Status::kInvalidArgument) fail(Status::kCorrupt, std::string("model file META: ") + e.what());
    throw;
  }
  const uint32_t classes = m->class_count();

  {
    Reader r(payload[1].data(), payload[1].size(), "SVM");
    SvmClassifier::State s;
    s.params.degree = r.get<uint32_t>();
    s.params.c = r.get_finite();
    s.params.coef0 = r.get_finite();
    s.params.gamma = r.get_finite();
    s.classes = r.get<uint32_t>();
    r.check(s.classes == classes, "class count differs from META");
    const uint32_t rows = r.get_count(kMaxViews, 1), cols = r.get<uint32_t>();
    r.check(cols == m->options.feature_length(), "feature length differs from the grid size");
    r.check(uint64_t(rows) * cols * 4 <= payload[1].size(), "support vectors larger than the section");
    s.support.resize(rows, cols);
    r.get_bytes(s.support.data(), sizeof(float) * size_t(rows) * cols);
    const size_t pairs = size_t(classes) * (classes - 1) / 2;
    r.check(pairs * (8 + uint64_t(rows) * 8) <= payload[1].size(), "pair tables larger than the section");
    s.rho.resize(pairs);
    for (double& x : s.rho) x = r.get_finite();
    s.coef.resize(Eigen::Index(pairs), rows);
    for (size_t p = 0; p < pairs; ++p)
      for (uint32_t j = 0; j < rows; ++j) s.coef(Eigen::Index(p), j) = r.get_finite();
    if (version >= 5) {
      const uint32_t has = r.get<uint32_t>();
      r.check(has <= 1, "probability flag is not 0 or 1");
      if (has) {
        r.check(pairs * 16 <= payload[1].size(), "probability tables larger than the section");
        for (size_t p = 0; p < pairs; ++p) {
          s.prob_a.push_back(r.get_finite());
          s.prob_b.push_back(r.get_finite());
        }
      }
    }
    r.finish();
    m->classifier = SvmClassifier::from_state(std::move(s));
  }

  {
    Reader r(payload[2].data(), payload[2].size(), "VIEWS");
    m->class_view_begin.resize(classes + 1);
    for (uint32_t& b : m->class_view_begin) b = r.get<uint32_t>();
    r.check(m->class_view_begin[0] == 0, "view table does not start at 0");
    for (uint32_t c = 0; c < classes; ++c)
      r.check(m->class_view_begin[c + 1] > m->class_view_begin[c], "a class has no views");
    const uint32_t n = m->class_view_begin[classes];
    r.check(n <= kMaxViews && uint64_t(n) * 48 <= payload[2].size(), "view count larger than the section");
    m->view_shapes.resize(n);
    m->view_alphas.resize(n);
    m->view_bearings.resize(n);
    m->view_dataset_index.resize(n);
    for (uint32_t i = 0; i < n; ++i) {
      r.get_bytes(m->view_shapes[i].normal.data(), sizeof(float) * 3);
      r.get_bytes(m->view_shapes[i].moments, sizeof(float) * 4);
      r.check(m->view_shapes[i].normal.allFinite() &&
                  std::abs(m->view_shapes[i].normal.norm() - 1) < 1e-3,
              "view normal is not a unit vector");
      for (float x : m->view_shapes[i].moments) r.check(std::isfinite(x), "non-finite moment");
      m->view_alphas[i] = r.get_finite();
      r.check(m->view_alphas[i] >= 0 && m->view_alphas[i] < 2 * M_PI, "view α outside [0, 2π)");
      m->view_bearings[i] = r.get_finite();
      r.check(std::abs(m->view_bearings[i]) <= M_PI + 1e-9, "view bearing outside [−π, π]");
      m->view_dataset_index[i] = r.get<uint32_t>();
    }
    const size_t dim = m->options.feature_length();
    r.check(uint64_t(n) * dim * 4 <= payload[2].size(), "view features larger than the section");
    m->view_features.resize(n, Eigen::Index(dim));
    r.get_bytes(m->view_features.data(), sizeof(float) * size_t(n) * dim);
    r.check(m->view_features.allFinite(), "non-finite view feature");
    r.finish();
    m->index_views();
  }

  {
    Reader r(payload[3].data(), payload[3].size(), "DEMOS");
    const uint32_t n = r.get_count(kMaxDemonstrations, 4 + 8 + 24 + 72 + 4);
    std::vector<ApproachRecord> recs(n);
    for (ApproachRecord& rec : recs) {
      rec.class_id = r.get<uint32_t>();
      r.check(rec.class_id < classes, "demonstration class out of range");
      rec.alpha = r.get_finite();
      r.get_bytes(rec.relative_position.data(), sizeof(double) * 3);
      r.get_bytes(rec.rotation.data(), sizeof(double) * 9);
      r.check(rec.relative_position.allFinite() && rec.rotation.allFinite(), "non-finite demonstration");
      // Both ends within GRASP_MAX_DEMO_DISTANCE of the origin: at most twice that apart.
      r.check(rec.relative_position.norm() <= 2 * kMaxDemoDistance, "a demonstration farther than GRASP_MAX_DEMO_DISTANCE");
      r.check((rec.rotation.transpose() * rec.rotation - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-6 &&
                  rec.rotation.determinant() > 0,
              "demonstration rotation is not a rotation");
      rec.demonstration = r.get<uint32_t>();
    }
    r.finish();
    m->approach = ApproachTable(std::move(recs), classes);
    for (uint32_t c = 0; c < classes; ++c)
      if (!m->approach.has_class(c)) fail(Status::kCorrupt, "model file DEMOS: a class has no demonstrations");
  }
  m->report.classes = classes;
  m->report.views = uint32_t(m->view_shapes.size());
  m->report.demonstrations = uint32_t(m->approach.records().size());
  return m;
}

uint64_t model_bytes_bound(uint64_t classes, uint64_t views, uint64_t demonstrations, uint32_t grid_size) {
  // The size block's values counted whether or not the model has them: still a bound.
  const uint64_t dim = feature_length(grid_size) + kSizeFeatures, pairs = classes * (classes > 0 ? classes - 1 : 0) / 2;
  // META: seed, options and counts under 200 bytes, the training camera 204.
  const uint64_t header = 16 + 4 * 16, meta = 512 + classes * (4 + kMaxNameLength);
  const uint64_t svm = 64 + views * dim * 4 + pairs * (8 + views * 8);  // every view a support vector
  const uint64_t view_table = (classes + 1) * 4 + views * (40 + dim * 4);
  const uint64_t demos = 4 + demonstrations * (4 + 8 + 24 + 72 + 4);
  return header + meta + svm + view_table + demos;
}

void save_model(const Model& model, const std::string& path) {
  require(!path.empty(), "model path is empty");
  const std::string bytes = serialize_model(model);
  if (bytes.size() > kMaxModelBytes)
    fail(Status::kInvalidArgument, "the model is " + std::to_string(bytes.size()) + " bytes, more than the " +
                                       std::to_string(kMaxModelBytes) + " a model file may hold");
  remove_stale_temporaries(parent_folder(path));
  write_file_atomically(path, bytes);
}

std::shared_ptr<const Model> load_model(const std::string& path) {
  require(!path.empty(), "model path is empty");
  const std::string bytes = read_file(path, kMaxModelBytes);
  try {
    return deserialize_model(bytes);
  } catch (const Error& e) {
    fail(e.status(), path + ": " + e.what());
  }
}

}  // namespace grasp
