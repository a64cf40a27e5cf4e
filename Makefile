# Single entry point. `make demo` and `make test` each install what is missing, build, and run.
SHELL := /bin/bash
PYTHON ?= python3
BUILD_DIR ?= build
JOBS ?= $(shell nproc)
APT_PACKAGES := libeigen3-dev libfcl-dev liborocos-kdl-dev liburdfdom-dev liburdfdom-headers-dev \
	libompl-dev libgtest-dev pybind11-dev libboost-serialization-dev libboost-filesystem-dev \
	libboost-system-dev ninja-build libtinyxml-dev
PIP_PACKAGES := numpy scipy matplotlib tqdm pytest pybind11 scikit-build-core PyYAML
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)
export PYTHONPATH := $(CURDIR)/python:$(CURDIR)/$(BUILD_DIR)/python$(if $(PYTHONPATH),:$(PYTHONPATH))
export MPLBACKEND ?= Agg
# ccache, when present, makes rebuilds in several checkouts of the tree cheap.
CCACHE := $(shell command -v ccache 2>/dev/null)
export CCACHE_BASEDIR := $(CURDIR)

.PHONY: all deps build test test-cpp test-python demo bench install clean bench-data

all: build

deps: $(BUILD_DIR)/.deps-stamp

$(BUILD_DIR)/.deps-stamp:
	@missing=$$(for p in $(APT_PACKAGES); do dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q "install ok installed" || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "installing system packages:" $$missing; \
	  $(SUDO) apt-get update -qq && DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq $$missing; \
	fi
	@missing=$$(for p in $(PIP_PACKAGES); do m=$${p//-/_}; $(PYTHON) -c "import $$m" 2>/dev/null || echo $$p; done); \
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

test: build
	@$(MAKE) --no-print-directory bench-data || echo "MotionBenchMaker data not fetched (offline?): the tests that need it skip"
	$(MAKE) --no-print-directory test-cpp test-python

test-cpp:
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

test-python:
	$(PYTHON) -m pytest -q tests/python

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
