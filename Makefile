# fling: the two commands of the quick start are `make demo` and `make test`; both set everything up.
BUILD ?= build
JOBS ?= $(shell nproc)
DEMO_OUT ?= out/demo

.PHONY: all deps configure build build-demo demo test test-baseline sanitize-build sanitize sanitize-ci fuzz bench experiments install clean

all: build

deps:
	@bash scripts/install-deps.sh

# ARCH: the instruction set (CMake FLING_ARCH): empty keeps the portable default (x86-64-v3: AVX2 + FMA) or
# what the build folder was configured with; ARCH=native for this machine's own (faster dense products, but
# binaries and installed packages then run only on CPUs like it).
ARCH ?=
configure: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(if $(ARCH),-DFLING_ARCH=$(ARCH)) > $(BUILD).configure.log 2>&1 || (cat $(BUILD).configure.log; exit 1)

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

# Only what the demo runs (the library, the CLI with the viewer): a new user's first result comes before the
# test suite and the benchmarks are compiled.
build-demo: configure
	@cmake --build $(BUILD) -j $(JOBS) --target fling_cli

# The default scene: the YuMi whips the paper's foam rod onto a target (Table I, rod whipping 1 target), solved
# as a robot gets it: smooth joint motion (knots every 25 ms), h halved until the plan holds at h/2 within 1 mm,
# exported at the robot's rate.
DEMO_SCENE ?= scenes/whip_1.json
DEMO_ARGS ?= --knot-spacing 0.025 --accuracy 0.001

demo: build-demo
	./$(BUILD)/fling solve $(DEMO_SCENE) $(DEMO_ARGS) --out $(DEMO_OUT)
	@echo "make demo: results in $(DEMO_OUT)/ — open $(DEMO_OUT)/index.html in a browser; the robot takes $(DEMO_OUT)/joint_trajectory.json (positions, velocities, accelerations at 400 Hz); summary.json, controls.csv, convergence.csv, mesh.pvd, robot.pvd"

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

# The test suite in a second floating-point configuration (CI runs it after `make test`): SSE2 without FMA
# (-march=x86-64), two doubles per instruction and separately rounded products where the default build has
# four and fused multiply-adds. What passes in both does not hang on one CPU's round-off (docs/reliability.md).
BASELINE_BUILD ?= build-baseline
test-baseline: deps
	@cmake -S . -B $(BASELINE_BUILD) -DCMAKE_BUILD_TYPE=Release -DFLING_ARCH=x86-64 -DFLING_BUILD_BENCH=OFF \
	  -DFLING_BUILD_VIEWER=OFF -DFLING_BUILD_PYTHON=OFF > $(BASELINE_BUILD).configure.log 2>&1 \
	  || (cat $(BASELINE_BUILD).configure.log; exit 1)
	@cmake --build $(BASELINE_BUILD) -j $(JOBS)
	ctest --test-dir $(BASELINE_BUILD) --output-on-failure -j $(JOBS)

# The whole test suite built with AddressSanitizer + UndefinedBehaviorSanitizer (g++, -O1, asserts on) in its
# own build folder; benchmarks, the browser viewer and the Python module off. SANITIZE_TESTS (a regex on the
# paths under tests/) compiles only some of the test sources; empty: all (docs/reliability.md has the timings).
SANITIZE_BUILD ?= build-sanitize
SANITIZE_TESTS ?=
SANITIZE_FLAGS = -O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=undefined
# install_consumer links an unsanitized project against the sanitized libraries: not meaningful here.
SANITIZE_CTEST_ARGS ?= -E install_consumer
sanitize-build: deps
	@cmake -S . -B $(SANITIZE_BUILD) -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="$(SANITIZE_FLAGS)" \
	  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" \
	  -DFLING_BUILD_BENCH=OFF -DFLING_BUILD_VIEWER=OFF -DFLING_BUILD_PYTHON=OFF -DFLING_TEST_SOURCES_REGEX='$(SANITIZE_TESTS)' \
	  $(CMAKE_ARGS) > $(SANITIZE_BUILD).configure.log 2>&1 \
	  || (cat $(SANITIZE_BUILD).configure.log; exit 1)
	@cmake --build $(SANITIZE_BUILD) -j $(JOBS)

sanitize: sanitize-build
	ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1 \
	  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  LSAN_OPTIONS=suppressions=$(CURDIR)/scripts/lsan.supp \
	  ctest --test-dir $(SANITIZE_BUILD) --output-on-failure -j $(JOBS) $(SANITIZE_CTEST_ARGS)

# CI's share of it (.ci/run, after make test; the whole sanitized build alone is ~37 CPU minutes, more than CI
# has): the same build in build-sanitize-ci/ with the input-facing tests only: the readers and their limits
# (core, mesh, io/csv, URDF, scene JSON), the CLI's error paths, the derivative checks of the energies, the
# kinematics and the control derivatives, small physics scenes, and the corpora replays (always built).
SANITIZE_CI_TESTS = ^(core/|mesh/|io/(csv|robot_frames_csv|c3d|encoder_log)_|robot/(urdf_|robot_model_|kinematics_derivatives_)|scene/(scene|scene_input_limits|objective_spec)_test|apps/check_input_|physics/|sim/control_derivatives_|validation/(free_fall|momentum|pendulum_period)_)
sanitize-ci:
	@$(MAKE) --no-print-directory sanitize SANITIZE_BUILD=build-sanitize-ci SANITIZE_TESTS='$(SANITIZE_CI_TESTS)'

# The fuzz targets (fuzz/, libFuzzer with clang-14, ASan + UBSan) in their own build folder, each run for
# FUZZ_SECONDS from its committed seeds (fuzz/run.sh; FUZZ_TARGETS="msh urdf" for a subset; FUZZ_RUNS=N to stop
# each after N inputs instead).
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 60
FUZZ_RUNS ?=
FUZZ_TARGETS ?= scene_json msh tetgen urdf controls_csv c3d
FUZZ_FLAGS = -O1 -g -fno-omit-frame-pointer -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
fuzz: deps
	@cmake -S . -B $(FUZZ_BUILD) -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
	  -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="$(FUZZ_FLAGS)" -DFLING_BUILD_FUZZ=ON -DFLING_BUILD_TESTS=OFF \
	  -DFLING_BUILD_BENCH=OFF -DFLING_BUILD_VIEWER=OFF -DFLING_BUILD_PYTHON=OFF -DFLING_WITH_IPOPT=OFF $(CMAKE_ARGS) \
	  > $(FUZZ_BUILD).configure.log 2>&1 || (cat $(FUZZ_BUILD).configure.log; exit 1)
	@cmake --build $(FUZZ_BUILD) -j $(JOBS) --target $(addprefix fuzz_,$(FUZZ_TARGETS))
	@FUZZ_RUNS=$(FUZZ_RUNS) bash fuzz/run.sh $(FUZZ_BUILD) $(FUZZ_SECONDS) $(FUZZ_TARGETS)

bench: build
	@bash bench/run.sh $(BUILD)

# Every Table I scene with Newton and DDP, the pendulums with Ipopt too: the table of docs/experiments.md
# (long: about two hours on 2 cores, most of it DDP on the two-arm cloths, ~10 CPU s per iteration;
# SCENES=a,b for a subset).
experiments: build
	python3 scripts/experiments.py $(BUILD) out/experiments --solvers newton,ddp,ipopt $(if $(SCENES),--scenes $(SCENES))

# Headers, libraries, the CLI, the Python package, scenes and a CMake package (find_package(fling)) under PREFIX.
PREFIX ?= /usr/local
install: build
	cmake --install $(BUILD) --prefix $(PREFIX)
	@bash scripts/python-path.sh $(PREFIX)

clean:
	rm -rf $(BUILD) $(BUILD).configure.log $(BASELINE_BUILD) $(BASELINE_BUILD).configure.log $(SANITIZE_BUILD) $(SANITIZE_BUILD).configure.log build-sanitize-ci build-sanitize-ci.configure.log $(FUZZ_BUILD) $(FUZZ_BUILD).configure.log
