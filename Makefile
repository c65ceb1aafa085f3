# gvdtg — the two commands of the README, and a few more.
BUILD ?= build
JOBS  ?= $(shell nproc)
CMAKE_FLAGS ?=

.PHONY: deps configure build run test bench clean check lint

deps:
	@bash scripts/install-deps.sh --ros

configure: deps
	@cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release -DGVDTG_BUILD_TESTS=ON $(CMAKE_FLAGS) >/dev/null

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

run: build
	@$(BUILD)/apps/gvdtg/gvdtg explore --map maps/S2.yaml --out out

test: build
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

bench: deps
	@cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release -DGVDTG_BUILD_BENCHMARKS=ON >/dev/null
	@cmake --build $(BUILD) -j $(JOBS)
	@for b in $(BUILD)/bench/bench_*; do $$b; done

clean:
	rm -rf $(BUILD) out

# Source checks CI runs after the tests: module arrows against docs/architecture.md, work-log
# words, the house format (.clang-format), clang-tidy on every library source (make lint;
# scripts/lint.sh --since REF for fewer).
check: lint
	@python3 scripts/check-module-arrows.py
	@bash scripts/check-worklog-words.sh
	@git ls-files '*.cpp' '*.hpp' | xargs clang-format --dry-run --Werror && echo "format: clean"

lint: configure
	@bash scripts/lint.sh --build $(BUILD)

# Reliability (docs/RELIABILITY.md). One clang tree, $(SAN_BUILD), serves the ASan + UBSan test run
# and the libFuzzer targets (every object carries both instrumentations).
SAN_BUILD ?= build-san
TSAN_BUILD ?= build-tsan
FUZZ_SECONDS ?= 60
SAN_CMAKE = CC=clang CXX=clang++ cmake -S . -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1" -DGVDTG_ROS=OFF -DGVDTG_BUILD_BENCHMARKS=OFF
SAN_ENV = ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
.PHONY: san-build test-sanitize test-sanitize-full test-tsan fuzz soak ci-reliability

$(SAN_BUILD)/build.ninja:
	@bash scripts/install-deps.sh --fuzz
	@$(SAN_CMAKE) -B $(SAN_BUILD) -DGVDTG_SANITIZE=ON -DGVDTG_FUZZ=ON >/dev/null

san-build: $(SAN_BUILD)/build.ninja
	@cmake --build $(SAN_BUILD) -j $(JOBS)

# Every test executable under ASan + UBSan except the whole-episode ones (see the script);
# test-sanitize-full runs the whole ctest suite (about an hour on 2 cores).
test-sanitize: san-build
	@JOBS=$(JOBS) bash scripts/run-sanitized-tests.sh $(SAN_BUILD)

test-sanitize-full: san-build
	@cd $(SAN_BUILD) && $(SAN_ENV) ctest --output-on-failure -j $(JOBS)

# ThreadSanitizer on the threaded components: gvdtg bench's worker threads (io::runBench) and
# WorkerPool with the GVD sampler's threaded passes (gvd.threads > 1).
# Cheap on purpose (it runs in CI): -O1, no apps, and only the library + gvdtg_tsan_tests
# (tests/experiments/bench_runner_test.cpp, tests/common/worker_pool_test.cpp) are built.
TSAN_CMAKE = CC=clang CXX=clang++ cmake -S . -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DGVDTG_ROS=OFF -DGVDTG_BUILD_BENCHMARKS=OFF
test-tsan:
	@bash scripts/install-deps.sh --fuzz
	@$(TSAN_CMAKE) -B $(TSAN_BUILD) -DGVDTG_TSAN=ON -DGVDTG_BUILD_APPS=OFF >/dev/null
	@cmake --build $(TSAN_BUILD) -j $(JOBS) --target gvdtg_tsan_tests
	@TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1:suppressions=$(CURDIR)/tests/tsan.supp \
	  $(TSAN_BUILD)/tests/gvdtg_tsan_tests --gtest_filter='RunBench.*:WorkerPoolTest.*'

fuzz: $(SAN_BUILD)/build.ninja
	@cmake --build $(SAN_BUILD) -j $(JOBS) --target fuzz_map_loader fuzz_planner_cycle
	@for t in map_loader planner_cycle; do \
	  mkdir -p $(SAN_BUILD)/corpus/$$t $(SAN_BUILD)/crashes/$$t; \
	  echo "fuzz: $$t for $(FUZZ_SECONDS) s"; \
	  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  $(SAN_BUILD)/fuzz/fuzz_$$t -max_total_time=$(FUZZ_SECONDS) -timeout=10 -rss_limit_mb=2048 -max_len=8192 \
	    -print_final_stats=1 -artifact_prefix=$(SAN_BUILD)/crashes/$$t/ \
	    $(SAN_BUILD)/corpus/$$t fuzz/corpus/$$t || exit 1; \
	done

# Soak: explore S4 (20 m x 20 m maze, the largest shipped map that completes in CI time under
# ASan) to the coverage target with the ASan + UBSan binary; fails on any sanitizer report, a
# collision or a missed target; prints the peak RSS.
SOAK_MAP ?= maps/S4.yaml
SOAK_TIME_LIMIT ?= 1500
SOAK_FAULTS_MAP ?= maps/willow_garage.yaml
SOAK_FAULTS_TIME_LIMIT ?= 1500
soak: san-build
	@rm -rf $(SAN_BUILD)/soak
	@$(SAN_ENV) /usr/bin/time -f "soak: %e s wall, peak RSS %M KiB" $(SAN_BUILD)/apps/gvdtg/gvdtg explore --quiet \
	  --map $(SOAK_MAP) --time-limit $(SOAK_TIME_LIMIT) --out $(SAN_BUILD)/soak
	@grep -q '"success": true' $(SAN_BUILD)/soak/metrics.json && grep -q '"collisions": 0' $(SAN_BUILD)/soak/metrics.json \
	  || { echo "soak: target missed or collision (see $(SAN_BUILD)/soak/metrics.json)"; exit 1; }
	@rm -rf $(SAN_BUILD)/soak-faults
	@$(SAN_ENV) /usr/bin/time -f "soak with faults: %e s wall, peak RSS %M KiB" $(SAN_BUILD)/apps/gvdtg/gvdtg explore \
	  --quiet --map $(SOAK_FAULTS_MAP) --faults all --time-limit $(SOAK_FAULTS_TIME_LIMIT) --out $(SAN_BUILD)/soak-faults
	@grep -q '"end_reason"' $(SAN_BUILD)/soak-faults/metrics.json \
	  || { echo "soak with faults: no metrics written (see $(SAN_BUILD)/soak-faults)"; exit 1; }

# What CI adds after `make test` and `make check` (.ci/run): sanitizer tests, both fuzzers, the
# soak and the TSan run of the bench workers (its own small tree, docs/RELIABILITY.md).
ci-reliability: test-sanitize fuzz soak test-tsan
