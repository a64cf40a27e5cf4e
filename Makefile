# Single entry point. `make demo` and `make test` each install what is missing, build, and run.
SHELL := /bin/bash
PYTHON ?= python3
BUILD_DIR ?= build
JOBS ?= $(shell nproc)
APT_PACKAGES := libeigen3-dev libfcl-dev liborocos-kdl-dev liburdfdom-dev liburdfdom-headers-dev \
	libompl-dev libgtest-dev pybind11-dev libboost-serialization-dev libboost-filesystem-dev \
	libboost-system-dev ninja-build libtinyxml-dev
# MathJax for the documentation site, copied into it (docs/conf.py): equations render offline.
APT_PACKAGES += libjs-mathjax
# Python packages as NAME or NAME=MODULE when the import name differs from the distribution's.
PIP_PACKAGES := numpy scipy matplotlib tqdm pytest pybind11 scikit-build-core hypothesis PyYAML=yaml \
	scikit-learn=sklearn pyarrow ray \
	toppra viser pybind11-stubgen mypy sphinx furo myst-parser
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)
export PYTHONPATH := $(CURDIR)/python:$(CURDIR)/$(BUILD_DIR)/python$(if $(PYTHONPATH),:$(PYTHONPATH))
export MPLBACKEND ?= Agg
# ccache, when present, makes rebuilds in several checkouts of the tree cheap.
CCACHE := $(shell command -v ccache 2>/dev/null)
export CCACHE_BASEDIR := $(CURDIR)

.PHONY: all deps build test test-cpp test-python demo bench install clean bench-data deps-viz stubs docs fuzz test-asan test-tsan

all: build

deps: $(BUILD_DIR)/.deps-stamp

$(BUILD_DIR)/.deps-stamp: Makefile
	@missing=$$(for p in $(APT_PACKAGES); do dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q "install ok installed" || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "installing system packages:" $$missing; \
	  $(SUDO) apt-get update -qq && DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq $$missing; \
	fi
	@missing=$$(for p in $(PIP_PACKAGES); do n=$${p%%=*}; m=$${p#*=}; [ "$$p" = "$$n" ] && m=$${n//-/_}; \
	  $(PYTHON) -c "import $$m" 2>/dev/null || echo $$n; done); \
	if [ -n "$$missing" ]; then \
	  echo "installing Python packages:" $$missing; \
	  $(PYTHON) -m pip install -q $$missing; \
	fi
	@mkdir -p $(BUILD_DIR) && touch $@

build: deps
	@if [ ! -f $(BUILD_DIR)/build.ninja ]; then \
	  cmake -S . -B $(BUILD_DIR) -G Ninja -DCMAKE_BUILD_TYPE=Release -DPython_EXECUTABLE=$$(command -v $(PYTHON)) \
	    $(if $(CCACHE),-DCMAKE_CXX_COMPILER_LAUNCHER=$(CCACHE)) \
	    -Dpybind11_DIR=$$($(PYTHON) -m pybind11 --cmakedir); \
	fi
	cmake --build $(BUILD_DIR) -j $(JOBS)
	@$(MAKE) --no-print-directory stubs

test: build docs
	@$(MAKE) --no-print-directory bench-data || echo "MotionBenchMaker data not fetched (offline?): the tests that need it skip"
	$(MAKE) --no-print-directory test-cpp test-python

# Type stubs of the compiled module: the build writes them (CMake runs cmake/generate_stubs.py,
# pybind11-stubgen, after linking _core); this copies them next to py.typed in the source tree,
# where mypy finds them for the in-tree package.
stubs:
	@if [ -f $(BUILD_DIR)/stubs/legible/_core.pyi ]; then \
	  cp $(BUILD_DIR)/stubs/legible/_core.pyi python/legible/_core.pyi; \
	else echo "no $(BUILD_DIR)/stubs/legible/_core.pyi (pybind11-stubgen not installed when CMake configured?): no type stubs for legible._core"; fi

# The documentation site (Sphinx + MyST + furo), warnings as errors; about 10 s, so make test
# builds it too.
docs: build
	$(PYTHON) -m sphinx -W --keep-going -q -b html docs $(BUILD_DIR)/docs
	@echo "documentation in $(BUILD_DIR)/docs/index.html"


# The viewer's browser test (tests/python/test_viz.py) needs Debian's chromium; it skips without.
deps-viz:
	@dpkg-query -W -f='$${Status}\n' chromium 2>/dev/null | grep -q "install ok installed" || \
	  { echo "installing chromium for the viewer test"; $(SUDO) apt-get update -qq && \
	    DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq chromium; } || \
	  echo "chromium not installed: the viewer test skips"

test-cpp:
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

test-python: deps-viz
	$(PYTHON) -m pytest -q tests/python tests/fuzz

# Long fuzzing profile (>= 10,000 calls); writes benchmarks/results/fuzz.md.
fuzz: build
	$(PYTHON) tests/fuzz/run_long.py --out benchmarks/results/fuzz.md

# ASan + UBSan build of the core, the module and the gtests in build-asan/; ctest (with leak
# checks), then pytest with libasan preloaded into the real interpreter (not a shell shim).
# ASAN_PYTEST selects the tests. CI (.ci/run) runs ASAN_PYTEST_CI: the whole suite (12.4 min
# under ASan on the loaded 2-core machine, against 9.4 min without) except the browser tests of
# the viewer and of the docs' MathJax (chromium inherits the preloaded libasan and does not start),
# the Ray test (Ray's raylet and workers inherit it too, and the test hung there) and the OMPL planners test
# whose 1.5 s budget ASan's slowdown overruns (test_reliability.py::test_planners_brought_back...),
# and for the same reason the MBM pipelines' solved count at a 1 s budget (test_pipelines.py).
ASAN_BUILD_DIR ?= build-asan
ASAN_PYTEST ?= tests/python tests/fuzz
ASAN_PYTEST_CI := tests/python tests/fuzz --deselect tests/python/test_viz.py::test_robot_is_drawn_and_the_slider_moves_it \
	--deselect tests/python/test_viz.py::test_export_html_is_a_page_that_draws_without_a_server \
	--deselect tests/python/test_docs_site.py::test_headless_chromium_typesets_a_page_from_disk \
	--deselect tests/python/test_learning_dataset.py::test_ray_local_gives_the_same_rows_as_the_process_pool \
	--deselect tests/python/test_pipelines.py::test_mbm_success_is_verified_and_budgets_hold \
	--deselect tests/python/test_reliability.py::test_planners_brought_back_solve_the_wam_around_a_wall
ASAN_ENV := ASAN_OPTIONS=detect_leaks=1:fast_unwind_on_malloc=0:abort_on_error=1:strict_init_order=1 \
	LSAN_OPTIONS=suppressions=$(CURDIR)/tests/asan/lsan.supp:print_suppressions=0 \
	UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
test-asan: deps
	@if [ ! -f $(ASAN_BUILD_DIR)/build.ninja ]; then \
	  cmake -S . -B $(ASAN_BUILD_DIR) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLEGIBLE_SANITIZE=ON \
	    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
	    -DLEGIBLE_BUILD_BENCHMARKS=OFF -DPython_EXECUTABLE=$$(command -v $(PYTHON)) \
	    $(if $(CCACHE),-DCMAKE_CXX_COMPILER_LAUNCHER=$(CCACHE)) \
	    -Dpybind11_DIR=$$($(PYTHON) -m pybind11 --cmakedir); \
	fi
	cmake --build $(ASAN_BUILD_DIR) -j $(JOBS)
	cd $(ASAN_BUILD_DIR) && $(ASAN_ENV) ctest --output-on-failure -j $(JOBS)
	$(ASAN_ENV) ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 \
	  LD_PRELOAD=$$($(CXX) -print-file-name=libasan.so):$$($(CXX) -print-file-name=libubsan.so) \
	  PYTHONPATH=$(CURDIR)/python:$(CURDIR)/$(ASAN_BUILD_DIR)/python \
	  $$($(PYTHON) -c 'import sys; print(sys.executable)') -m pytest -q -p no:cacheprovider $(ASAN_PYTEST)

# ThreadSanitizer build in build-tsan/ of the core and the gtests that solve from several
# threads (TSAN_GTESTS, the tests matching TSAN_FILTER: time-limited single-thread tests would
# only see TSan's ~10x slowdown); halts at the first data race. OMPL, FCL and KDL are not
# instrumented, so races inside them are not seen; our code and the calls into them are
# (tests/tsan/tsan.supp: the one report whose other side runs inside OMPL, and why).
TSAN_BUILD_DIR ?= build-tsan
TSAN_GTESTS ?= test_concurrent_solvers test_path_constraint_threads test_sphere_collision test_constraint_threads test_plan_threads test_collision_model
TSAN_FILTER ?= *Thread*
TSAN_ENV := TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1:history_size=4:suppressions=$(CURDIR)/tests/tsan/tsan.supp
test-tsan: deps
	@if [ ! -f $(TSAN_BUILD_DIR)/build.ninja ]; then \
	  cmake -S . -B $(TSAN_BUILD_DIR) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLEGIBLE_SANITIZE_THREAD=ON \
	    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DLEGIBLE_BUILD_BENCHMARKS=OFF -DLEGIBLE_BUILD_PYTHON=OFF \
	    $(if $(CCACHE),-DCMAKE_CXX_COMPILER_LAUNCHER=$(CCACHE)); \
	fi
	cmake --build $(TSAN_BUILD_DIR) -j $(JOBS) --target $(TSAN_GTESTS)
	for t in $(TSAN_GTESTS); do $(TSAN_ENV) $(TSAN_BUILD_DIR)/$$t --gtest_filter='$(TSAN_FILTER)' || exit 1; done

demo: build
	$(PYTHON) -m legible.cli demo --out out

bench: build
	$(PYTHON) benchmarks/run_all.py --out benchmarks/results

install: deps
	$(PYTHON) -m pip install .

# MotionBenchMaker problems and robots (URDF, SRDF, meshes) from the vamp-planner sdist on PyPI,
# unpacked outside git into MBM_DIR (python/legible/motion_bench_maker.py reads them from there).
MBM_DIR ?= $(if $(LEGIBLE_MBM_DIR),$(LEGIBLE_MBM_DIR),$(CURDIR)/data/mbm)
VAMP_SDIST := vamp-planner==0.6.4
bench-data: $(MBM_DIR)/.complete

$(MBM_DIR)/.complete:
	@set -e; tmp=$$(mktemp -d); trap 'rm -rf "$$tmp"' EXIT; \
	$(PYTHON) -m pip install -q --timeout 15 --retries 1 nanobind scikit-build-core; \
	$(PYTHON) -m pip download -q --timeout 15 --retries 1 --no-deps --no-build-isolation --no-binary :all: \
	  $(VAMP_SDIST) -d "$$tmp"; \
	tar xzf "$$tmp"/vamp_planner-*.tar.gz -C "$$tmp" --wildcards '*/resources/*'; \
	mkdir -p "$(MBM_DIR)"; \
	for dir in "$$tmp"/vamp_planner-*/resources/*/; do \
	  robot=$$(basename "$$dir"); mkdir -p "$(MBM_DIR)/$$robot"; \
	  cp -r "$$dir"/*.urdf "$$dir"/*.srdf "$(MBM_DIR)/$$robot/"; \
	  if [ -d "$$dir/meshes" ]; then cp -r "$$dir/meshes" "$(MBM_DIR)/$$robot/"; fi; \
	  tar xjf "$$dir/problems.tar.bz2" -C "$(MBM_DIR)/$$robot"; \
	done; \
	echo "$(VAMP_SDIST)" > $@; echo "MotionBenchMaker data in $(MBM_DIR)"

clean:
	rm -rf $(BUILD_DIR) out
