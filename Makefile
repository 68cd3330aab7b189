# The two commands of the README: `make run` (the seed case) and `make test` (the suite).
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
# the AOT kernel module is rebuilt whenever a numerics source changes (its name carries
# a digest of them: a stale one is never loaded, the JIT is used meanwhile)
AOT      := $(VENV)/.aot-kernels
NUMERICS := $(shell find engine/numerics -name '*.py' -not -path '*/__pycache__/*')

.PHONY: run test bench lint clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test,cluster]'
	$(BIN)/python -m ressort.numerics.warm_up
	touch $(STAMP)

# ahead-of-time kernels after the warm-ups (says so and leaves the JIT when it cannot)
$(AOT): $(STAMP) $(NUMERICS)
	$(BIN)/python -m ressort.numerics.aot_build
	touch $(AOT)

run: $(AOT)
	$(BIN)/ressort run decks/sdnd111a.export

test: $(AOT)
	$(BIN)/ruff check engine tests bench docs
	$(BIN)/python -m pytest -q

bench: $(AOT)
	$(BIN)/python -m bench.run_all

clean:
	rm -rf $(VENV) build *.egg-info
