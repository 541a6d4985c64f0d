# Thin wrapper over the CMake presets. Both entry points install what is missing first.
#   make run    build (OpenMP preset) and run the default tumbler scene into runs/tumbler/
#   make test   build and run the test suite (OpenMP preset, then the Serial-only build)
#   make asan   the test suite under AddressSanitizer + UndefinedBehaviorSanitizer (CI runs it too)
#   make test-float  the test suite in single precision (the `float` preset; CI runs it too)
#   make test-threads  the test suite on Kokkos' Threads backend (the `threads` preset; CI runs it too)
PRESET ?= openmp
# ctest -j N runs N tests at once, each with OpenMP threads: idle threads spinning (libgomp's default
# wait policy) steal the cores the other tests need. Passive waiting took the float suite from 68 s to
# 39 s and the OpenMP suite from 105 s to 82 s on 2 cores (ctest -j2, one run each).
TEST_ENV = OMP_PROC_BIND=false OMP_WAIT_POLICY=passive
JOBS ?= $(shell nproc)
SCENE ?= scenes/tumbler.toml
OUT ?= runs/tumbler
RUN_ARGS ?=

.PHONY: setup setup-serial setup-threads configure build run test test-serial test-float test-threads bench asan clean

setup:
	@scripts/setup.sh >/dev/null

setup-serial:
	@DEM_KOKKOS_BACKENDS=serial scripts/setup.sh >/dev/null

setup-threads:
	@DEM_KOKKOS_BACKENDS=threads scripts/setup.sh >/dev/null

configure: setup
	@cmake --preset $(PRESET) >/dev/null

build: configure
	@cmake --build --preset $(PRESET) -j $(JOBS)

run: configure
	@cmake --build --preset $(PRESET) -j $(JOBS) --target dem
	OMP_PROC_BIND=false build/$(PRESET)/dem run $(SCENE) --out $(OUT) --force $(RUN_ARGS)

# The studies' smoke tests (science.*: Python scripts driving the CLI, the suite's longest tests)
# run in the first suite only: what they check does not depend on the backend, which the Serial
# suite is there for (as in test-float and test-threads; CI time).
test: build setup-serial
	cd build/$(PRESET) && $(TEST_ENV) ctest --output-on-failure -j $(JOBS)
	@cmake --preset serial -DDEM_ENABLE_BENCH=OFF >/dev/null
	@cmake --build --preset serial -j $(JOBS)
	cd build/serial && $(TEST_ENV) ctest --output-on-failure -j $(JOBS) -E '^science\.'

bench: setup
	@cmake --preset bench >/dev/null
	@cmake --build --preset bench -j $(JOBS)
	OMP_PROC_BIND=false build/bench/bench/dem_bench --benchmark_counters_tabular=true

# AddressSanitizer + UBSan build and run of the whole test suite (scripts/asan.sh); a CI step.
asan: setup
	DEM_ASAN_JOBS=$(JOBS) scripts/asan.sh -j $(JOBS)

# The suite with DEM_PRECISION=float (forces, velocities, history in float; positions double).
# The studies' smoke tests (science.*) drive the binary through Python and need dem_figure: they
# run in the OpenMP and Serial suites; here only the physics and behaviour tests.
test-float: setup
	@cmake --preset float -DDEM_ENABLE_BENCH=OFF >/dev/null
	@cmake --build --preset float --target dem dem_tests -j $(JOBS)
	cd build/float && $(TEST_ENV) ctest --output-on-failure -j $(JOBS) -E '^science\.'

# The suite on Kokkos::Threads (plus Serial, the bitwise reference): the third backend. The studies'
# smoke tests (science.*: Python scripts driving the CLI, ~80 s of the suite's wall time) run in the
# OpenMP and Serial suites; here the physics, behaviour, CLI and Python tests (CI time, issue 15).
test-threads: setup-threads
	@cmake --preset threads -DDEM_ENABLE_BENCH=OFF >/dev/null
	@cmake --build --preset threads -j $(JOBS)
	cd build/threads && $(TEST_ENV) ctest --output-on-failure -j $(JOBS) -E '^science\.'

clean:
	rm -rf build
