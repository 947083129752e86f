# The two commands of the README's quick start, and what they need.
#   make demo   installs into .venv, then runs the main job: a generated
#               pybullet scene (image + instruction) -> domain -> prompt ->
#               problem (offline backend) -> checks -> plan -> execution, in out/
#   make test   installs into .venv and runs the test suite
PYTHON ?= python3
VENV   ?= .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: install demo test bench clean

install: $(STAMP)

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	# torch first and pinned: this build is the CPU one (an unpinned torch
	# may pull a multi-gigabyte CUDA build); sentence-transformers then
	# finds it satisfied.
	$(BIN)/python -m pip install --quiet torch==2.13.0
	$(BIN)/python -m pip install --quiet -e '.[test]'
	@! $(BIN)/python -m pip list 2>/dev/null | grep -qi '^nvidia-' || \
	    echo "make install: note: pip fetched CUDA packages (a GPU build of torch)"
	touch $(STAMP)

DEMO_SCENE ?= --domain object-arrangement --variant plain --seed 7

demo: install
	$(BIN)/owl2pddl scene $(DEMO_SCENE) -o out/scene
	$(BIN)/owl2pddl run --scene out/scene -o out/run --gif out/run/execution.gif
	@echo "make demo: the instruction was: $$(cat out/scene/instruction.txt)"
	@echo "make demo: prompt, reply, problem, plan, execution.json and execution.gif are in out/run/"

# pytest's exit code 5 means no test ran: a failure, never a pass.
test: install
	$(BIN)/python -m pytest $(PYTEST_ARGS); rc=$$?; \
	if [ $$rc -eq 5 ]; then echo "make test: no tests ran"; exit 1; fi; exit $$rc

bench: install
	for script in benchmarks/bench_*.py; do $(BIN)/python $$script || exit 1; done

clean:
	rm -rf $(VENV) out .pytest_cache .hypothesis
