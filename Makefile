# mobile-pointer: two commands on a fresh machine with Python 3 and make.
#   make run    the paper's scenario end to end (figures, CSV, JSON, animation)
#   make test   lint (ruff, import layers, mypy) + the whole test suite
# Also: make test-quick (without the studies marked slow), make lint, and
# make docs (the documentation site in site/, mkdocs build --strict).
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: run test test-quick lint docs clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e ".[all,test,docs]"
	touch $(STAMP)

run: $(STAMP)
	$(BIN)/mobile-pointer simulate --out results

lint: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .
	$(BIN)/lint-imports
	$(BIN)/mypy

test: lint
	$(BIN)/python -m pytest

# The inner loop: everything but the studies marked slow (they run in CI).
test-quick: lint
	$(BIN)/python -m pytest -m "not slow"

# The documentation site: any warning (a broken link or reference) fails it.
docs: $(STAMP)
	$(BIN)/mkdocs build --strict --site-dir site

clean:
	rm -rf $(VENV) results site .pytest_cache .ruff_cache .hypothesis
