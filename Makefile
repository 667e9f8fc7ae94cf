# structura: set-up, demo and tests on a fresh Debian machine.
#   make demo   # runs the main job on a bundled fixture
#   make test   # runs every test
# Both install the missing system packages first (with sudo when not root).

SHELL := /bin/bash
CARGO ?= cargo
# System packages the build and the tests need: Cbc for face selection,
# pkg-config to find it, m4 for building GMP (gmp-mpfr-sys), and CGAL with
# g++ for the cross-check tests (tests/cgal/).
APT_PACKAGES := coinor-libcbc-dev pkg-config m4 g++ libcgal-dev libgmp-dev libmpfr-dev
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)
DEMO_INPUT := fixtures/noisy-gable.off
DEMO_OUTPUT := target/demo/noisy-gable.obj
# The Python bindings' test environment (python/requirements-test.txt).
PYTHON ?= python3
PY_VENV := target/python-venv
PY_WHEEL := target/python-wheel

.PHONY: deps demo test test-long python-test wheel fuzz-corpus fixtures reference bench clean

deps:
	@command -v $(CARGO) >/dev/null || { echo "cargo not found: install Rust (https://rustup.rs) first" >&2; exit 1; }
	@missing=""; for p in $(APT_PACKAGES); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  echo "installing:$$missing"; \
	  $(SUDO) apt-get update -qq && DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq $$missing; \
	fi

# Simplifies a dense, noisy, open-bottomed house (made by the generator) and
# reports on the result.
demo: deps
	mkdir -p target/demo
	$(CARGO) run --release --quiet -- simplify $(DEMO_INPUT) -o $(DEMO_OUTPUT) --report target/demo/report.json
	$(CARGO) run --release --quiet -- info $(DEMO_OUTPUT)

# --all-features runs the kernel's tests on both exact backends (rug and
# num-rational) and compares them; the third line checks the pure-Rust
# build: its kernel and its whole pipeline (selection and output included)
# against the reference results, which the first line checks with rug;
# the next two fail on any rustdoc warning (broken links) in the default
# and the pure-Rust builds; the last builds the Python module and runs its
# tests, the Dask one included (python-test, below). Where the time goes:
# docs/benchmarks.md, "The time of make test".
# Incremental compilation slows a cold build (what CI runs; measured in
# docs/benchmarks.md): off unless the environment says otherwise
# (CARGO_INCREMENTAL=1 make test keeps it for reruns after small changes).
test: export CARGO_INCREMENTAL ?= 0
test: deps
	$(CARGO) test --all-targets --all-features
	$(CARGO) test --doc --all-features
	$(CARGO) test --no-default-features --features num-rational --test exact_kernel --test reference
	RUSTDOCFLAGS="-D warnings" $(CARGO) doc --no-deps
	RUSTDOCFLAGS="-D warnings" $(CARGO) doc --no-deps --no-default-features --features num-rational
	$(MAKE) --no-print-directory python-test

# The property tests of simplify with many random cases, and the hostile
# sweep with 1,500 inputs (docs/robustness.md).
test-long: deps
	PROPTEST_CASES=256 $(CARGO) test --release --features testing --test simplify_properties -- --nocapture
	STRUCTURA_HOSTILE_INPUTS=1500 $(CARGO) test --release --test suite -- hostile --nocapture

# The Python bindings (python/): builds the module with maturin (in the
# dev profile, with debug assertions, on the dependencies `cargo test`
# built), installs it into a venv of the pinned test tools, and runs pytest. STRUCTURA_BIN is the CLI the tests compare with
# (simplify, batch), built from the same tree as `cargo test` builds it (a
# no-op after the first line of `make test`). The wheel links the system's
# Cbc (--auditwheel skip): bundling it is for wheels that leave the machine
# (python/README.md).
python-test: deps $(PY_VENV)/.installed
	$(CARGO) test --all-features --no-run --quiet --test suite
	rm -rf $(PY_WHEEL)
	PATH="$(CURDIR)/$(PY_VENV)/bin:$$PATH" maturin build --quiet --auditwheel skip \
	  -m python/Cargo.toml -o $(PY_WHEEL)
	$(PY_VENV)/bin/pip install --quiet --force-reinstall --no-deps $(PY_WHEEL)/*.whl
	STRUCTURA_BIN="$(CURDIR)/target/debug/structura" timeout 900 $(PY_VENV)/bin/python -m pytest -q python/tests

# A wheel for other machines (python/README.md): release build, Cbc and
# its libraries bundled by maturin's repair (patchelf from the venv),
# into target/wheels. It builds in a cargo target directory of its own,
# target/wheel-build: the repair patches the cargo artifact in place
# (NEEDED and RPATH of lib_structura.so pointing at structura.libs/),
# and a patched artifact shared with python-test's build made the next
# wheel of python-test fail to import (issue 33).
wheel: deps $(PY_VENV)/.installed
	PATH="$(CURDIR)/$(PY_VENV)/bin:$$PATH" maturin build --release \
	  -m python/Cargo.toml --target-dir target/wheel-build -o target/wheels

# The venv, remade when the pins change. Debian's python3 makes venvs only
# with python3-venv, installed when making one fails.
$(PY_VENV)/.installed: python/requirements-test.txt
	@rm -rf $(PY_VENV)
	@command -v $(PYTHON) >/dev/null || { \
	  echo "installing: python3 python3-venv"; \
	  $(SUDO) apt-get update -qq && DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq python3 python3-venv; }
	@$(PYTHON) -m venv $(PY_VENV) 2>/dev/null || { \
	  rm -rf $(PY_VENV); echo "installing: python3-venv"; \
	  $(SUDO) apt-get update -qq && DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq python3-venv && \
	  $(PYTHON) -m venv $(PY_VENV); }
	$(PY_VENV)/bin/pip install --quiet --disable-pip-version-check -r python/requirements-test.txt
	touch $@

# Regenerates the fuzz corpus, fuzz/corpus/ (tests/fuzz_corpus.rs).
fuzz-corpus:
	STRUCTURA_BLESS=1 $(CARGO) test --test suite fuzz_corpus::bless

# Regenerates fixtures/ from the code that builds them (tests/fixtures.rs).
fixtures:
	STRUCTURA_BLESS=1 $(CARGO) test --test suite fixtures::

# Regenerates fixtures/reference/ (docs/reference.md): the exact scaffold,
# candidates, selection and output of the reference inputs. Both exact
# backends must give the same text, so the check runs with both.
reference: deps
	STRUCTURA_BLESS=1 $(CARGO) test --all-features --test reference

# Measures the whole pipeline (real meshes, generator buildings, a scaling
# series up to 1M faces; 5 runs each, each in a fresh process) and writes
# docs/results.md. Takes several minutes.
bench: deps
	$(CARGO) build --release --quiet
	./target/release/structura bench --runs 5 -o docs/results.md

clean:
	$(CARGO) clean
