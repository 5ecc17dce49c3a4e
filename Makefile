# ASV Inspect: the two set-up commands are `make demo` and `make test`.
# `make test-fast`: the unit tests only (ctest label `unit`), for the edit-build loop.
BUILD_DIR ?= build
BUILD_TYPE ?= Release
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=

FUZZ_SECONDS ?= 60

.PHONY: deps configure build test test-fast demo bench clean sanitize sanitize-ci fuzz fuzz-replay test-slurm

deps:
	bash scripts/install-deps.sh

configure: deps
	cmake -S . -B $(BUILD_DIR) -G Ninja -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) $(CMAKE_FLAGS)

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

test: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

test-fast: build
	cd $(BUILD_DIR) && ctest -L unit --output-on-failure -j $(JOBS)

demo: build
	bash scripts/demo.sh $(BUILD_DIR)

bench: build
	bash scripts/bench.sh $(BUILD_DIR)

sanitize:
	LSAN_OPTIONS=suppressions=$(CURDIR)/scripts/lsan.supp $(MAKE) test BUILD_DIR=build-asan BUILD_TYPE=RelWithDebInfo CMAKE_FLAGS=-DASV_SANITIZE=ON

# The CI's sanitizer step: the unit tests of core, datasets and mapping (where the
# parsers live) under ASan + UBSan in the fuzz build's tree (clang-14, build-fuzz/).
sanitize-ci: deps
	bash scripts/fuzz.sh --unit

# libFuzzer targets (clang-14, ASan + UBSan, build-fuzz/): each parser's target for
# FUZZ_SECONDS (or FUZZ_RUNS executions) on its corpus in tests/fuzz/corpus/<target>/
# (scripts/fuzz.sh; FUZZ_RUNS and FUZZ_TARGETS reach it through the environment).
fuzz: deps
	bash scripts/fuzz.sh $(FUZZ_SECONDS)

# Every corpus file through every fuzz target once (CI).
fuzz-replay: deps
	bash scripts/fuzz.sh --replay

# The Slurm path of `asv sweep` on a one-node cluster started on this host
# (slurm-wlm + munge; needs root): a 3-task job array and its dependent merge
# submitted with sbatch --wait, the summary checked against an unsharded sweep.
# Not part of `make test` (it starts daemons).
test-slurm: build
	bash scripts/install-deps.sh slurm
	bash scripts/slurm/test-slurm.sh $(BUILD_DIR)

clean:
	rm -rf $(BUILD_DIR)
