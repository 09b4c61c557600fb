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
// naming the path; the temporary file is removed on failure. The temporary's name is short
// and fixed in length (".grasp-tmp.<pid>.<n>"), so any name the file system allows for `path`
// can be written. A process killed mid-write leaves its temporary: remove_stale_temporaries
// clears those of processes no longer alive.
void write_file_atomically(const std::string& path, const std::string& bytes);

// The folder holding `path` ("." for a bare name).
std::string parent_folder(const std::string& path);

// Removes the temporaries write_file_atomically left in `folder` when their writer died (its
// process is gone), of this naming and of the earlier "<name>.tmp.<pid>.<n>". Errors are
// ignored: it is housekeeping before a save.
void remove_stale_temporaries(const std::string& folder);

}  // namespace grasp
