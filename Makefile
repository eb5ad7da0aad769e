# irw-symbolic — every target creates the virtual environment first when it is missing.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: install test lint reproduce notebooks clean

$(STAMP): pyproject.toml
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --disable-pip-version-check --upgrade pip
	$(BIN)/python -m pip install --quiet --disable-pip-version-check -e '.[dev]'
	@touch $(STAMP)

install: $(STAMP)            ## create .venv and install the project with its extras

lint: $(STAMP)               ## ruff, configured in pyproject.toml
	$(BIN)/ruff check .

test: $(STAMP) lint          ## the whole test suite, notebooks included
	$(BIN)/python -m pytest

reproduce: $(STAMP)          ## the main job: derive both models, check them against the paper
	$(BIN)/irw check

notebooks: $(STAMP)          ## execute every notebook in notebooks/ in place
	$(BIN)/python -m irw_symbolic.notebook_runner notebooks/*.ipynb

clean:
	rm -rf $(VENV) .pytest_cache .ruff_cache build *.egg-info
