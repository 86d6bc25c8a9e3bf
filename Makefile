# sonarsim: `make run` and `make test` set up everything on Debian 12.
#
#   make deps   install missing Debian packages and the Python virtualenv
#   make build  deps, then configure and build the C++ daemon and tests
#   make install  the Debian packages, then build the daemon alone and install
#               it, its shaders and scenes under PREFIX (default /usr/local)
#   make run    build, start the daemon on the demo scene and view its sonar:
#               a window with a display, else out/demo_fls.png;
#               DEMO=demo_msis for the scanning sonar in a grid of posts,
#               DEMO=demo_oculus for the manifold through an Oculus M750d,
#               DEMO=demo_sss for a side-scan pass along it,
#               DEMO=demo_mbes for a multibeam survey over it
#   make test   build, check the formatting, then run every C++ (ctest) and
#               Python (pytest) test: the unit tests, then the integration tests
#   make unit   build, then only the unit tests (beside the code they test:
#               no renderer, no socket, no child process; seconds)
#   make integration  build, then only tests/integration/ (the renderer, the
#               daemon, sockets, ptys and real client libraries; minutes)
#   make docker-test  build, then the image on a real Docker engine
#               (tests/integration/docker/): installs docker.io,
#               docker-compose and debootstrap if missing, starts an engine
#               if none answers (and stops it after), makes the base image
#               by debootstrap if absent; CI runs it after make test
#   make format apply clang-format (.clang-format) and ruff (ruff.toml) to
#               every tracked C++ and Python source; make format-check
#               fails on any file they would change
#   make bench  build, then time the FLS frame stage by stage (demo, every
#               acoustic term, rough seabed, terrain, Oculus fan), the TCP
#               path, the Ping360 and the Oculus heads, and a whole vehicle
#               in one daemon: reports/bench/
#   make bench-compare  the same FLS workloads, the Oculus head and the
#               whole vehicle, built at BASE (default 2d1c41c) and here,
#               back to back on this machine: reports/bench/compare.md
#   make report build, then measure error against run time against the
#               ray-traced reference: reports/accuracy.md and its figures
#   make reliability  build, then shutdown, churn, 32 subscribers, a pose
#               flood, line noise and killed recordings at full size:
#               reports/reliability.md
#   make fuzz   clang, libFuzzer and atheris, then run every fuzz target for
#               FUZZ_SECONDS (default 60) each: reports/fuzz.md

BUILD   ?= build
VENV    ?= .venv
PYTHON  ?= python3
OUT     ?= out
JOBS    ?= $(shell nproc)
PREFIX  ?= /usr/local

.PHONY: all deps apt-deps build install run test unit integration docker-test format format-check bench bench-compare report reliability fuzz clean

all: build

# Idempotent: asks dpkg what is missing and installs only that. The
# Dockerfile runs the same script.
apt-deps:
	@docker/apt-deps.sh docker/debian-packages.txt

# Real client libraries that tests drive the emulated heads with. Two of
# them cannot share the venv: bluerobotics-ping 0.1.5 (the full Ping1D API;
# the venv has 0.2.5) and oculus-python, whose declared dependencies
# (netCDF4, xarray, dask, rosbags) its layout code does not use. Each goes
# into a folder of its own, which the tests put on sys.path.
ORACLES := $(VENV)/oracles
$(VENV)/.installed: clients/python/pyproject.toml clients/can/pyproject.toml | apt-deps
	$(PYTHON) -m venv $(VENV)
	$(VENV)/bin/pip install -q --upgrade pip
	$(VENV)/bin/pip install -q -e 'clients/python[test,view]' -e 'clients/can[test]'
	$(VENV)/bin/pip install -q ruff==0.8.4
	$(VENV)/bin/pip install -q --no-deps --target $(ORACLES)/brping-0.1.5 bluerobotics-ping==0.1.5
	$(VENV)/bin/pip install -q --no-deps --target $(ORACLES)/oculus oculus-python==0.0.2a1
	touch $@

deps: apt-deps $(VENV)/.installed

$(BUILD)/build.ninja: CMakeLists.txt | apt-deps
	cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release

build: deps $(BUILD)/build.ninja
	cmake --build $(BUILD) -j $(JOBS)

# The daemon alone (no tests, no Python): what the Docker image builds.
install: $(BUILD)/build.ninja
	cmake --build $(BUILD) -j $(JOBS) --target sonarsimd sonarsimd-osmesa sonarsim-health
	cmake --install $(BUILD) --prefix $(PREFIX)

PORT    ?= 4750
DEMO    ?= demo_fls
VIEW    := $(if $(or $(DISPLAY),$(WAYLAND_DISPLAY)),,--out $(OUT)/$(DEMO).png)
# A side-scan image is a waterfall: the vehicle must move for it to grow.
VIEW_ARGS_demo_sss := --drive 1.5 --seabed-z 0

# The daemon in the background for as long as the viewer runs.
run: build
	@mkdir -p $(OUT)
	@$(BUILD)/sonarsimd --config scenes/$(DEMO)/sonar.yaml --listen tcp://127.0.0.1:$(PORT) & daemon=$$!; \
	trap 'kill $$daemon 2>/dev/null; wait $$daemon' EXIT INT TERM; \
	$(VENV)/bin/sonarsim --wait 60 view tcp://127.0.0.1:$(PORT) $(VIEW) $(VIEW_ARGS_$(DEMO))

# Tracked files only: nothing generated, nothing under build folders.
CXX_SOURCES = $(shell git ls-files '*.cpp' '*.hpp')
PY_SOURCES  = $(shell git ls-files '*.py')

format: deps
	@clang-format -i $(CXX_SOURCES)
	@$(VENV)/bin/ruff check --fix-only -q $(PY_SOURCES)
	@$(VENV)/bin/ruff format -q $(PY_SOURCES)

format-check: deps
	@echo "format-check: clang-format on $(words $(CXX_SOURCES)) C++ files, ruff on $(words $(PY_SOURCES)) Python files"
	@clang-format --dry-run --Werror $(CXX_SOURCES)
	@$(VENV)/bin/ruff check -q $(PY_SOURCES)
	@$(VENV)/bin/ruff format --check -q $(PY_SOURCES)

# The suites' folders are ctest's labels (CMakeLists.txt) and pytest.ini's testpaths.
PYTEST = SONARSIM_BUILD_DIR=$(abspath $(BUILD)) $(VENV)/bin/python -m pytest

# The unit tests first: they fail in seconds where the integration tests take minutes.
test: build format-check unit integration

unit: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS) -L unit
	$(PYTEST) -m "not integration"

integration: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS) -L integration
	$(PYTEST) tests/integration/python

docker-test: build
	@docker/apt-deps.sh docker/docker-test-packages.txt
	$(PYTEST) tests/integration/docker

bench: build
	$(BUILD)/sonarsim-bench --frames 200 --out reports/bench
	$(BUILD)/sonarsim-bench-tcp --pings 200 --out reports/bench
	$(VENV)/bin/python server/bench/bench_ping360.py --daemon $(BUILD)/sonarsimd --out reports/bench
	$(VENV)/bin/python server/bench/bench_oculus.py --daemon $(BUILD)/sonarsimd --out reports/bench
	$(VENV)/bin/python server/bench/bench_vehicle.py --daemon $(BUILD)/sonarsimd --out reports/bench

BASE ?= 2d1c41c
bench-compare: build
	$(VENV)/bin/python server/bench/compare.py --base $(BASE) --out reports/bench

report: build
	$(VENV)/bin/pip install -q -e 'clients/python[report]'
	$(VENV)/bin/python tests/reference/accuracy.py --build $(BUILD) --out reports

reliability: build
	$(VENV)/bin/python tests/reliability/run.py --build $(BUILD) --out reports

# The fuzzers build apart from $(BUILD), by clang with ASan and UBSan
# (tests/fuzz/CMakeLists.txt), so `make test` never needs clang. Each target
# runs in turn, one process at a time (tests/fuzz/run_fuzzers.py).
FUZZ_BUILD   ?= build-fuzz
FUZZ_SECONDS ?= 60
fuzz: deps
	@docker/apt-deps.sh docker/fuzz-packages.txt
	$(VENV)/bin/pip install -q atheris==3.0.0
	cmake -S tests/fuzz -B $(FUZZ_BUILD) -G Ninja -DCMAKE_CXX_COMPILER=clang++
	cmake --build $(FUZZ_BUILD) -j $(JOBS)
	$(VENV)/bin/python tests/fuzz/run_fuzzers.py --build $(FUZZ_BUILD) --seconds $(FUZZ_SECONDS) --out reports

clean:
	rm -rf $(BUILD) $(FUZZ_BUILD) $(OUT) build-base
	-git worktree prune
