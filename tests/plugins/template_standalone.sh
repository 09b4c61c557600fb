#!/bin/sh
# Builds examples/driver_template on its own (its five-line CMakeLists.txt, C only, no grasp
# library) and runs the conformance checker on both drivers it produces.
# Usage: template_standalone.sh TEMPLATE_DIR SCRATCH_DIR CHECKER
set -eu
src=$1 scratch=$2 check=$3
rm -rf "$scratch"
cmake -S "$src" -B "$scratch" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_C_FLAGS="-std=c99 -Wall -Wextra -pedantic -Werror" >"$scratch.configure.log"
cmake --build "$scratch" >"$scratch.build.log"
"$check" "$scratch/libgrasp_template_arm.so"
"$check" "$scratch/libgrasp_template_camera.so"
