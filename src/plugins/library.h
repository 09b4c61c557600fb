// Loading driver shared objects: the search path, dlopen and the handshake of plugin.h.
//
// A Library is one dlopen()ed driver file whose entry symbol answered the handshake with a
// table that passed every structural check. Devices keep a shared_ptr to it, so the file stays
// loaded while any camera or arm opened through it is alive.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "grasp/plugin.h"
#include "plugins/isolated.h"

namespace grasp::plugins {

enum class Kind { kCamera, kArm };

// "camera" or "arm".
const char* kind_name(Kind kind);

// The folders searched for a driver name, in order (ARCHITECTURE §5): GRASP_PLUGIN_PATH, the
// folder next to libgrasp, the installed plugin folder, the build tree's plugin folder.
std::vector<std::string> search_folders();

// The files tried for `path_or_name`: the path itself when it contains '/', else the
// candidate file names in each search folder.
std::vector<std::string> candidate_files(const std::string& path_or_name);

class Library {
 public:
  // Finds and loads the driver, calls its entry symbol for `kind` with this host's plugin ABI
  // and API minor and checks the table. Throws Error(kPlugin) or Error(kVersion) naming the
  // file and the failed check (see grasp.h, "Finding a driver").
  static std::shared_ptr<Library> load(const std::string& path_or_name, Kind kind);

  // Same checks for one explicit file and host version (used by load() and by tests).
  static std::shared_ptr<Library> load_file(const std::string& path, Kind kind,
                                            uint32_t host_abi_major, uint32_t host_api_minor);

  // Finds the driver as load() does and loads it in a child process of its own (isolated.h),
  // which makes the same checks. Throws as load() does, and Error(kPlugin) when the child
  // cannot be started or dies or hangs while loading.
  static std::shared_ptr<Library> load_isolated(const std::string& path_or_name, Kind kind,
                                                const IsolationOptions& options);

  ~Library();
  Library(const Library&) = delete;
  Library& operator=(const Library&) = delete;

  const std::string& path() const { return path_; }
  const std::string& name() const { return name_; }
  const std::string& version() const { return version_; }
  // The table, valid while this Library lives (isolated: the proxy table, whose entries take
  // the handle open_handle returned).
  const grasp_camera_plugin_api& camera() const;
  const grasp_arm_plugin_api& arm() const;

  // Opens one driver handle with the configuration: the table's open() in process, the
  // driver's open() in the child when isolated (one handle per isolated Library). Throws the
  // driver's failure ("<driver> open failed: <message>", its status mapped) or kPlugin for a
  // NULL handle.
  void* open_handle(const std::string& config_json);

  bool isolated() const { return process_ != nullptr; }
  // The child's process id when isolated, else 0.
  pid_t process_id() const { return process_ ? process_->pid() : 0; }

  // True when the table carries the optional entry at `offset` (its api_minor and struct_size
  // both cover it) and the entry is non-NULL.
  bool has_entry(size_t offset, uint32_t since_minor) const;

  // "driver 'arm_dh' (/path/grasp_arm_dh.so)", for messages.
  std::string describe() const;

 private:
  Library() = default;
  void* handle_ = nullptr;
  std::unique_ptr<DriverProcess> process_;  // isolated mode
  uint32_t remote_api_minor_ = 0, remote_struct_size_ = 0, remote_optional_ = 0;
  bool opened_ = false;
  std::string path_, name_, version_;
  Kind kind_ = Kind::kArm;
  const grasp_plugin_header* header_ = nullptr;
};

}  // namespace grasp::plugins
