# fling: the two commands of the quick start are `make demo` and `make test`; both set everything up.
BUILD ?= build
JOBS ?= $(shell nproc)
DEMO_OUT ?= out/demo

.PHONY: all deps configure build demo test bench experiments clean

all: build

deps:
	@bash scripts/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release > $(BUILD).configure.log 2>&1 || (cat $(BUILD).configure.log; exit 1)

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

# The default scene: the YuMi whips the paper's foam rod onto a target (Table I, rod whipping 1 target).
DEMO_SCENE ?= scenes/whip_1.json

demo: build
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

clean:
	rm -rf $(BUILD) $(BUILD).configure.log
