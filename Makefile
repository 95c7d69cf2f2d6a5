# wmr-interp — `make book` and `make test` are the two entry points (see README.md).
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed
# Every command that computes runs at the numeric pin (wmrcore/numerics.py: numpy's AVX2
# loops and OpenBLAS's Haswell kernel on any x86-64 CPU with AVX2 or better, so the results
# are the same bits on every such machine); WMR_NATIVE_SIMD=1 opts out.
PINNED := $(PY) -m wmrcore.numerics exec --

.PHONY: setup book book-full test check lint clean

# Re-installs only when environment.txt or pyproject.toml is newer than the stamp.
$(STAMP): environment.txt pyproject.toml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -r environment.txt
	$(PY) -m pip install --no-deps --no-build-isolation -e .
	touch $@

setup: $(STAMP)

# Every notebook executed by papermill as a doit task (only those whose inputs changed),
# then the Jupyter Book build.
book: setup
	$(PINNED) $(PY) -m wmrcore reproduce

# The full-size studies (notebooks/params/*.full.yaml) recomputed into data/results/full/,
# one at a time and niced, then the book (which shows them where they exist).
book-full: setup
	$(PINNED) nice -n 10 $(PY) -m wmrcore.pipeline.full
	$(PINNED) $(PY) -m wmrcore reproduce

# The test suite never writes the tracked tree: it builds and checks the book in a scratch
# copy (tests/conftest.py); the last test asserts `git status` is unchanged.
test: setup
	$(PINNED) $(PY) -m pytest -q

# Re-execute every notebook in a scratch copy and compare with data/results (exit 1 on any
# disagreement; the table goes to book/generated/reproducibility_check.md).
check: setup
	$(PINNED) $(PY) -m wmrcore reproduce --check

lint: setup
	$(VENV)/bin/ruff check .

clean:
	rm -rf _build
