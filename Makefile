# graspopt: two commands on a fresh clone, `make demo` and `make test`.
# Each creates .venv from nothing and installs exactly the versions in requirements/lock.txt (every extra,
# the build tools, with hashes), then graspopt itself without dependencies: a fresh clone gets the versions
# the suite passed with. `make lock` re-resolves the lock after a change of pyproject.toml (keeping the other
# pins; `make lock UPGRADE=1` takes the newest allowed versions of everything); `make test-latest` runs the
# suite in .venv-latest on the newest versions pyproject.toml allows, so drift shows as a failing target.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed
LOCK   := requirements/lock.txt
UV_VERSION := 0.13.15
LATEST := .venv-latest
# Two workers (pytest-xdist) for the two cores; a module's tests stay on one worker, so its cached fixtures run once.
XDIST  := -n 2 --dist loadfile

.PHONY: demo test bench lint slow lock test-latest clean

$(STAMP): $(LOCK) pyproject.toml setup.py $(wildcard graspopt/_socp_c/*.c graspopt/_socp_c/*.h)
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet -r $(LOCK)
	$(PY) -m pip install --quiet --no-deps --no-build-isolation -e .
	$(PY) -m pip check
	touch $(STAMP)

demo: $(STAMP)
	$(VENV)/bin/graspopt demo --out demo-output

test: $(STAMP)
	$(PY) -m pytest -q $(XDIST)

slow: $(STAMP)
	$(PY) -m pytest -q -m slow $(XDIST)

bench: $(STAMP)
	$(VENV)/bin/graspopt bench

lint: $(STAMP)
	$(VENV)/bin/ruff check graspopt tests examples
	$(VENV)/bin/ruff format --check graspopt tests examples

# uv (pinned) resolves from PyPI for the venv's interpreter (its exact version: some releases need 3.11.5+),
# re-reading the index (--refresh); pip then installs the lock with its usual configuration.
lock:
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet uv==$(UV_VERSION)
	$(VENV)/bin/uv pip compile pyproject.toml requirements/build.in --all-extras --generate-hashes \
		--python $(PY) --refresh --custom-compile-command "make lock" \
		$(if $(UPGRADE),--upgrade) --quiet -o $(LOCK)

# The newest versions pyproject.toml allows (pip's resolver, eager upgrades): the drift check.
test-latest:
	test -x $(LATEST)/bin/python || $(PYTHON) -m venv $(LATEST)
	$(LATEST)/bin/python -m pip install --quiet --upgrade pip setuptools wheel
	$(LATEST)/bin/python -m pip install --quiet --upgrade --upgrade-strategy eager -e '.[dev]'
	$(LATEST)/bin/python -m pip check
	$(LATEST)/bin/python -m pip freeze --exclude-editable > $(LATEST)/freeze.txt
	$(LATEST)/bin/python -m pytest -q $(XDIST)

clean:
	rm -rf $(VENV) $(LATEST) build *.egg-info demo-output
