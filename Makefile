# rotpatch: the two commands of the README, plus bench.
#   make demo   install missing Debian packages, build Release, run the main job on a built-in example
#               (builds only the rotpatch executable and the libraries it links)
#   make test   the same set-up, build everything (tests, benchmarks), then every test
#               (ctest --no-tests=error)
#   make bench  the same set-up, build the benchmarks, then run those in bench/
#   make test-quick  the tests labelled quick (ctest -L quick; under a minute)
#   make test-asan   a separate build (BUILD_DIR_ASAN) with ASan and UBSan, then the quick tests
#   make fuzz        clang and libFuzzer, then each fuzz target for FUZZ_SECONDS (default 60)
#   make install PREFIX=/opt/rotpatch   build, then install the CLI, libraries, headers,
#               the CMake package (find_package(rotpatch)) and the Python module under PREFIX
#               (default /usr/local; the module where Debian's python3 finds it, docs/python.md)

BUILD_DIR ?= build
JOBS ?= $(shell nproc)
ROTPATCH := $(BUILD_DIR)/cli/rotpatch
BUILD_DIR_ASAN ?= build-asan
FUZZ_SECONDS ?= 60
CCACHE_LAUNCHER := $(shell command -v ccache >/dev/null 2>&1 && echo -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
PREFIX ?= /usr/local

.PHONY: all deps configure build build-demo build-bench demo test test-quick test-asan fuzz bench install clean

all: build

deps:
	@bash scripts/install_deps.sh

configure: deps
	@cmake -S . -B $(BUILD_DIR) -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null

build: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)

# Only what the demo runs: the rotpatch executable (and through it its libraries).
build-demo: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS) --target rotpatch

build-bench: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS) --target rotpatch_bench

demo: build-demo
	@bash scripts/demo.sh $(ROTPATCH) out/demo

test: build
	@cd $(BUILD_DIR) && ctest --no-tests=error --output-on-failure -j $(JOBS)

test-quick: build
	@cd $(BUILD_DIR) && ctest --no-tests=error --output-on-failure -j $(JOBS) -L quick

# Sanitizers: g++ -fsanitize=address,undefined on everything (the project's code and its tests);
# the first undefined behaviour fails its test. Costs: docs/developer_guide.md. Without the
# Python module: an ASan module cannot be loaded into a python3 that is not built with ASan.
test-asan: deps
	@cmake -S . -B $(BUILD_DIR_ASAN) -G Ninja -DCMAKE_BUILD_TYPE=Release \
	  -DCMAKE_CXX_FLAGS_RELEASE="-O1 -g1 -DNDEBUG" $(CCACHE_LAUNCHER) \
	  -DCMAKE_CXX_FLAGS="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer" \
	  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
	  -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" \
	  -DROTPATCH_BUILD_BENCH=OFF -DROTPATCH_BUILD_PYTHON=OFF >/dev/null
	@cmake --build $(BUILD_DIR_ASAN) -j $(JOBS)
	@cd $(BUILD_DIR_ASAN) && ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 \
	  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/asan/lsan.supp \
	  UBSAN_OPTIONS=print_stacktrace=1 ctest --no-tests=error --output-on-failure -j $(JOBS) -L quick

fuzz:
	@bash scripts/install_deps.sh --fuzz
	@FUZZ_SECONDS=$(FUZZ_SECONDS) JOBS=$(JOBS) bash scripts/fuzz.sh

bench: build-bench
	@bash scripts/bench.sh $(BUILD_DIR)

install: build
	@cmake --install $(BUILD_DIR) --prefix $(PREFIX)

clean:
	@rm -rf $(BUILD_DIR) $(BUILD_DIR_ASAN) build-fuzz out
