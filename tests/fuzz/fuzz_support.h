// Shared by the libFuzzer targets of tests/fuzz: scratch files for the readers that take a path,
// splitting one input into several files, and the one rule every target enforces on the C ABI —
// a failure is one of the documented statuses with a message, never a crash, never
// GRASP_E_INTERNAL (a defect) and never GRASP_E_NO_MEMORY (a small input must not reach an
// allocation failure: the limits of grasp.h refuse it first).
#pragma once

#include <grasp/grasp.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

namespace grasp_fuzz {

// A folder of this process's own (mkdtemp under $TMPDIR or /tmp), created on first use.
inline const std::string& scratch_folder() {
  static const std::string folder = [] {
    const char* tmp = std::getenv("TMPDIR");
    std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/grasp-fuzz-XXXXXX";
    if (::mkdtemp(&pattern[0]) == nullptr) {
      std::perror("grasp fuzz: mkdtemp");
      std::abort();
    }
    return pattern;
  }();
  return folder;
}

// Writes `bytes` to `path` (replacing it); aborts when that fails (the harness, not the library).
inline void write_file(const std::string& path, const void* bytes, size_t size) {
  FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr || (size > 0 && std::fwrite(bytes, 1, size, f) != size) || std::fclose(f) != 0) {
    std::perror(("grasp fuzz: write " + path).c_str());
    std::abort();
  }
}

// The separator between the files packed into one input (a line of its own).
constexpr char kSeparator[] = "\n#####\n";

// Splits an input at every kSeparator: part 0, part 1, ...
inline std::vector<std::string> split_parts(const uint8_t* data, size_t size) {
  const std::string in(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> parts;
  size_t start = 0;
  for (;;) {
    const size_t at = in.find(kSeparator, start);
    if (at == std::string::npos) break;
    parts.push_back(in.substr(start, at - start));
    start = at + sizeof kSeparator - 1;
  }
  parts.push_back(in.substr(start));
  return parts;
}

// The rule above: `status` from `function` is GRASP_OK or a documented failure with a message.
inline void check_status(int status, const char* function) {
  if (status == GRASP_OK) return;
  const char* message = grasp_error_message();
  const bool documented = status <= GRASP_E_INVALID_ARGUMENT && status >= GRASP_E_CANCELLED;
  if (!documented || message == nullptr || message[0] == '\0') {
    std::fprintf(stderr, "grasp fuzz: %s returned %s (%d): \"%s\"\n", function, grasp_status_name(status), status,
                 message ? message : "(null)");
    std::abort();
  }
}

// Describes an opened camera and captures `captures` frames: every failure must be documented
// (check_status), and a captured frame must have the described size and points.
inline void capture_and_check(grasp_camera* cam, int captures) {
  grasp_camera_info info = GRASP_CAMERA_INFO_INIT;
  check_status(grasp_camera_describe(cam, &info), "grasp_camera_describe");
  for (int k = 0; k < captures; ++k) {
    grasp_frame f = GRASP_FRAME_INIT;
    const int crc = grasp_camera_capture(cam, &f);
    check_status(crc, "grasp_camera_capture");
    if (crc == GRASP_OK && (f.width != info.width || f.height != info.height || f.xyz == nullptr)) std::abort();
  }
}

}  // namespace grasp_fuzz
