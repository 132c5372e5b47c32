# rotpatch: the two commands of the README, plus bench.
#   make demo   install missing Debian packages, build Release, run the main job on a built-in example
#               (builds only the rotpatch executable and the libraries it links)
#   make test   the same set-up, build everything (tests, benchmarks), then every test
#               (ctest --no-tests=error)
#   make bench  the same set-up, build the benchmarks, then run those in bench/

BUILD_DIR ?= build
JOBS ?= $(shell nproc)
ROTPATCH := $(BUILD_DIR)/cli/rotpatch

.PHONY: all deps configure build build-demo build-bench demo test bench clean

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

bench: build-bench
	@bash scripts/bench.sh $(BUILD_DIR)

clean:
	@rm -rf $(BUILD_DIR) out
