# SPDX-License-Identifier: MIT
# The two set-up commands of README.md: `make run` (the designer) and `make test`.
BUILD      ?= build
SAN_BUILD  ?= build-sanitize
# Warnings are errors everywhere: one set of compiler flags for local builds and CI, so
# ccache hits across clones (a flag that differs misses the cache for every file).
WERROR     ?= ON
CTEST_JOBS ?= 2
# ccache keys on absolute paths unless told the tree's root: with it, a fresh clone in
# another folder (CI) reuses the objects of the last build.
export CCACHE_BASEDIR ?= $(CURDIR)
# With -g (the sanitizer build is RelWithDebInfo) ccache also hashes the working folder,
# for the debug info's compilation directory, so every fresh clone missed the cache for
# the whole sanitizer build (most of CI's time): the debug info of an object from the
# cache names the folder that first compiled it, which is harmless.
export CCACHE_NOHASHDIR ?= true

.PHONY: all deps configure build run demo test test-sanitize bench fuzz fuzz-coverage clean

all: build

deps:
	@scripts/install-deps

configure: deps
	@cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release -DVOLSIG_WERROR=$(WERROR) >/dev/null

build: configure
	@cmake --build $(BUILD)

# The designer on the built-in demo data; prints the URL to open (PORT=0: any free port).
PORT ?= 8080
run: build
	@$(BUILD)/apps/volsig/volsig serve --port $(PORT)

# The batch showcase: every stage on the demo data, pictures in out/demo.
demo: build
	@$(BUILD)/apps/volsig/volsig demo -o out/demo

test: build
	@ctest --test-dir $(BUILD) --output-on-failure -j $(CTEST_JOBS)

# The unit tests once more under AddressSanitizer + UndefinedBehaviorSanitizer.
test-sanitize: deps
	@cmake -S . -B $(SAN_BUILD) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DVOLSIG_SANITIZE=ON -DVOLSIG_BUILD_BENCH=OFF -DVOLSIG_BUILD_PYTHON=OFF \
	  -DVOLSIG_WERROR=$(WERROR) >/dev/null
	@cmake --build $(SAN_BUILD)
	@ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:halt_on_error=1 \
	  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  LSAN_OPTIONS=suppressions=$(CURDIR)/scripts/lsan.supp \
	  ctest --test-dir $(SAN_BUILD) --output-on-failure -j $(CTEST_JOBS)

bench: build
	@bench/run-benchmarks $(BUILD)

# Coverage-guided fuzzing (fuzz/README.md): every target under libFuzzer with ASan +
# UBSan, built by clang-14 in its own folder, FUZZ_SECONDS each.
FUZZ_BUILD   ?= build-fuzz
FUZZ_SECONDS ?= 60
fuzz: deps
	@CC=clang-14 CXX=clang++-14 cmake -S . -B $(FUZZ_BUILD) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DVOLSIG_FUZZ=ON -DVOLSIG_BUILD_TESTS=OFF -DVOLSIG_BUILD_BENCH=OFF -DVOLSIG_BUILD_PYTHON=OFF >/dev/null
	@cmake --build $(FUZZ_BUILD) --target volsig_fuzz_targets
	@FUZZ_BUILD=$(FUZZ_BUILD) FUZZ_SECONDS=$(FUZZ_SECONDS) fuzz/run-fuzz

# Lines each fuzz target covers (fuzz/coverage): the targets replayed over their inputs
# in a clang build with source-based coverage, in its own folder.
COV_BUILD ?= build-cov
fuzz-coverage: deps
	@CC=clang-14 CXX=clang++-14 cmake -S . -B $(COV_BUILD) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DVOLSIG_COVERAGE=ON -DVOLSIG_BUILD_TESTS=OFF -DVOLSIG_BUILD_BENCH=OFF -DVOLSIG_BUILD_PYTHON=OFF >/dev/null
	@cmake --build $(COV_BUILD) --target volsig_fuzz_replays
	@COV_BUILD=$(COV_BUILD) FUZZ_BUILD=$(FUZZ_BUILD) fuzz/coverage

clean:
	@rm -rf $(BUILD) $(SAN_BUILD) $(FUZZ_BUILD) $(COV_BUILD) out
