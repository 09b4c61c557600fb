#include "plugins/library.h"

#include <dlfcn.h>
#include <sys/stat.h>

#include <cstddef>
#include <cstdlib>
#include <cstring>

#include "common/driver_support.h"
#include "core/error.h"
#include "plugins/driver_call.h"

// Layouts of plugin.h (LP64): frozen, entries are only appended.
static_assert(offsetof(grasp_plugin_header, abi_major) == 4);
static_assert(offsetof(grasp_plugin_header, api_minor) == 8);
static_assert(offsetof(grasp_plugin_header, name) == 16);
static_assert(offsetof(grasp_plugin_header, version) == 24);
static_assert(sizeof(grasp_plugin_header) == 32);
static_assert(offsetof(grasp_camera_plugin_api, open) == 32);
static_assert(offsetof(grasp_camera_plugin_api, capture) == 64);
static_assert(sizeof(grasp_camera_plugin_api) == 72);
static_assert(offsetof(grasp_arm_plugin_api, open) == 32);
static_assert(offsetof(grasp_arm_plugin_api, set_teach) == 88);
static_assert(offsetof(grasp_arm_plugin_api, ik) == 96);
static_assert(offsetof(grasp_arm_plugin_api, teach_set_joints) == 104);
static_assert(offsetof(grasp_arm_plugin_api, joint_name) == 112);  // API minor 2
static_assert(sizeof(grasp_arm_plugin_api) == 120);
static_assert(offsetof(grasp_plugin_camera_info, fx) == 24);
static_assert(offsetof(grasp_plugin_camera_info, extrinsics) == 56);
static_assert(sizeof(grasp_plugin_camera_info) == 184);
static_assert(offsetof(grasp_plugin_frame, xyz) == 16);
static_assert(offsetof(grasp_plugin_frame, timestamp) == 48);
static_assert(sizeof(grasp_plugin_frame) == 64);
static_assert(offsetof(grasp_plugin_arm_info, lower) == 8);
static_assert(offsetof(grasp_plugin_arm_info, tool) == 392);
static_assert(sizeof(grasp_plugin_arm_info) == 520);

namespace grasp::plugins {
namespace {

// Size of each table's first version (API minor 1), the smallest struct_size accepted.
constexpr size_t kFirstCameraTableSize = offsetof(grasp_camera_plugin_api, capture) + sizeof(void*);
constexpr size_t kFirstArmTableSize = offsetof(grasp_arm_plugin_api, teach_set_joints) + sizeof(void*);

bool file_exists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

bool ends_with(const std::string& s, const char* suffix) {
  const size_t n = std::strlen(suffix);
  return s.size() >= n && s.compare(s.size() - n, n, suffix) == 0;
}

// Folder of the shared object holding this code (libgrasp.so.1), or "".
std::string own_folder() {
  Dl_info info;
  if (::dladdr(reinterpret_cast<void*>(&own_folder), &info) == 0 || info.dli_fname == nullptr)
    return {};
  std::string file = info.dli_fname;
  const size_t slash = file.rfind('/');
  return slash == std::string::npos ? std::string(".") : file.substr(0, slash);
}

void append_path_list(const char* list, std::vector<std::string>& out) {
  if (list == nullptr) return;
  std::string s = list;
  size_t begin = 0;
  while (begin <= s.size()) {
    size_t end = s.find(':', begin);
    if (end == std::string::npos) end = s.size();
    if (end > begin) out.push_back(s.substr(begin, end - begin));
    begin = end + 1;
  }
}

std::string checked_string(const char* s, const char* what, const std::string& who) {
  if (s == nullptr) fail(Status::kPlugin, who + ": table header " + what + " is NULL");
  const size_t n = ::strnlen(s, 256);
  if (n == 0) fail(Status::kPlugin, who + ": table header " + what + " is empty");
  if (n == 256) fail(Status::kPlugin, who + ": table header " + what + " is longer than 255 bytes");
  return std::string(s, n);
}

}  // namespace

const char* kind_name(Kind kind) { return kind == Kind::kCamera ? "camera" : "arm"; }

std::vector<std::string> search_folders() {
  std::vector<std::string> folders;
  append_path_list(std::getenv("GRASP_PLUGIN_PATH"), folders);
  const std::string own = own_folder();
  if (!own.empty()) folders.push_back(own + "/grasp/plugins");
#ifdef GRASP_PLUGIN_INSTALL_PATH
  folders.push_back(GRASP_PLUGIN_INSTALL_PATH);
#endif
#ifdef GRASP_PLUGIN_BUILD_PATH
  folders.push_back(GRASP_PLUGIN_BUILD_PATH);
#endif
  return folders;
}

std::vector<std::string> candidate_files(const std::string& path_or_name) {
  if (path_or_name.find('/') != std::string::npos) return {path_or_name};
  std::vector<std::string> files;
  for (const std::string& folder : search_folders()) {
    if (ends_with(path_or_name, ".so")) {
      files.push_back(folder + "/" + path_or_name);
    } else {
      files.push_back(folder + "/grasp_" + path_or_name + ".so");
      files.push_back(folder + "/libgrasp_" + path_or_name + ".so");
      files.push_back(folder + "/" + path_or_name + ".so");
    }
  }
  return files;
}

namespace {

// The driver file `path_or_name` names, as grasp.h's "Finding a driver" says; throws kPlugin
// naming what was searched.
std::string find_driver_file(const std::string& path_or_name, Kind kind);

}  // namespace

std::shared_ptr<Library> Library::load(const std::string& path_or_name, Kind kind) {
  return load_file(find_driver_file(path_or_name, kind), kind, GRASP_PLUGIN_ABI_VERSION, GRASP_PLUGIN_API_MINOR);
}

std::shared_ptr<Library> Library::load_isolated(const std::string& path_or_name, Kind kind,
                                                const IsolationOptions& options) {
  const std::string file = find_driver_file(path_or_name, kind);
  std::shared_ptr<Library> lib(new Library());
  lib->path_ = file;
  lib->kind_ = kind;
  lib->process_ = DriverProcess::start(file, kind, options);
  const isolation::Hello& h = lib->process_->hello();
  lib->name_ = h.name;
  lib->version_ = h.version;
  lib->remote_api_minor_ = h.api_minor;
  lib->remote_struct_size_ = h.struct_size;
  lib->remote_optional_ = h.optional_entries;
  return lib;
}

void* Library::open_handle(const std::string& config_json) {
  if (!process_) {
    const OpenFn open = kind_ == Kind::kCamera ? camera().open : arm().open;
    const LastErrorFn last_error = kind_ == Kind::kCamera ? camera().last_error : arm().last_error;
    return open_driver_handle(*this, open, last_error, config_json);
  }
  require(!opened_, "an isolated driver process serves one handle");
  process_->open(config_json, describe());
  opened_ = true;
  return process_.get();
}

namespace {

std::string find_driver_file(const std::string& path_or_name, Kind kind) {
  require(!path_or_name.empty(), "path_or_name is empty");
  const std::vector<std::string> files = candidate_files(path_or_name);
  for (const std::string& file : files)
    if (file_exists(file)) return file;
  if (path_or_name.find('/') != std::string::npos) {
    const std::string problem = driver::path_problem(path_or_name);
    fail(Status::kPlugin, "driver file '" + path_or_name + "' " + (problem.empty() ? "is a folder" : problem));
  }
  std::string folders;
  for (const std::string& f : search_folders()) folders += (folders.empty() ? "" : ", ") + f;
  fail(Status::kPlugin, "no " + std::string(kind_name(kind)) + " driver named '" + path_or_name +
                            "' found; searched " + (folders.empty() ? "no folders" : folders) +
                            " (set GRASP_PLUGIN_PATH or pass a path)");
}

}  // namespace

std::shared_ptr<Library> Library::load_file(const std::string& path, Kind kind,
                                            uint32_t host_abi_major, uint32_t host_api_minor) {
  if (!file_exists(path)) {
    const std::string problem = driver::path_problem(path);
    fail(Status::kPlugin, "driver file '" + path + "' " + (problem.empty() ? "is a folder" : problem));
  }
  std::shared_ptr<Library> lib(new Library());
  lib->path_ = path;
  lib->kind_ = kind;
  // RTLD_NODELETE: drivers built on large libraries (PCL, OpenCV) do not always survive being
  // unloaded; keeping the code mapped costs nothing and makes close safe.
  ::dlerror();
  lib->handle_ = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
  if (lib->handle_ == nullptr) {
    const char* why = ::dlerror();
    fail(Status::kPlugin, "cannot load driver '" + path + "': " + (why ? why : "dlopen failed"));
  }
  const char* symbol = kind == Kind::kCamera ? GRASP_CAMERA_PLUGIN_ENTRY : GRASP_ARM_PLUGIN_ENTRY;
  ::dlerror();
  void* entry = ::dlsym(lib->handle_, symbol);
  if (entry == nullptr)
    fail(Status::kPlugin, "'" + path + "' is not a grasp " + kind_name(kind) +
                              " driver: it does not export " + symbol);
  const std::string who = "driver '" + path + "'";
  const void* table = nullptr;
  if (kind == Kind::kCamera)
    table = reinterpret_cast<grasp_camera_plugin_entry_fn>(entry)(host_abi_major, host_api_minor);
  else
    table = reinterpret_cast<grasp_arm_plugin_entry_fn>(entry)(host_abi_major, host_api_minor);
  const std::string host = "host plugin ABI " + std::to_string(host_abi_major) + ", API minor " +
                           std::to_string(host_api_minor);
  if (table == nullptr)
    fail(Status::kVersion, who + ": " + symbol + " returned no table for " + host +
                               " (the driver does not support this version of grasp)");
  const auto* header = static_cast<const grasp_plugin_header*>(table);
  if (header->abi_major != host_abi_major)
    fail(Status::kVersion, who + ": its table has plugin ABI major " +
                               std::to_string(header->abi_major) + " but the " + host +
                               " needs major " + std::to_string(host_abi_major) +
                               " (rebuild the driver against this grasp/plugin.h)");
  const size_t first = kind == Kind::kCamera ? kFirstCameraTableSize : kFirstArmTableSize;
  if (header->struct_size < first)
    fail(Status::kPlugin, who + ": its table's struct_size " + std::to_string(header->struct_size) +
                              " is smaller than the first version's " + std::to_string(first) +
                              " (a truncated or uninitialised table)");
  if (header->api_minor < 1)
    fail(Status::kPlugin, who + ": its table has API minor 0; the first API minor is 1");
  lib->name_ = checked_string(header->name, "name", who);
  lib->version_ = checked_string(header->version, "version", who);
  lib->header_ = header;

  auto require_entry = [&](const void* fn, const char* entry_name) {
    if (fn == nullptr)
      fail(Status::kPlugin, who + " (" + lib->name_ + "): mandatory entry '" + entry_name +
                                "' is NULL");
  };
  if (kind == Kind::kCamera) {
    const auto& t = lib->camera();
    require_entry(reinterpret_cast<const void*>(t.open), "open");
    require_entry(reinterpret_cast<const void*>(t.close), "close");
    require_entry(reinterpret_cast<const void*>(t.last_error), "last_error");
    require_entry(reinterpret_cast<const void*>(t.describe), "describe");
    require_entry(reinterpret_cast<const void*>(t.capture), "capture");
  } else {
    const auto& t = lib->arm();
    require_entry(reinterpret_cast<const void*>(t.open), "open");
    require_entry(reinterpret_cast<const void*>(t.close), "close");
    require_entry(reinterpret_cast<const void*>(t.last_error), "last_error");
    require_entry(reinterpret_cast<const void*>(t.describe), "describe");
    require_entry(reinterpret_cast<const void*>(t.fk), "fk");
    require_entry(reinterpret_cast<const void*>(t.read_joints), "read_joints");
    require_entry(reinterpret_cast<const void*>(t.move_to), "move_to");
    require_entry(reinterpret_cast<const void*>(t.set_teach), "set_teach");
  }
  return lib;
}

Library::~Library() {
  if (handle_ != nullptr) ::dlclose(handle_);
}

const grasp_camera_plugin_api& Library::camera() const {
  if (process_) return isolated_camera_table();
  return *reinterpret_cast<const grasp_camera_plugin_api*>(header_);
}

const grasp_arm_plugin_api& Library::arm() const {
  if (process_) return isolated_arm_table();
  return *reinterpret_cast<const grasp_arm_plugin_api*>(header_);
}

bool Library::has_entry(size_t offset, uint32_t since_minor) const {
  if (process_) {  // the child's driver has it: the handshake's answer
    if (remote_api_minor_ < since_minor || remote_struct_size_ < offset + sizeof(void*)) return false;
    if (offset == offsetof(grasp_arm_plugin_api, ik)) return remote_optional_ & 1u;
    if (offset == offsetof(grasp_arm_plugin_api, teach_set_joints)) return remote_optional_ & 2u;
    if (offset == offsetof(grasp_arm_plugin_api, joint_name)) return remote_optional_ & 4u;
    return true;
  }
  if (header_->api_minor < since_minor || header_->struct_size < offset + sizeof(void*)) return false;
  void* fn = nullptr;
  std::memcpy(&fn, reinterpret_cast<const char*>(header_) + offset, sizeof(fn));
  return fn != nullptr;
}

std::string Library::describe() const { return "driver '" + name_ + "' (" + path_ + ")"; }

}  // namespace grasp::plugins
