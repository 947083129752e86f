# The two commands of the README's quick start, and what they need.
#   make demo   installs into .venv, stores the bundled blocksworld example
#               in a KB and compiles it back to PDDL under out/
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

demo: install
	$(BIN)/owl2pddl import examples/blocksworld/domain.pddl \
	    examples/blocksworld/p01.pddl examples/blocksworld/p02.pddl \
	    --kb out/kb.ttl --replace \
	    --description "A robot arm stacks and unstacks blocks on a table."
	$(BIN)/owl2pddl compile --kb out/kb.ttl --domain blocksworld --problem p01 -o out
	cat out/domain.pddl out/problem.pddl

# pytest's exit code 5 means no test ran: a failure, never a pass.
test: install
	$(BIN)/python -m pytest $(PYTEST_ARGS); rc=$$?; \
	if [ $$rc -eq 5 ]; then echo "make test: no tests ran"; exit 1; fi; exit $$rc

bench: install
	$(BIN)/python benchmarks/bench_compiler.py

clean:
	rm -rf $(VENV) out .pytest_cache .hypothesis
