# rotpatch: the two commands of the README, plus bench.
#   make demo   install missing Debian packages, build Release, run the main job on a built-in example
#   make test   the same set-up, then every test (ctest --no-tests=error)
#   make bench  the same set-up, then the benchmarks in bench/
#   make install PREFIX=/opt/rotpatch   build, then install the CLI, libraries, headers and
#               the CMake package (find_package(rotpatch)) under PREFIX (default /usr/local)

BUILD_DIR ?= build
JOBS ?= $(shell nproc)
ROTPATCH := $(BUILD_DIR)/cli/rotpatch
PREFIX ?= /usr/local

.PHONY: all deps configure build demo test bench install clean

all: build

deps:
	@bash scripts/install_deps.sh

configure: deps
	@cmake -S . -B $(BUILD_DIR) -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null

build: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)

demo: build
	@bash scripts/demo.sh $(ROTPATCH) out/demo

test: build
	@cd $(BUILD_DIR) && ctest --no-tests=error --output-on-failure -j $(JOBS)

bench: build
	@bash scripts/bench.sh $(BUILD_DIR)

install: build
	@cmake --install $(BUILD_DIR) --prefix $(PREFIX)

clean:
	@rm -rf $(BUILD_DIR) out
