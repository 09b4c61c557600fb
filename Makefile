# The two commands: `make demo` (the main job) and `make test` (every test). Both install the
# Debian dependencies first when any is missing, configure a Release build in build/ with Ninja,
# and build with two jobs. `make test` then also builds build-asan/ and runs the ASan+UBSan
# pass (test-asan-ci below; ASAN=0 skips it). Also: make build, make bench, make clean, and
# make segment-scenes (isolation on the labelled real scenes of ../shared/data/clouds/mosd, or
# SCENES=FOLDER, beside PCL's LCCP; bench/segment_scenes.cpp).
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

.PHONY: all deps configure build test python-test demo bench segment-scenes clean asan-build test-asan test-asan-ci test-tsan fuzz
ASAN ?= 1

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
	@if [ "$(ASAN)" != 0 ]; then $(MAKE) --no-print-directory test-asan-ci; fi

python-test: build
	@test -x $(VENV_PYTHON) || $(PYTHON) -m venv --system-site-packages $(VENV)
	GRASP_CMAKE_BUILD_DIR=$(abspath $(BUILD_DIR)) $(VENV_PYTHON) -m pip install --quiet \
		--no-build-isolation --no-index --no-deps --no-cache-dir --force-reinstall .
	GRASP_EXPECT_INSTALLED=1 GRASP_LIBRARY=$(abspath $(BUILD_DIR))/src/libgrasp.so.1 \
		GRASP_TEST_BROKEN_DIR=$(abspath $(BUILD_DIR))/tests/plugins/broken \
		$(VENV_PYTHON) -m pytest -q -p no:cacheprovider tests/python
	GRASP_NOTEBOOK_QUICK=1 MPLBACKEND=Agg $(VENV_PYTHON) scripts/run-notebook $(NOTEBOOKS)

# The main job: the paper's experiments in the simulator; the report lands in $(BUILD_DIR)/demo.
demo: build
	$(BUILD_DIR)/tools/grasp/grasp demo --out $(BUILD_DIR)/demo

bench: build
	$(BUILD_DIR)/bench/grasp_bench --benchmark_out=$(BUILD_DIR)/bench/grasp_bench.json --benchmark_out_format=json
	$(BUILD_DIR)/bench/grasp_orient_rss $(BUILD_DIR)/bench/paper.model
	@if [ -x $(BUILD_DIR)/bench/grasp_physics_bench ]; then $(BUILD_DIR)/bench/grasp_physics_bench; fi
	MPLBACKEND=Agg $(PYTHON) bench/plot_scaling.py $(BUILD_DIR)/bench/grasp_bench.json $(BUILD_DIR)/bench/scaling.png

SCENES ?= ../shared/data/clouds/mosd
segment-scenes: build
	$(BUILD_DIR)/bench/grasp_segment_scenes $(SCENES) --json $(BUILD_DIR)/bench/segment_scenes.json

# Sanitizer suites in their own build trees (no Python module, no benchmarks).
# build-asan: clang with AddressSanitizer + UndefinedBehaviorSanitizer (leaks checked at exit)
# and libFuzzer's coverage instrumentation, so the same tree holds the ASan test suites and the
# fuzzers (tests/fuzz). test-asan runs every ctest there: C++ core, C ABI, plugins, simulator,
# tools, and each fuzzer over its corpus and for GRASP_FUZZ_SECONDS (5) seconds.
ASAN_DIR := build-asan
TSAN_DIR := build-tsan
# intercept_tls_get_addr=0: up to LLVM 16 (Debian 12 has clang 14) ASan's __tls_get_addr
# interceptor can take a dynamic TLS block (a dlopen'ed plugin's thread_local) for one with a
# pre-2.25 glibc header and read two words before it as its bounds, crashing LeakSanitizer's
# tracer at exit. Without the interceptor a dynamic TLS block is still a heap block reachable
# from the thread's DTV, so it and what it points to are still scanned for leaks.
SANITIZER_ENV := ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:detect_stack_use_after_return=1:intercept_tls_get_addr=0 \
	LSAN_OPTIONS=suppressions=$(abspath tests/sanitizers/lsan.supp):print_suppressions=0 \
	UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1:suppressions=$(abspath tests/sanitizers/tsan.supp)
SANITIZER_CONFIGURE = cmake -S . -B $(1) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	-DGRASP_BUILD_PYTHON=OFF -DGRASP_BUILD_BENCH=OFF \
	-DPython3_EXECUTABLE=$(PYTHON) -DPYTHON_EXECUTABLE=$(PYTHON) $(2)

asan-build: deps
	@if [ ! -f $(ASAN_DIR)/build.ninja ]; then $(call SANITIZER_CONFIGURE,$(ASAN_DIR), \
	  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DGRASP_SANITIZE=address -DGRASP_BUILD_FUZZERS=ON); fi
	cmake --build $(ASAN_DIR) -j $(JOBS)

test-asan: asan-build
	$(SANITIZER_ENV) ctest --test-dir $(ASAN_DIR) --output-on-failure -j $(JOBS) -E install_find_package_pkgconfig \
	  --repeat until-pass:2

# The ASan+UBSan pass of `make test`: every ctest of build-asan/ but the "heavy" ones (the quick
# demos and `grasp bench`, which spend a quarter of an hour and a minute and a half under ASan
# in the simulator's rendering; they run in the plain build). Here and in test-asan a failing
# test is run once more, for LeakSanitizer's tracer, which can crash at the exit of a test that
# passed; a real defect fails twice.
test-asan-ci: asan-build
	$(SANITIZER_ENV) ctest --test-dir $(ASAN_DIR) --output-on-failure -j $(JOBS) \
	  -E install_find_package_pkgconfig -LE heavy --repeat until-pass:2

test-tsan: deps
	@if [ ! -f $(TSAN_DIR)/build.ninja ]; then $(call SANITIZER_CONFIGURE,$(TSAN_DIR),-DGRASP_SANITIZE=thread); fi
	cmake --build $(TSAN_DIR) -j $(JOBS)
	$(SANITIZER_ENV) ctest --test-dir $(TSAN_DIR) --output-on-failure -j $(JOBS) -L "capi|core|plugins"

# Every fuzzer for SECONDS seconds (default 60), one after the other; prints executions each.
# New inputs stay in $(ASAN_DIR)/fuzz/<name>/corpus, crashes in $(ASAN_DIR)/fuzz/<name>/artifacts.
# The C++ fuzzers (the ASan tree; one whose driver is not built there is skipped), then the
# sweep-file fuzzer on the plain build's Python package (findings in $(BUILD_DIR)/fuzz-sweep).
SECONDS ?= 60
FUZZERS := $(patsubst tests/fuzz/fuzz_%.cpp,%,$(wildcard tests/fuzz/fuzz_*.cpp))
fuzz: asan-build build
	@status=0; for f in $(FUZZERS); do if [ -x $(ASAN_DIR)/tests/fuzz/fuzz_$$f ]; then \
	  $(SANITIZER_ENV) sh tests/fuzz/run.sh $(ASAN_DIR)/tests/fuzz/fuzz_$$f \
	  tests/fuzz/corpus/$$f $(ASAN_DIR)/fuzz/$$f $(SECONDS) || status=1; fi; done; \
	PYTHONPATH=$(abspath $(BUILD_DIR))/python $(PYTHON) tests/fuzz/fuzz_sweep.py tests/fuzz/corpus/sweep \
	  $(BUILD_DIR)/fuzz-sweep $(SECONDS) || status=1; exit $$status

clean:
	rm -rf $(BUILD_DIR) $(ASAN_DIR) $(TSAN_DIR)
