# sedonset: the two entry points of the README, and a few helpers.
#   make demo   maps Θc(Re*) with the S-1-quick study (7 Re* from 0.3 to 1000, every core),
#               prints the table and writes runs/S-1-quick-threshold/shields.png
#   make test   builds and runs every test (release build, an ASan/UBSan build, the fuzzer)
# Both install the Debian packages they need first (scripts/install-deps.sh).

BUILD ?= build
ASAN_BUILD ?= build-asan
FUZZ_BUILD ?= build-fuzz
FUZZ_RUNS ?= 100000
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_FLAGS ?=

.PHONY: deps build demo test test-release test-asan test-fuzz validation bench format clean

deps:
	@bash scripts/install-deps.sh

build: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DSEDONSET_WERROR=ON $(CMAKE_FLAGS) >/dev/null
	@cmake --build $(BUILD) -j $(JOBS)

# Finished runs in the folder are reused, so an interrupted demo resumes where it stopped.
demo: build
	$(BUILD)/sedonset threshold S-1-quick --out runs/S-1-quick-threshold

test: test-release test-asan test-fuzz

# Unit and physics tiers; the validation tier (minutes) is opt-in: make validation.
test-release: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS) -LE validation

# The same tests under AddressSanitizer and UndefinedBehaviorSanitizer.
test-asan: deps
	@cmake -S . -B $(ASAN_BUILD) -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g" -DSEDONSET_SANITIZE=ON \
	  -DSEDONSET_BENCH=OFF -DSEDONSET_NATIVE=OFF -DSEDONSET_WERROR=ON >/dev/null
	@cmake --build $(ASAN_BUILD) -j $(JOBS)
	cd $(ASAN_BUILD) && ctest --output-on-failure -j $(JOBS) -LE validation

# libFuzzer (clang, ASan, UBSan) over config parsing and validation, the bed-file and
# checkpoint readers, FUZZ_RUNS inputs from the committed corpus fuzz/corpus; any crash or sanitizer
# report fails, and its input is saved in $(FUZZ_BUILD)/crash-*.
test-fuzz: deps
	@CC=clang-14 CXX=clang++-14 cmake -S . -B $(FUZZ_BUILD) -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O2 -g" \
	  -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link" -DSEDONSET_SANITIZE=ON -DSEDONSET_FUZZ=ON -DBUILD_TESTING=OFF \
	  -DSEDONSET_BENCH=OFF -DSEDONSET_NATIVE=OFF -DSEDONSET_MPI=OFF >/dev/null
	@cmake --build $(FUZZ_BUILD) -j $(JOBS) --target sedonset_fuzz
	@rm -rf $(FUZZ_BUILD)/corpus && mkdir -p $(FUZZ_BUILD)/corpus
	$(FUZZ_BUILD)/sedonset_fuzz -runs=$(FUZZ_RUNS) -max_len=8192 -artifact_prefix=$(FUZZ_BUILD)/ \
	  $(FUZZ_BUILD)/corpus fuzz/corpus

validation: build
	cd $(BUILD) && ctest --output-on-failure -L validation

bench: build
	$(BUILD)/sedonset_bench --benchmark_filter=Step --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

format:
	clang-format -i $$(git ls-files '*.cpp' '*.hpp')

clean:
	rm -rf $(BUILD) $(ASAN_BUILD) $(FUZZ_BUILD)
