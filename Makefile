# The README's two commands: `make demo` and `make test`. Both install missing
# Debian packages (apt-get, as root or with sudo), create .venv and build the
# package into it; a second run reuses the builds.

PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
JOBS ?= $(shell nproc)
DEBIAN_PACKAGES := g++ make cmake pkg-config python3-venv python3-dev \
  libeigen3-dev libompl-dev libfcl-dev libboost-serialization-dev \
  libboost-filesystem-dev libboost-system-dev libgtest-dev libbenchmark-dev \
  nlohmann-json3-dev liburdfdom-dev libqhull-dev ninja-build
SOURCES := $(shell find cpp python -type f -not -name '*.pyc') CMakeLists.txt pyproject.toml
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

.PHONY: all deps test-deps install ctest pytest docs typecheck stubs test sanitize tsan demo bench clean

all: install

# Installs the Debian packages of $(1) that are missing.
define apt_install
	@missing=$$(for p in $(1); do \
	  dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q 'install ok installed' || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "Installing Debian packages:" $$missing; \
	  $(SUDO) apt-get update -qq && DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq $$missing; \
	fi
endef

deps: $(VENV)/.deps
$(VENV)/.deps:
	$(call apt_install,$(DEBIAN_PACKAGES))
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q "scikit-build-core>=0.8" pybind11==3.1.0 numpy matplotlib tqdm dask distributed pyarrow \
	  toppra "mujoco>=3.3,<4" viser example-robot-data
	touch $@

# Test-only: the oracles (Pinocchio, MuJoCo; MuJoCo 4's wheel is a shell around
# separate mujoco-core/studio wheels, so 3.x), the test runners, Chromium,
# whose headless screenshots check the viewer, and the docs' tools (Sphinx,
# MyST, Breathe, Doxygen: make test builds the site). TOPP-RA, MuJoCo, viser
# and example-robot-data (the satellite's Panda) are also the [sim], [viewer]
# and [robots] extras, which deps installs for the docs' examples.
test-deps: $(VENV)/.test-deps
$(VENV)/.test-deps: $(VENV)/.deps
	$(call apt_install,chromium doxygen)
	$(PY) -m pip install -q pytest pytest-xdist scipy hypothesis pin sphinx myst-parser breathe furo mypy==2.4.1 \
	  pybind11-stubgen==3.0.0
	touch $@

# One Release build serves the package and the C++ tests: make ctest adds the
# tests to the build pip made, so the core compiles once, not twice.
BUILD := build/release
install: $(VENV)/.installed
$(VENV)/.installed: $(VENV)/.deps $(SOURCES)
	$(PY) -m pip install -q --no-build-isolation --no-deps -Cbuild-dir=$(BUILD) \
	  -Ccmake.define.CMAKE_BUILD_PARALLEL_LEVEL=$(JOBS) .
	touch $@

ctest: install
	cmake -S . -B $(BUILD) -DZPM_BUILD_TESTS=ON
	cmake --build $(BUILD) -j $(JOBS)
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# The tests in parallel (pytest-xdist), then the few that time themselves alone.
pytest: install $(VENV)/.test-deps
	$(PY) -m pytest -q -n $(JOBS) --dist loadgroup -m "not timing"
	$(PY) -m pytest -q -m timing

# The documentation site (docs/, Sphinx and MyST; the C++ API through Doxygen's
# XML and Breathe) into build/docs/html, warnings as errors. Its examples run
# as tests in make pytest (tests/python/test_docs.py).
docs: install $(VENV)/.test-deps
	mkdir -p build/docs && cd docs && doxygen Doxyfile
	$(PY) -m sphinx -E -W --keep-going -q -b html docs build/docs/html

# Types: mypy on the package, against the compiled module's committed stubs
# (python/zpm/_core.pyi, PEP 561); make stubs rewrites them from the built
# module, and tests/python/test_stubs.py fails when they are stale. pybind11,
# pybind11-stubgen and mypy are pinned (deps, test-deps): their versions shape
# the stubs and the verdict.
typecheck: install $(VENV)/.test-deps
	$(VENV)/bin/mypy

stubs: install $(VENV)/.test-deps
	$(VENV)/bin/pybind11-stubgen zpm._core -o build/stubs && cp build/stubs/zpm/_core.pyi python/zpm/_core.pyi

test: ctest pytest docs typecheck sanitize tsan

# AddressSanitizer + UndefinedBehaviorSanitizer: the C++ tests, then a Python
# smoke run against a sanitized zpm._core. Python itself is not instrumented,
# so libasan is preloaded, with libstdc++ (ASan's __cxa_throw interceptor
# needs it loaded first); leak checking is off there, CPython keeps objects at
# exit. -O1 -g1: AddressSanitizer's advice, with line tables for its stack
# traces, and a faster build than -O2 -g.
# Not sanitized: the bench and examples, and five slow tests: the connector's
# statistics over 16, 20 and 40 random pairs, through the paths its other
# tests take once, the hop test, whose time goes to its own Euler reference,
# not to the planner, and the 3D plan among obstacles (117 s sanitized), whose
# code paths the other spatial planning and collision tests take.
SANITIZE_SKIP := bench|example|ConnectsRandomPairs|AbandonsCurvesThatCollide|AbandonsSolvesThatStall|HopModeTakesTheHop|AmongObstacles
SAN_ENV := ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# Ninja, not make: it compiles the tests' and the bindings' objects beside the
# core's, where make builds one target after another.
sanitize: $(VENV)/.deps
	grep -qs 'CMAKE_GENERATOR:INTERNAL=Ninja' build/sanitize/CMakeCache.txt || rm -rf build/sanitize
	cmake -S . -B build/sanitize -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
	  -DZPM_SANITIZE=ON -DZPM_BUILD_TESTS=ON \
	  -DZPM_BUILD_PYTHON=ON -DPython_EXECUTABLE=$(abspath $(PY)) \
	  -Dpybind11_DIR=$$($(PY) -m pybind11 --cmakedir)
	cmake --build build/sanitize -j $(JOBS) --target zpm_tests zpm_allocation_tests zpm_thread_tests _core  # not the bench or examples
	cd build/sanitize && $(SAN_ENV) ctest --output-on-failure -j $(JOBS) -E '$(SANITIZE_SKIP)'
	rm -rf build/sanitize/python && mkdir -p build/sanitize/python && cp -r python/zpm build/sanitize/python/ && \
	  cp build/sanitize/_core*.so build/sanitize/python/zpm/
	ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  LD_PRELOAD="$$(g++ -print-file-name=libasan.so) $$(g++ -print-file-name=libstdc++.so)" \
	  PYTHONPATH=build/sanitize/python $(PY) tests/sanitize_smoke.py

# ThreadSanitizer: the C++ thread tests (several threads planning on shared
# models and worlds, a callback model), then tests/tsan_smoke.py, the
# same through the bindings (a CustomChain's Python callback, the spatial
# bindings), against a TSan-built zpm._core with libtsan preloaded.
tsan: $(VENV)/.test-deps
	grep -qs 'CMAKE_GENERATOR:INTERNAL=Ninja' build/tsan/CMakeCache.txt || rm -rf build/tsan
	cmake -S . -B build/tsan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
	  -DZPM_TSAN=ON -DZPM_BUILD_TESTS=ON -DZPM_BUILD_PYTHON=ON -DPython_EXECUTABLE=$(abspath $(PY)) \
	  -Dpybind11_DIR=$$($(PY) -m pybind11 --cmakedir)
	cmake --build build/tsan -j $(JOBS) --target zpm_thread_tests _core
	TSAN_OPTIONS=halt_on_error=1 build/tsan/zpm_thread_tests
	rm -rf build/tsan/python && mkdir -p build/tsan/python && cp -r python/zpm build/tsan/python/ && \
	  cp build/tsan/_core*.so build/tsan/python/zpm/
	TSAN_OPTIONS=halt_on_error=1 LD_PRELOAD="$$(g++ -print-file-name=libtsan.so)" \
	  PYTHONPATH=build/tsan/python $(PY) tests/tsan_smoke.py

demo: install
	$(PY) -m zpm demo

bench: install ctest $(VENV)/.test-deps
	$(PY) -m zpm bench --binary $(BUILD)/zpm_bench --out bench/results

clean:
	rm -rf build $(VENV) zpm-out
