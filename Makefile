# The two commands of the README: `make run` (the seed case) and `make test` (the suite).
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: run test bench lint clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test]'
	$(BIN)/python -m engine.numerics.kernel
	$(BIN)/python -m engine.numerics.schemes.driver
	touch $(STAMP)

run: $(STAMP)
	$(BIN)/ressort run decks/sdnd111a.export

test: $(STAMP)
	$(BIN)/ruff check engine tests bench
	$(BIN)/python -m pytest -q

bench: $(STAMP)
	$(BIN)/python bench/run_all.py

clean:
	rm -rf $(VENV) build *.egg-info
