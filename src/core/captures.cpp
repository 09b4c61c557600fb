#include "core/captures.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "common/strict_json.h"
#include "core/error.h"
#include "core/file_io.h"

namespace grasp {

namespace {

namespace fs = std::filesystem;

// A label file is a few lines; anything larger is not one.
constexpr uint64_t kMaxLabelBytes = 1 << 20;

LabelledCapture read_label(const std::string& name, const std::string& capture, const std::string& label_file) {
  std::error_code ec;
  // A FIFO or a device would block or never end: only a regular file is read.
  if (!fs::is_regular_file(label_file, ec)) fail(Status::kInvalidArgument, label_file + ": not a regular file");
  nlohmann::json j;
  try {
    j = json::parse_strict(read_file(label_file, kMaxLabelBytes));
  } catch (const nlohmann::json::exception& e) {
    fail(Status::kInvalidArgument, label_file + ": not JSON: " + e.what());
  } catch (const json::DuplicateKey& e) {
    fail(Status::kInvalidArgument, label_file + ": " + e.what());
  } catch (const Error& e) {
    fail(e.status() == Status::kCorrupt ? Status::kInvalidArgument : e.status(), e.what());
  }
  if (!j.is_object()) fail(Status::kInvalidArgument, label_file + ": must hold a JSON object");
  for (auto it = j.begin(); it != j.end(); ++it)
    if (it.key() != "class" && it.key() != "grasp_point" && it.key() != "note")
      fail(Status::kInvalidArgument,
           label_file + ": unknown key \"" + it.key() + "\" (there are: class, grasp_point, note)");
  if (!j.contains("class") || !j["class"].is_string() || j["class"].get<std::string>().empty())
    fail(Status::kInvalidArgument, label_file + ": needs \"class\", the object's class name");
  LabelledCapture c;
  c.name = name;
  c.path = capture;
  c.label = j["class"].get<std::string>();
  if (j.contains("grasp_point")) {
    const auto& p = j["grasp_point"];
    bool ok = p.is_array() && p.size() == 3;
    for (size_t k = 0; ok && k < 3; ++k) {
      ok = p[k].is_number() && std::isfinite(p[k].get<double>());
      if (ok) c.point[int(k)] = p[k].get<double>();
    }
    if (!ok)
      fail(Status::kInvalidArgument,
           label_file + ": \"grasp_point\" must hold 3 finite numbers (metres, the capture's coordinates)");
    c.has_point = true;
  }
  return c;
}

}  // namespace

std::vector<LabelledCapture> labelled_captures(const std::string& dir, std::vector<std::string>* unlabelled) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) fail(Status::kInvalidArgument, dir + ": not a folder");
  std::vector<fs::path> entries;
  for (const auto& e : fs::directory_iterator(dir, ec)) entries.push_back(e.path());
  if (ec) fail(Status::kIo, "cannot list " + dir + ": " + ec.message());
  std::sort(entries.begin(), entries.end());
  std::vector<LabelledCapture> out;
  for (const auto& e : entries) {
    const std::string name = e.filename().string();
    // An entry that cannot be examined (a symlink loop, no permission) is that entry's
    // problem, listed with the unlabelled ones; the others are still read.
    (void)fs::status(e, ec);
    if (ec && ec != std::errc::no_such_file_or_directory) {
      if (unlabelled) unlabelled->push_back(name + " cannot be read: " + ec.message());
      continue;
    }
    // A label that cannot be examined (a symlink loop) is named too, not taken for a missing one.
    const auto unreadable = [&](const fs::path& label) {
      if (!ec || ec == std::errc::no_such_file_or_directory) return false;
      if (unlabelled) unlabelled->push_back(name + ": " + label.filename().string() + " cannot be read: " + ec.message());
      return true;
    };
    if (fs::is_directory(e, ec)) {
      if (fs::exists(e / "label.json", ec)) out.push_back(read_label(name, e.string(), (e / "label.json").string()));
      else if (unreadable(e / "label.json")) continue;
      else if (unlabelled && fs::exists(e / "depth.png", ec)) unlabelled->push_back(name + " has no label.json");
    } else if (e.extension() == ".pcd") {
      const fs::path label = e.parent_path() / (e.stem().string() + ".label.json");
      if (fs::exists(label, ec)) out.push_back(read_label(name, e.string(), label.string()));
      else if (unreadable(label)) continue;
      else if (unlabelled) unlabelled->push_back(name + " has no " + label.filename().string());
    }
  }
  if (out.empty())
    fail(Status::kInvalidArgument, dir + " holds no labelled capture (a folder with label.json, or FILE.pcd beside "
                                         "FILE.label.json: docs/captures-format.md)");
  return out;
}

}  // namespace grasp
