# creepkit: the two set-up commands the README documents.
#   make demo   install what is missing, build, run the main job on the embedded default in data/
#   make test   install what is missing, build (Release + ASan/UBSan), run every test
#   make fuzz   build the fuzz targets with libFuzzer and run each for FUZZ_SECONDS (not part of make test)
# Where `make` itself is missing, run `sh scripts/install-deps.sh` first.
SHELL := /bin/bash
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
RELEASE := build/release
ASAN := build/asan
# Unity builds (8 sources a batch): each header is parsed once per batch, a third less CPU (docs/benchmarks.md).
CMAKE_COMMON := -G Ninja -DPython3_EXECUTABLE=/usr/bin/python3 -DCMAKE_UNITY_BUILD=ON
# Sanitizer build with Clang (less compile CPU than GCC); Release stays GCC, its kernel is faster (docs/benchmarks.md).
ASAN_COMPILER := -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang
# Line tables only: sanitizer reports keep file:line without the compile time of full debug info.
ASAN_DEBUG_INFO := -g1
# The sanitizer build compiles only what the tests labelled fast need (and the apps their CLI tests run).
FAST_TEST_TARGETS := test_core test_io test_analysis test_apps creepkit-analyze creepkit-fit creepkit-export creepkit-import fuzz_all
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
