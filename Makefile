# aerovib: `make demo` and `make test` are all the set-up a newcomer needs.
PYTHON   ?= python3
VENV     := .venv
BIN      := $(VENV)/bin
STAMP    := $(VENV)/.installed
CHROMIUM := /usr/bin/chromium
SITE     := docs/_build/html
# every optional extra of pyproject.toml (dev, parquet, ...), read from the file itself
EXTRAS   := $(shell $(PYTHON) -c "import tomllib; print(','.join(tomllib.load(open('pyproject.toml', 'rb'))['project'].get('optional-dependencies', {})))")

.PHONY: install browser demo test bench bench-quick verify lint format docs clean

install: $(STAMP)

# installed by uv, which resolves and downloads in parallel (pip spends most of a minute
# resolving the extras); pip where uv cannot be had. Compiled once here, on every core, but
# for the packages' own tests and the packages that neither the site nor the suite imports
# (pip, setuptools, jedi, prompt_toolkit): left to first use, the site's and the
# suite's processes, starting together, would each compile the same modules
$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	@if $(BIN)/python -m pip install --quiet uv; then \
	  echo "$(BIN)/uv pip install -e '.[$(EXTRAS)]'"; \
	  $(BIN)/uv pip install --quiet --python $(BIN)/python -e '.[$(EXTRAS)]'; \
	else \
	  echo "uv could not be installed: installing with pip"; \
	  $(BIN)/python -m pip install --quiet --no-compile --upgrade pip && \
	  $(BIN)/python -m pip install --quiet --no-compile -e '.[$(EXTRAS)]'; \
	fi
	$(BIN)/python -m compileall -q -j 0 -x '/tests?/|/site-packages/(pip|setuptools|jedi|prompt_toolkit)/' $(VENV)/lib src >/dev/null
	touch $(STAMP)

# Headless Chromium for the browser tests: Debian's package, installed where we may (root
# with apt-get). Elsewhere those tests are skipped with a line that says how to install it,
# and under CI (CI=true) they fail.
browser:
	@if [ ! -x $(CHROMIUM) ] && [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then \
	  echo "installing headless Chromium for the browser tests: apt-get install chromium"; \
	  (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null) \
	    || echo "could not install chromium: the browser tests will be skipped (failed under CI)"; \
	fi

demo: install
	$(CACHE) $(BIN)/aerovib run examples/goland_wing.toml --out out/demo
	@echo "report: out/demo/report.html"

# Python's bytecode cache on even where the shell turns it off (what the install did not
# compile, the packages' own tests and a changed source, is then compiled once, not by each of
# the suite's hundreds of processes)
CACHE   := PYTHONDONTWRITEBYTECODE=
# the tests' and the site's processes: one BLAS thread each (pytest-xdist and the site build
# already run a process per core; two BLAS threads in each make them wait on each other,
# several times slower on small matrices)
RUN_ENV := OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1 $(CACHE)

# Chromium's install (mostly download and unpacking) runs beside aerovib's install and the
# site's build, in a second job
test:
	@$(MAKE) --no-print-directory -j2 browser docs
	AEROVIB_SITE=$(SITE) $(RUN_ENV) $(BIN)/python -m pytest -q -n auto --dist loadgroup --durations=15

# every benchmark against its baseline (under 10 min on 2 quiet cores); bench-quick runs each
# at reduced sizes (under 2 min); with Python's bytecode cache on, as a user's Python has it
# (bench_startup does not time the first start-up of each command, which compiles)
bench: install
	$(CACHE) $(BIN)/python benchmarks/run.py

bench-quick: install
	$(CACHE) $(BIN)/python benchmarks/run.py --quick

verify: install
	$(BIN)/python -m aerovib.verification --write docs/verification.md

# the Python that ruff lints and formats
PY_SOURCES := src tests benchmarks docs/conf.py docs/_ext

lint: install
	$(BIN)/ruff check $(PY_SOURCES)
	$(BIN)/ruff format --check $(PY_SOURCES)

format: install
	$(BIN)/ruff format $(PY_SOURCES)
	$(BIN)/ruff check --fix $(PY_SOURCES)

# the documentation site (docs/_build/html): Sphinx with warnings as errors; its examples and
# notebooks run again when aerovib's sources change (`make test` builds it first, and its
# tests check the pages built here)
docs: install
	$(BIN)/python -m aerovib.model.docs > docs/model-reference.md
	@mkdir -p docs/_build
	@$(RUN_ENV) $(BIN)/sphinx-build -W --keep-going -q -j auto -b html docs $(SITE) 2> docs/_build/sphinx.log; \
	  status=$$?; grep -v '^\[IPKernelApp\]' docs/_build/sphinx.log >&2; \
	  echo $$status > docs/_build/sphinx.status; exit $$status
	@echo "site: $(SITE)/index.html"

clean:
	rm -rf $(VENV) out .pytest_cache build dist
