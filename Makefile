# The two commands: `make demo` (the main job) and `make test` (every test). Both install the
# Debian dependencies first when any is missing, configure a Release build in build/ with Ninja,
# and build with two jobs. Also: make build, make bench, make clean.
BUILD_DIR ?= build
JOBS ?= 2
PYTHON := /usr/bin/python3
CMAKE_FLAGS ?=
CONFIGURE := cmake -S . -B $(BUILD_DIR) -G Ninja -DCMAKE_BUILD_TYPE=Release \
	-DPython3_EXECUTABLE=$(PYTHON) -DPYTHON_EXECUTABLE=$(PYTHON) $(CMAKE_FLAGS)

# The Python part of `make test` runs against the installed package: a venv in $(BUILD_DIR)/venv
# (Debian's interpreter, --system-site-packages for numpy/matplotlib/tqdm/pytest/nbclient), pip
# installs the project into it offline, reusing the CMake tree in $(BUILD_DIR).
VENV := $(BUILD_DIR)/venv
VENV_PYTHON := $(VENV)/bin/python
NOTEBOOKS := examples/notebooks/train_and_evaluate.ipynb

.PHONY: all deps configure build test python-test demo bench clean test-asan test-tsan

all: build

deps:
	@sh scripts/install-deps

configure: deps
	@if [ ! -f $(BUILD_DIR)/build.ninja ]; then $(CONFIGURE); fi

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

test: build
	ctest --test-dir $(BUILD_DIR) --output-on-failure -j $(JOBS)
	@$(MAKE) --no-print-directory python-test

python-test: build
	@test -x $(VENV_PYTHON) || $(PYTHON) -m venv --system-site-packages $(VENV)
	GRASP_CMAKE_BUILD_DIR=$(abspath $(BUILD_DIR)) $(VENV_PYTHON) -m pip install --quiet \
		--no-build-isolation --no-index --no-deps --no-cache-dir --force-reinstall .
	GRASP_EXPECT_INSTALLED=1 GRASP_LIBRARY=$(abspath $(BUILD_DIR))/src/libgrasp.so.1 \
		$(VENV_PYTHON) -m pytest -q -p no:cacheprovider tests/python
	GRASP_NOTEBOOK_QUICK=1 MPLBACKEND=Agg $(VENV_PYTHON) scripts/run-notebook $(NOTEBOOKS)

# The main job: the paper's experiments in the simulator; the report lands in $(BUILD_DIR)/demo.
demo: build
	$(BUILD_DIR)/tools/grasp/grasp demo --out $(BUILD_DIR)/demo

bench: build
	$(BUILD_DIR)/bench/grasp_bench --benchmark_out=$(BUILD_DIR)/bench/grasp_bench.json --benchmark_out_format=json
	$(BUILD_DIR)/bench/grasp_orient_rss $(BUILD_DIR)/bench/paper.model
	MPLBACKEND=Agg $(PYTHON) bench/plot_scaling.py $(BUILD_DIR)/bench/grasp_bench.json $(BUILD_DIR)/bench/scaling.png

# Sanitizer suites (C++ core, C ABI, plugins, simulator, tools) in their own build trees.
test-asan: deps
	@if [ ! -f build-asan/build.ninja ]; then cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DGRASP_SANITIZE=address -DGRASP_BUILD_PYTHON=OFF -DGRASP_BUILD_BENCH=OFF \
	  -DPython3_EXECUTABLE=$(PYTHON) -DPYTHON_EXECUTABLE=$(PYTHON); fi
	cmake --build build-asan -j $(JOBS)
	ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  ctest --test-dir build-asan --output-on-failure -j $(JOBS) -E install_find_package_pkgconfig

test-tsan: deps
	@if [ ! -f build-tsan/build.ninja ]; then cmake -S . -B build-tsan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DGRASP_SANITIZE=thread -DGRASP_BUILD_PYTHON=OFF -DGRASP_BUILD_BENCH=OFF \
	  -DPython3_EXECUTABLE=$(PYTHON) -DPYTHON_EXECUTABLE=$(PYTHON); fi
	cmake --build build-tsan -j $(JOBS)
	TSAN_OPTIONS=halt_on_error=1 ctest --test-dir build-tsan --output-on-failure -j $(JOBS) -L "capi|core"

clean:
	rm -rf $(BUILD_DIR) build-asan build-tsan
