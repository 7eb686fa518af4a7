# sphereguard: `make demo` and `make test` are the quick start; both install what is missing.
BUILD      ?= build
ASAN_BUILD ?= build-asan
JOBS       ?= $(shell nproc)

.PHONY: deps build build-asan demo test test-release test-asan bench fuzz install format clean \
        report-screenshot

deps:
	@scripts/install-deps.sh

# Ninja keeps both cores of a small machine busy: a target's objects compile while the libraries it
# links are still being built (the Makefile generator waits for them). A build directory keeps the
# generator it was configured with.
GENERATOR ?= Ninja

$(BUILD)/CMakeCache.txt: | deps
	cmake -G "$(GENERATOR)" -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release

build: deps $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS)

# The sanitizer build uses clang: AddressSanitizer and UndefinedBehaviorSanitizer for the tests, and
# libFuzzer's instrumentation so that the same build holds the fuzz targets (fuzz/README.md).
$(ASAN_BUILD)/CMakeCache.txt: | deps
	CXX=clang++ cmake -G "$(GENERATOR)" -S . -B $(ASAN_BUILD) -DCMAKE_BUILD_TYPE=Debug -DSPHEREGUARD_SANITIZE=ON \
	  -DSPHEREGUARD_FUZZ=ON -DSPHEREGUARD_BUILD_BENCH=OFF

build-asan: deps $(ASAN_BUILD)/CMakeCache.txt
	cmake --build $(ASAN_BUILD) -j $(JOBS)

demo: build
	./$(BUILD)/sphereguard bridge --out sphereguard-out
	@echo "sphereguard: the bridge job's outputs are in ./sphereguard-out (summary.json has the verdict)"

test-release: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

test-asan: build-asan
	ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/sanitizers/lsan.supp \
	  ctest --test-dir $(ASAN_BUILD) --output-on-failure -j $(JOBS)

test: test-release test-asan

bench: build
	./$(BUILD)/bench/sphereguard_micro_bench
	./$(BUILD)/sphereguard bench --json $(BUILD)/bench.json --svg $(BUILD)/scaling.svg

# libFuzzer: every target in fuzz/ (built by build-asan) for FUZZ_SECONDS each, seeded from fuzz/seeds.
FUZZ_SECONDS ?= 20
fuzz: build-asan
	scripts/run-fuzzers.sh $(ASAN_BUILD)/fuzz $(FUZZ_SECONDS)

install: build
	cmake --install $(BUILD)

format:
	clang-format -i $$(git ls-files '*.cpp' '*.hpp')

clean:
	rm -rf $(BUILD) $(ASAN_BUILD)

# Refreshes docs/report.png (the README's picture) from the browser test of the default run.
report-screenshot: build
	node tests/report/browser_test.mjs --cli $(BUILD)/sphereguard --out $(BUILD)/report-artifacts/docs \
	  --expect SAFE --waypoint 70 --copy-screenshot docs/report.png
