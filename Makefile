# Two entry points for a fresh machine; both create .venv on first use (about 3-5 minutes).
#   make demo   set up, then run the main job (headless PyBullet)
#   make test   set up, then run the test suite
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin

.PHONY: setup demo test bench clean

$(BIN)/cip-tamp: pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install -q --upgrade pip
	# torch first and pinned: 2.13.0 is a CPU build; anything unpinned pulls a multi-GB CUDA wheel.
	$(BIN)/pip install -q torch==2.13.0
	$(BIN)/pip install -q -e ".[dev]"
	touch $(BIN)/cip-tamp

setup: $(BIN)/cip-tamp

demo: setup
	$(BIN)/cip-tamp demo --out out/demo

test: setup
	$(BIN)/pytest -q

bench: setup
	for b in world control motion grasps planning learning cli; do $(BIN)/cip-tamp bench $$b || exit 1; done

clean:
	rm -rf $(VENV) out
