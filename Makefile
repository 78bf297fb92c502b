# make       : set up .venv and run the main job (derive -> generate -> verify, with a summary)
# make test  : set up .venv, install the Debian tools the tests need, run the test suite
# make figures: the paper scenario with each law, into docs/figures/paper, the scenario suite into
#               docs/figures/suite, the servo-aware comparison into docs/figures/servo, and the 2995-run Monte Carlo
#               campaign into docs/figures/montecarlo (the README's figures)
# make bench  : tririse bench (installs SymForce, the '.[bench]' extra, into .venv, and Debian's Eigen first)
PYTHON ?= python3
VENV   := .venv
STAMP  := $(VENV)/.installed

.PHONY: run test figures bench system-deps clean FORCE
run: $(STAMP)
	$(VENV)/bin/tririse all

test: $(STAMP) system-deps
	$(VENV)/bin/pytest

figures: $(STAMP)
	$(VENV)/bin/tririse compare scenarios/paper.toml --out docs/figures/paper
	$(VENV)/bin/tririse suite --out docs/figures/suite
	$(VENV)/bin/tririse servo --out docs/figures/servo
	$(VENV)/bin/tririse montecarlo scenarios/paper.toml -n 2995 --out docs/figures/montecarlo

bench: $(STAMP)
	@sh .ci/system-deps bench
	$(VENV)/bin/pip install --quiet -e '.[bench]'
	$(VENV)/bin/tririse bench

system-deps:
	@sh .ci/system-deps

# The editable install is strict (setup.py: a tree of links), so a module or data file added, removed or renamed
# needs it again: the stamp also depends on the list of the package's files, rewritten only when it changes.
# The package's folders are pyproject.toml's package-dir, read from there.
PACKAGE_DIRS := $(shell sed -n 's/^"tririse[a-z.]*" = "\([a-z_]*\)"$$/\1/p' pyproject.toml)
$(VENV)/.files: FORCE
	@mkdir -p $(VENV)
	@find $(PACKAGE_DIRS) -type f ! -path '*/__pycache__/*' ! -name 'test_*' | LC_ALL=C sort > $@.new
	@cmp -s $@.new $@ && rm $@.new || mv $@.new $@

$(STAMP): pyproject.toml setup.py $(VENV)/.files
	$(PYTHON) -m venv $(VENV)
	$(VENV)/bin/pip install --quiet --upgrade pip
	$(VENV)/bin/pip install --quiet -e '.[test]'
	@touch $@

clean:
	rm -rf $(VENV) build results *.egg-info
