# The two ways in: `make run` and `make test`. Both install missing Debian
# packages first (scripts/install-deps.sh), then configure and build.
BUILD_DIR ?= build
JOBS ?= $(shell nproc)
CMAKE_ARGS ?=
AOM := $(BUILD_DIR)/bin/aom

.PHONY: all deps configure build run test test-asan test-tsan bench acceptance faults fuzz clean

all: build

deps:
	@bash scripts/install-deps.sh

configure: deps
	cmake -S . -B $(BUILD_DIR) -G Ninja -DCMAKE_BUILD_TYPE=Release $(CMAKE_ARGS)

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

# The default modelling job (configs/default.yaml, embedded in aom).
run: build
	$(AOM) run configs/default.yaml

test: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

# configs/default.yaml on the 13 public objects x 3 seeds (configs/sweeps/acceptance.yaml),
# into a new folder; prints the table and fails when the targets are missed.
ACCEPTANCE_DIR ?= runs/acceptance/$(shell date +%Y%m%d-%H%M%S)
acceptance: build
	$(AOM) sweep configs/sweeps/acceptance.yaml --jobs $(JOBS) --out $(ACCEPTANCE_DIR)
	python3 scripts/acceptance_table.py $(ACCEPTANCE_DIR)

# The fault campaign (configs/sweeps/faults.yaml: the fast default job under
# injected camera and arm faults) into a new folder; killed runs are resumed;
# prints the table and fails when the targets are missed. FAULTS_ARGS runs a
# subset, e.g. FAULTS_ARGS="--seeds 1".
FAULTS_DIR ?= runs/faults/$(shell date +%Y%m%d-%H%M%S)
FAULTS_ARGS ?=
faults: build
	nice python3 scripts/fault_campaign.py --aom $(AOM) --jobs $(JOBS) --out $(FAULTS_DIR) $(FAULTS_ARGS) configs/sweeps/faults.yaml

bench: deps
	cmake -S . -B $(BUILD_DIR) -G Ninja -DCMAKE_BUILD_TYPE=Release -DAOM_BUILD_BENCHMARKS=ON $(CMAKE_ARGS)
	cmake --build $(BUILD_DIR) -j $(JOBS)
	@for bench in $(BUILD_DIR)/bin/aom_bench_* $(BUILD_DIR)/bin/aom-bench-*; do echo "== $$bench"; "$$bench" || exit 1; done

# libFuzzer targets of tests/fuzz (clang, ASan + UBSan) in their own folder;
# each runs FUZZ_SECONDS on its seed corpus; prints executions, seconds, crashes.
FUZZ_BUILD_DIR ?= build-fuzz
FUZZ_SECONDS ?= 600
FUZZ_TARGETS ?=
fuzz: deps
	CC=clang CXX=clang++ cmake -S . -B $(FUZZ_BUILD_DIR) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DAOM_FUZZ=ON $(CMAKE_ARGS)
	cmake --build $(FUZZ_BUILD_DIR) -j $(JOBS)
	bash scripts/run_fuzz.sh $(FUZZ_BUILD_DIR) $(FUZZ_SECONDS) $(FUZZ_TARGETS)

# The whole suite under AddressSanitizer + UndefinedBehaviorSanitizer
# (-fno-sanitize-recover=all: any report fails its test), in its own folder.
ASAN_BUILD_DIR ?= build-asan
test-asan: deps
	cmake -S . -B $(ASAN_BUILD_DIR) -G Ninja -DCMAKE_BUILD_TYPE=Release -DAOM_SANITIZE=address $(CMAKE_ARGS)
	cmake --build $(ASAN_BUILD_DIR) -j $(JOBS)
	bash scripts/run_sanitized_tests.sh address $(ASAN_BUILD_DIR) $(JOBS)

# The tests that exercise threads under ThreadSanitizer, in its own folder:
# parallelFor and its users (model fusion, voxel map, view casting, colour
# ICP, table clusters), the watchdog thread, the background checkpoint
# writer, the Fig. 6 thread of `aom run` (end to end), the sweep runner and
# cgal_poisson's spacing thread. Only the programs they need are built.
TSAN_BUILD_DIR ?= build-tsan
TSAN_TARGETS ?= aom aom_unit_tests aom_perception_tests aom_planning_tests aom_evaluation_tests \
                aom_end_to_end_tests aom_sweep_tests
TSAN_TESTS ?= ^([a-z_]+\.)?(ParallelFor|Watchdog|WatchdogDeathTest|CheckpointStore|EndToEnd|sweep\.SweepRunner|ModelFusion|ModelLoopLabels|ModelSmoothing|QualityFigures|InterLoopRegistration|VoxelMapParallel|VoxelMapCastViews|IcpColorPointToPlane|TableCluster|CgalPoisson)(\.|$$)
test-tsan: deps
	cmake -S . -B $(TSAN_BUILD_DIR) -G Ninja -DCMAKE_BUILD_TYPE=Release -DAOM_SANITIZE=thread -DAOM_BUILD_EXAMPLES=OFF $(CMAKE_ARGS)
	cmake --build $(TSAN_BUILD_DIR) -j $(JOBS) --target $(TSAN_TARGETS)
	bash scripts/run_sanitized_tests.sh thread $(TSAN_BUILD_DIR) $(JOBS) -R '$(TSAN_TESTS)'

clean:
	rm -rf $(BUILD_DIR)
