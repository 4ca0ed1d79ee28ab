# creepkit: the two set-up commands the README documents.
#   make demo   install what is missing, build, run the main job on the embedded default in data/
#   make test   install what is missing, build (Release + ASan/UBSan), run every test
#   make fuzz   build the fuzz targets with libFuzzer and run each for FUZZ_SECONDS (not part of make test)
# Where `make` itself is missing, run `sh scripts/install-deps.sh` first.
SHELL := /bin/bash
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
RELEASE := build/release
ASAN := build/asan
# Unity builds (CMake batches of 8 sources per translation unit): each header is parsed and each common
# template instantiated once per batch instead of once per file. Measured on the non-test targets of the
# Release build: 338 instead of 503 CPU-seconds (-33%); the test programs -27% (docs/benchmarks.md).
CMAKE_COMMON := -G Ninja -DPython3_EXECUTABLE=/usr/bin/python3 -DCMAKE_UNITY_BUILD=ON
# The sanitizer build compiles only what the tests labelled fast need (the apps their CLI tests run).
# Sanitizer build: Clang (Debian's clang 14, with libclang-rt-14-dev for the runtimes and libomp-dev for
# OpenMP), line tables only (-g1: sanitizer reports keep file:line; full debug info would double the compile
# time, the largest part of `make test`). Clang builds the sanitized programs with about 28% less CPU than
# GCC 12 (298 against 415 CPU-s, docs/benchmarks.md); the Release build stays GCC.
ASAN_COMPILER := -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang
ASAN_DEBUG_INFO := -g1
FAST_TEST_TARGETS := test_core test_io test_analysis test_apps creepkit-analyze creepkit-fit creepkit-export fuzz_all
# make fuzz: the libFuzzer build (Clang, ASan + UBSan, docs/fuzzing.md) and FUZZ_SECONDS per target, one at a time.
FUZZ := build/fuzz
FUZZ_SECONDS ?= 60

define build_release
	cmake -S . -B $(RELEASE) $(CMAKE_COMMON) -DCMAKE_BUILD_TYPE=Release -DCREEPKIT_BUILD_BENCHMARKS=ON
	cmake --build $(RELEASE) -j$(JOBS)
endef

.PHONY: demo test fuzz

demo:
	sh scripts/install-deps.sh
	$(build_release)
	bash scripts/demo.sh $(RELEASE)

test:
	sh scripts/install-deps.sh
	$(build_release)
	cd $(RELEASE) && OMP_WAIT_POLICY=PASSIVE ctest --output-on-failure -j$(JOBS) --timeout 900
	cmake -S . -B $(ASAN) $(CMAKE_COMMON) -DCMAKE_BUILD_TYPE=Debug $(ASAN_COMPILER) \
	  -DCMAKE_CXX_FLAGS_DEBUG="-O1 $(ASAN_DEBUG_INFO)" -DCMAKE_C_FLAGS_DEBUG="-O1 $(ASAN_DEBUG_INFO)" \
	  -DCREEPKIT_SANITIZE=ON -DCREEPKIT_BUILD_BENCHMARKS=OFF
	cmake --build $(ASAN) -j$(JOBS) --target $(FAST_TEST_TARGETS)
	cd $(ASAN) && ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 OMP_WAIT_POLICY=PASSIVE \
	  ctest --output-on-failure -j$(JOBS) -L fast --timeout 900

fuzz:
	sh scripts/install-deps.sh
	cmake -S . -B $(FUZZ) $(CMAKE_COMMON) -DCMAKE_BUILD_TYPE=Debug $(ASAN_COMPILER) \
	  -DCMAKE_CXX_FLAGS_DEBUG="-O1 $(ASAN_DEBUG_INFO)" -DCMAKE_C_FLAGS_DEBUG="-O1 $(ASAN_DEBUG_INFO)" \
	  -DCREEPKIT_FUZZ=ON -DCREEPKIT_BUILD_TESTS=OFF -DCREEPKIT_BUILD_APPS=OFF -DCREEPKIT_BUILD_BENCHMARKS=OFF
	cmake --build $(FUZZ) -j$(JOBS) --target fuzz_all
	bash scripts/fuzz.sh $(FUZZ) $(FUZZ_SECONDS)
