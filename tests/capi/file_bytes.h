// Whole-file reads for the C ABI tests that damage or watch files (bad_input_test,
// crash_safety_test).
#pragma once

#include <cstdio>
#include <string>

namespace grasp_test {

// The file's bytes; empty when it cannot be opened.
inline std::string read_bytes(const std::string& path) {
  std::string s;
  if (FILE* f = std::fopen(path.c_str(), "rb")) {
    char buf[65536];
    for (size_t k; (k = std::fread(buf, 1, sizeof buf, f)) > 0;) s.append(buf, k);
    std::fclose(f);
  }
  return s;
}

}  // namespace grasp_test
