# The two commands of the README: `make run` (the seed case) and `make test` (the suite).
#
# Each step says what it does and how long it took. `make run` installs only what the
# seed case needs, runs it (its kernels compiled just in time, a few tens of seconds the
# first time), and only then builds what makes later runs start faster: the JIT warm-ups
# and the ahead-of-time kernels. `make test` adds the test tools.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
TOOLS  := $(VENV)/.test-tools
EXTRAS := .[test,cluster]
# the AOT kernel module is rebuilt whenever a numerics source changes (its name carries
# a digest of them: a stale one is never loaded, the JIT is used meanwhile)
AOT      := $(VENV)/.aot-kernels
NUMERICS := $(shell find engine/numerics -name '*.py' -not -path '*/__pycache__/*')

# $(call step,WHAT,COMMAND): say WHAT, run COMMAND, say how long it took
define step
	@printf '==> %s\n' $(1)
	@start=$$(date +%s%N); $(2) || exit $$?; \
	  end=$$(date +%s%N); ms=$$(( (end - start) / 1000000 )); \
	  printf '    done in %d.%01d s\n' $$((ms / 1000)) $$((ms % 1000 / 100))
endef

.PHONY: run test bench lint clean bytecode

$(STAMP): pyproject.toml
	$(call step,"creating the virtual environment $(VENV)",$(PYTHON) -m venv $(VENV))
	$(call step,"upgrading pip",$(BIN)/python -m pip install --quiet --upgrade pip)
	$(call step,"installing Ressort and its dependencies (numpy scipy h5py numba lark medcoupling) with pip: the longest step",$(BIN)/python -m pip install --quiet -e .)
	@touch $(STAMP)

# what `make test` and `make bench` need beyond a run: pytest, ruff, matplotlib, dask
$(TOOLS): $(STAMP)
	$(call step,"installing the test tools (pytest hypothesis ruff matplotlib distributed)",$(BIN)/python -m pip install --quiet -e '$(EXTRAS)')
	@touch $(TOOLS)

# JIT warm-ups, then ahead-of-time kernels (says so and leaves the JIT when it cannot)
$(AOT): $(STAMP) $(NUMERICS)
	$(call step,"compiling every time scheme (numba JIT warm-ups; cached for every run)",$(BIN)/python -m ressort.numerics.warm_up)
	$(call step,"building the ahead-of-time kernels (runs then start without numba; about 4 min)",$(BIN)/python -m ressort.numerics.aot_build)
	@touch $(AOT)

# Ressort's sources compiled to bytecode once (an editable install compiles nothing, and
# where PYTHONDONTWRITEBYTECODE is set, as in many containers, Python never keeps what
# it compiles: every process would compile them again, 0.4 s of each start); quick when
# up to date, and redone after each change of the sources
bytecode: $(STAMP)
	$(call step,"byte-compiling Ressort's sources (each process starts 0.4 s sooner)",$(BIN)/python -m compileall -q engine)

# the seed case first; what only makes later runs faster is built after it
run: $(STAMP) bytecode
	$(call step,"running the seed case decks/sdnd111a.export",$(BIN)/ressort run decks/sdnd111a.export)
	@$(MAKE) --no-print-directory $(AOT)

test: $(TOOLS) $(AOT) bytecode
	$(call step,"ruff",$(BIN)/ruff check engine tests bench docs)
	$(call step,"the test suite (pytest in two workers)",$(BIN)/python -m pytest -q)

bench: $(TOOLS) $(AOT) bytecode
	$(BIN)/python -m bench.run_all

clean:
	rm -rf $(VENV) build *.egg-info
