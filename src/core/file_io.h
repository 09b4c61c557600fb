// Whole-file reads and crash-safe writes, shared by model files and dataset folders.
#pragma once

#include <cstdint>
#include <string>

namespace grasp {

// The bytes of a regular file, read in one go. Throws Error(kIo) naming the path when it
// cannot be opened, is not a regular file, or cannot be read whole, and Error(kCorrupt) when
// it is larger than `max_bytes` (checked before anything is allocated).
std::string read_file(const std::string& path, uint64_t max_bytes = UINT64_MAX);

// Writes `bytes` to `path` atomically: a temporary file in the same folder, fsync, rename over
// `path`, fsync of the folder. A crash leaves the old file or the new one. Throws Error(kIo)
// naming the path; the temporary file is removed on failure.
void write_file_atomically(const std::string& path, const std::string& bytes);

}  // namespace grasp
