# fling: the two commands of the quick start are `make demo` and `make test`; both set everything up.
BUILD ?= build
JOBS ?= $(shell nproc)
DEMO_OUT ?= out/demo

.PHONY: all deps configure build build-demo demo test bench experiments install clean

all: build

deps:
	@bash scripts/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release > $(BUILD).configure.log 2>&1 || (cat $(BUILD).configure.log; exit 1)

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

# Only what the demo runs (the library, the CLI with the viewer): a new user's first result comes before the
# test suite and the benchmarks are compiled.
build-demo: configure
	@cmake --build $(BUILD) -j $(JOBS) --target fling_cli

# The default scene: the YuMi whips the paper's foam rod onto a target (Table I, rod whipping 1 target).
DEMO_SCENE ?= scenes/whip_1.json

demo: build-demo
	./$(BUILD)/fling solve $(DEMO_SCENE) --out $(DEMO_OUT)
	@echo "make demo: results in $(DEMO_OUT)/ — open $(DEMO_OUT)/index.html in a browser; summary.json, controls.csv, joint_trajectory.json, convergence.csv, mesh.pvd, robot.pvd"

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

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
	rm -rf $(BUILD) $(BUILD).configure.log
