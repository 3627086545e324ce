# The everyday commands. `make run` and `make test` work on a fresh Debian 12 machine: they install what is
# missing (scripts/setup.sh), configure and build first.
#
# BUILD_DIR and ASAN_DIR may be set to build elsewhere, e.g. `make test BUILD_DIR=build-mine ASAN_DIR=build-mine-asan`.

BUILD_DIR ?= build
ASAN_DIR ?= build-asan
JOBS ?= $(shell nproc)
# Tests run four at a time: most of them wait on a server, a child process or a socket, so two at a time
# leaves a core idle.
TEST_JOBS ?= 4
# Tests whose name matches this are skipped in the sanitizer build: the slow ones, and those that drive a real
# one-node Slurm cluster (their waits are set for the Release build's speed; the Slurm parts' own tests still
# run there).
ASAN_EXCLUDE ?= Slow|ServerSlurm|SlurmCli

.PHONY: all setup configure build run test test-asan bench clean

all: build

setup:
	./scripts/setup.sh

configure: setup
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release

build: configure
	cmake --build $(BUILD_DIR) -j$(JOBS)

# The main job needs only the executable, not the test suite.
run: configure
	cmake --build $(BUILD_DIR) -j$(JOBS) --target cubepack
	./$(BUILD_DIR)/cli/cubepack run examples/default.json --out runs/default

test: build
	ctest --test-dir $(BUILD_DIR) --output-on-failure -j$(TEST_JOBS)
	$(MAKE) test-asan

# AddressSanitizer + UndefinedBehaviorSanitizer build and its tests, without the slow ones.
test-asan: setup
	cmake -S . -B $(ASAN_DIR) -DCUBEPACK_SANITIZE=ON -DCUBEPACK_BUILD_BENCH=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1"
	cmake --build $(ASAN_DIR) -j$(JOBS)
	ctest --test-dir $(ASAN_DIR) --output-on-failure -j$(TEST_JOBS) -E '$(ASAN_EXCLUDE)'

bench: build
	./bench/run.sh

clean:
	rm -rf $(BUILD_DIR) $(ASAN_DIR)
