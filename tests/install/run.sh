#!/bin/sh
# Installs the build tree into a scratch prefix and builds two consumers against it, the way a
# user would: a CMake project with find_package(grasp CONFIG), and a C file with pkg-config.
# Usage: run.sh BUILD_DIR SCRATCH_DIR SOURCE_DIR
set -eu
build=$1 scratch=$2 src=$3
rm -rf "$scratch"
mkdir -p "$scratch"
prefix="$scratch/prefix"
cmake --install "$build" --prefix "$prefix" >"$scratch/install.log"

# 1. CMake package.
cmake -S "$src/consumer" -B "$scratch/cmake-consumer" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" \
  >"$scratch/configure.log"
cmake --build "$scratch/cmake-consumer" >"$scratch/build.log"
"$scratch/cmake-consumer/consumer"

# 2. pkg-config.
pcdir=$(dirname "$(find "$prefix" -name grasp.pc | head -n 1)")
export PKG_CONFIG_PATH="$pcdir"
libdir=$(pkg-config --variable=libdir grasp)
# shellcheck disable=SC2046
cc -std=c99 -Wall -Wextra -pedantic -Werror -o "$scratch/pc-consumer" "$src/consumer/main.c" \
  $(pkg-config --cflags --libs grasp) -Wl,-rpath,"$libdir"
"$scratch/pc-consumer"
echo "install test: find_package and pkg-config consumers ran"
