# The two commands: `make demo` (the main job) and `make test` (every test). Both install the
# Debian dependencies first when any is missing, configure a Release build in build/ with Ninja,
# and build with two jobs. Also: make build, make bench, make clean.
BUILD_DIR ?= build
JOBS ?= 2
PYTHON := /usr/bin/python3
CMAKE_FLAGS ?=
CONFIGURE := cmake -S . -B $(BUILD_DIR) -G Ninja -DCMAKE_BUILD_TYPE=Release \
	-DPython3_EXECUTABLE=$(PYTHON) -DPYTHON_EXECUTABLE=$(PYTHON) $(CMAKE_FLAGS)

.PHONY: all deps configure build test demo bench clean

all: build

deps:
	@sh scripts/install-deps

configure: deps
	@if [ ! -f $(BUILD_DIR)/build.ninja ]; then $(CONFIGURE); fi

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

test: build
	ctest --test-dir $(BUILD_DIR) --output-on-failure -j $(JOBS)
	@if [ -d tests/python ]; then $(PYTHON) -m pytest -q tests/python; fi

demo: build
	$(BUILD_DIR)/examples/dlopen_client $(BUILD_DIR)/src/libgrasp.so.1

bench: build
	$(BUILD_DIR)/bench/grasp_bench
	$(BUILD_DIR)/bench/grasp_orient_rss $(BUILD_DIR)/bench/paper.model

clean:
	rm -rf $(BUILD_DIR)
