# graspopt: two commands on a fresh clone, `make demo` and `make test`.
# Each creates .venv from nothing and installs the project with its dev extra.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed

.PHONY: demo test bench lint slow clean

$(STAMP): pyproject.toml setup.py $(wildcard graspopt/_socp_c/*.c graspopt/_socp_c/*.h)
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[dev]'
	touch $(STAMP)

demo: $(STAMP)
	$(VENV)/bin/graspopt demo --out demo-output

test: $(STAMP)
	$(PY) -m pytest -q

slow: $(STAMP)
	$(PY) -m pip install --quiet -e '.[dev,validation]'
	$(PY) -m pytest -q -m slow

bench: $(STAMP)
	$(VENV)/bin/graspopt bench

lint: $(STAMP)
	$(VENV)/bin/ruff check graspopt tests examples
	$(VENV)/bin/ruff format --check graspopt tests examples

clean:
	rm -rf $(VENV) build *.egg-info demo-output
