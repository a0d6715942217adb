# cgakin: `make test` and `make demo` set up what is missing, build, and run.
# Both are idempotent and work on a fresh Debian 12 machine with Python 3.
SHELL := /bin/bash
.SHELLFLAGS := -eu -o pipefail -c
.DEFAULT_GOAL := test

PYTHON ?= python3
VENV   := .venv
VPY    := $(VENV)/bin/python
BUILD  := build/dev
JOBS   ?= 2
SUDO   := $(shell [ "$$(id -u)" -eq 0 ] || echo sudo)

# Debian packages the C++ build needs (headers and libraries only).
APT_PKGS := g++ make pkg-config libeigen3-dev libgtest-dev libbenchmark-dev libtinyxml2-dev \
  libopencv-core-dev libopencv-imgproc-dev libopencv-calib3d-dev libopencv-features2d-dev \
  libopencv-imgcodecs-dev libopencv-videoio-dev libopencv-video-dev
# Headless OpenGL for MuJoCo's renderer (MUJOCO_GL=egl): Mesa's EGL and its software driver.
APT_PKGS += libegl1 libegl-mesa0 libgl1-mesa-dri
# ViSP 3.5 (vpServo, vpSimulatorCamera, vpPose): an oracle linked only from the tests of
# tests/visp and the benchmark bench_visual_servo, never from the library (CMake checks).
APT_PKGS += libvisp-vs-dev libvisp-robot-dev libvisp-vision-dev
# ccache: every CMake build of these targets (build/dev, the wheel of `make test-install`,
# build/sanitize) compiles through it, so a build reuses what an earlier one with the same
# flags compiled (the wheel's library sources are build/dev's), also across clones on one
# machine (the cache is ~/.cache/ccache).  CMake reads the launcher from the environment.
APT_PKGS += ccache
export CMAKE_CXX_COMPILER_LAUNCHER ?= ccache
# Paths below the clone are hashed relative to it, and the build folder is not hashed
# (the -g1 of `make sanitize` would hash it): a fresh clone elsewhere reuses the cache.
export CCACHE_BASEDIR ?= $(CURDIR)
export CCACHE_NOHASHDIR ?= 1
# One compiler name for every build: ccache keys on it, and scikit-build-core would
# otherwise give the wheel's build Python's own CXX (g++) where CMake picks c++.
export CXX

.PHONY: test demo deps apt venv venv-build build install data ctest pytest bench stubs clean docs test-install sanitize fuzz

deps: apt venv

# `make test` and `make demo` run their set-up in parallel: apt first, then the build's own
# Python packages (requirements-build.txt); then the C++ build, the rest of the Python
# packages (requirements-dev.txt) and OpenCV's sample data side by side.
SETUP := $(MAKE) --no-print-directory -j3 build venv data
# pytest in $(JOBS) processes; a file's tests stay in one process (the pages of docs/ run
# their blocks in order, in one namespace).  The documentation's code blocks are tests too.
PYTEST_ARGS := -q -n $(JOBS) --dist loadfile
DOC_TESTS := docs README.md

apt:
	@missing=""; for p in $(APT_PKGS); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "ok installed" || missing="$$missing $$p"; \
	done; \
	if ! $(PYTHON) -c "import ensurepip, venv" 2>/dev/null; then missing="$$missing python3-venv"; fi; \
	if ! $(PYTHON) -c "import os, sysconfig, sys; sys.exit(not os.path.exists(os.path.join(sysconfig.get_paths()['include'], 'Python.h')))"; then \
	  missing="$$missing python3-dev"; fi; \
	if [ -n "$$missing" ]; then \
	  echo "installing Debian packages:$$missing"; \
	  $(SUDO) apt-get update -qq; \
	  DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq --no-install-recommends $$missing; \
	fi

venv: $(VENV)/.deps-stamp
venv-build: $(VENV)/.build-stamp

$(VENV)/.build-stamp: requirements-build.txt | apt
	@[ -x $(VPY) ] || $(PYTHON) -m venv $(VENV)
	$(VPY) -m pip install -q --disable-pip-version-check -r requirements-build.txt
	@touch $@

$(VENV)/.deps-stamp: requirements-dev.txt $(VENV)/.build-stamp
	$(VPY) -m pip install -q --disable-pip-version-check -r requirements-dev.txt
	@touch $@

build: apt venv-build
	$(VPY) -m cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release \
	  -DPython_EXECUTABLE=$(abspath $(VPY)) -Dpybind11_DIR="$$($(VPY) -m pybind11 --cmakedir)" \
	  -DCMAKE_MAKE_PROGRAM="$$(readlink -f $(VENV)/bin/ninja)" > /dev/null
	$(VPY) -m cmake --build $(BUILD) -j $(JOBS)

# The Python package and the `cgakin` tool, built by scikit-build-core exactly as
# `pip install .` does (its own build in build/{wheel_tag}).  `make test` and `make demo`
# do not need it: they use the package laid out in the one build tree, $(BUILD)/python
# (the extension + links to python/cgakin) and $(BUILD)/cgakin, so the C++ compiles once.
install: build
	PATH="$(abspath $(VENV))/bin:$$PATH" $(VPY) -m pip install -q --disable-pip-version-check --no-build-isolation .

# OpenCV's real sample images from Debian's opencv-doc package (docs/design.md section 5).
data: apt
	@bash data/fetch_opencv_samples.sh || { $(SUDO) apt-get update -qq && bash data/fetch_opencv_samples.sh; }

ctest: build data
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# The build tree's package and tool, first on the paths.
INTREE := PYTHONPATH="$(abspath $(BUILD))/python" PATH="$(abspath $(BUILD)):$$PATH"

pytest: build venv data
	$(INTREE) $(VPY) -m pytest $(PYTEST_ARGS) tests/python $(DOC_TESTS)

test:
	@$(SETUP)
	@status=0; \
	( cd $(BUILD) && ctest --output-on-failure -j $(JOBS) ) || status=1; \
	$(INTREE) $(VPY) -m pytest $(PYTEST_ARGS) tests/python $(DOC_TESTS) || status=1; \
	exit $$status

# `pip install .` into a fresh virtual env, then run its `cgakin` (slow: a second,
# separate build of the wheel; .ci/run calls it after `make test`).
test-install: build venv data
	$(INTREE) $(VPY) -m pytest -q -m install tests/python/test_cli_install.py

demo:
	@$(SETUP)
	$(BUILD)/cgakin demo
	$(INTREE) $(VPY) -m cgakin.tour
	$(INTREE) $(VPY) -m cgakin.experiments pantilt
	MUJOCO_GL=egl $(INTREE) $(VPY) -m cgakin.experiments pantilt --sim mujoco --dt 0.02 --scenarios static,circle,figure8_noisy \
	  --out build/experiments/pantilt_mujoco
	for e in touch weld sphere grasp capability hand_eye; do $(INTREE) $(VPY) -m cgakin.experiments $$e; done
	MUJOCO_GL=egl $(INTREE) $(VPY) -m cgakin.experiments grasp --sim mujoco --out build/experiments/grasp_mujoco
	MUJOCO_GL=egl $(INTREE) $(VPY) -m cgakin.experiments touch --robot ur5 --out build/experiments/touch_ur5
	MUJOCO_GL=egl $(INTREE) $(VPY) -m cgakin.experiments servo

# The documentation site (Sphinx): the guide docs/*.md, then the API reference from the
# compiled module's docstrings and the stubs: build venv/docs/html/index.html, zero warnings.
docs: build venv
	$(INTREE) $(VPY) docs/api/build.py $(BUILD) build/docs

bench: build venv install data
	$(BUILD)/bench_algebra --benchmark_min_time=0.2
	$(BUILD)/bench_kinematics --benchmark_min_time=0.2
	$(BUILD)/bench_vision --benchmark_min_time=0.3
	$(BUILD)/bench_ik --benchmark_min_time=0.2
	$(BUILD)/bench_visual_servo --benchmark_min_time=0.2
	$(VPY) bench/algebra.py
	$(VPY) bench/kinematics.py
	$(VPY) bench/ik_ur.py
	$(VPY) bench/ik_srs.py
	$(VPY) bench/ik_spherical.py
	$(VPY) bench/vision.py --build $(BUILD)
	MUJOCO_GL=egl $(VPY) bench/mujoco_sim.py
	$(VPY) bench/ik.py

# Regenerate the committed type stubs of the extension (tests/python/test_stubs.py checks them).
stubs: build venv
	rm -rf $(BUILD)/stubs
	PYTHONPATH=$(BUILD)/python $(VENV)/bin/pybind11-stubgen cgakin._core -o $(BUILD)/stubs
	rm -rf python/cgakin/_core.pyi python/cgakin/_core
	if [ -d $(BUILD)/stubs/cgakin/_core ]; then cp -r $(BUILD)/stubs/cgakin/_core python/cgakin/_core; \
	else cp $(BUILD)/stubs/cgakin/_core.pyi python/cgakin/_core.pyi; fi

# AddressSanitizer + UndefinedBehaviorSanitizer (GCC): the library, the C++ tests and the
# Python extension in build/sanitize; the whole ctest, then the whole pytest on that extension
# and on the sanitized `cgakin` tool (CGAKIN_CLI) with the ASan runtime preloaded into Python
# (nothing is installed; leaks are checked in ctest only: CPython keeps its objects at exit).
# Every ASan report of the pytest part (also from the tool, the forked workers and the
# subprocesses) goes to $(SAN_BUILD)/reports; any file there fails the run, and is printed.
# UBSan (GCC 12's runtime ignores log_path) reports on stderr and halts the process:
# --capture=sys leaves the file descriptor 2 uncaptured, so a report of pytest's own
# process is printed rather than lost with pytest's capture when the process stops.
# SAN_PYTEST: the pytest arguments (default: all of tests/python but the `install` tests,
# which `make test-install` runs).  No suppression file.  One runtime option, for a bug of an
# oracle's own extension: EAIK 1.2.2 (tests/python/test_ik_*.py) frees its pybind11 Robot
# through a type of another size (new-delete-type-mismatch inside EAIK.cpython-*.so), so the
# pytest part runs with new_delete_type_mismatch=0; ctest (cgakin's C++ alone) keeps the check.
SAN_BUILD  := build/sanitize
SAN_PYTEST ?= tests/python
SAN_REPORTS = $(abspath $(SAN_BUILD))/reports
UBSAN_ENV  := UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
# Compiled at -O1 -g1 (ASan's advice; line tables are what the reports' stack traces need):
# half the compile time of RelWithDebInfo's -O2 -g.
SAN_FLAGS := -O1 -g1 -DNDEBUG
sanitize: deps data
	$(VPY) -m cmake -S . -B $(SAN_BUILD) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCGAKIN_SANITIZE=ON \
	  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="$(SAN_FLAGS)" \
	  -DCGAKIN_BUILD_BENCH=OFF -DPython_EXECUTABLE=$(abspath $(VPY)) -Dpybind11_DIR="$$($(VPY) -m pybind11 --cmakedir)" \
	  -DCMAKE_MAKE_PROGRAM="$$(readlink -f $(VENV)/bin/ninja)" > /dev/null
	$(VPY) -m cmake --build $(SAN_BUILD) -j $(JOBS)
	cd $(SAN_BUILD) && ASAN_OPTIONS=detect_leaks=1 $(UBSAN_ENV) ctest --output-on-failure -j $(JOBS)
	rm -rf $(SAN_REPORTS) && mkdir -p $(SAN_REPORTS)
	PYTHONPATH=$(SAN_BUILD)/python CGAKIN_CLI=$(abspath $(SAN_BUILD))/cgakin \
	  LD_PRELOAD="$$(gcc -print-file-name=libasan.so) $$(gcc -print-file-name=libubsan.so)" \
	  ASAN_OPTIONS=detect_leaks=0:new_delete_type_mismatch=0:log_path=$(SAN_REPORTS)/asan \
	  $(UBSAN_ENV):log_path=$(SAN_REPORTS)/ubsan \
	  $(VPY) -m pytest $(PYTEST_ARGS) -p no:cacheprovider --capture=sys $(SAN_PYTEST) || status=1; \
	if [ -n "$$(ls -A $(SAN_REPORTS))" ]; then cat $(SAN_REPORTS)/*; echo "sanitizer reports in $(SAN_REPORTS)"; exit 1; fi; \
	exit $${status:-0}

# libFuzzer (Debian's clang): each target of tests/fuzz for FUZZ_RUNS executions from its
# seed corpus tests/fuzz/corpus/<target>; a crash is written to tests/fuzz/regressions/<target>
# (which ctest replays through cgakin_fuzz_replay) and fails the run.
# Fork mode (-fork=1: one worker process at a time, each for up to 300 s): an input on which
# OpenCV's own YAML parser does not return (tests/fuzz/known_hangs) ends one worker, not the
# run.  -ignore_timeouts=1 carries on after a timeout, whose input is moved to
# $(FUZZ_BUILD)/timeouts/<target> for triage (replay it with the fuzz binary to see the
# stack: a hang in cgakin's code is a bug, one inside a dependency goes to known_hangs);
# crashes, sanitizer reports, leaks and OOMs (-ignore_ooms=0) stop the run.  The parent sums
# the workers' executions and prints "INFO: fuzzed for N iterations" once N >= FUZZ_RUNS;
# its exit status is the last worker's (a timeout's 70 too), so the log is checked instead.
FUZZ_BUILD := build/fuzz
FUZZ_RUNS  ?= 1000000
FUZZ_TARGETS := urdf calibration camera_info
FUZZ_FLAGS := -fork=1 -ignore_timeouts=1 -ignore_ooms=0 -max_len=8192 -timeout=10
fuzz: deps
	@command -v clang++ >/dev/null && [ -n "$$(clang++ -print-file-name=libclang_rt.fuzzer-x86_64.a | grep /)" ] || { \
	  $(SUDO) apt-get update -qq; DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq --no-install-recommends clang libclang-rt-dev || \
	  DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq --no-install-recommends clang libclang-rt-14-dev; }
	$(VPY) -m cmake -S . -B $(FUZZ_BUILD) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
	  -DCGAKIN_FUZZ=ON -DCGAKIN_BUILD_PYTHON=OFF -DCGAKIN_BUILD_TESTS=OFF -DCGAKIN_BUILD_BENCH=OFF -DCGAKIN_BUILD_APPS=OFF \
	  -DCMAKE_MAKE_PROGRAM="$$(readlink -f $(VENV)/bin/ninja)" > /dev/null
	$(VPY) -m cmake --build $(FUZZ_BUILD) -j $(JOBS) $(foreach t,$(FUZZ_TARGETS),--target fuzz_$(t))
	@for t in $(FUZZ_TARGETS); do \
	  log=$(FUZZ_BUILD)/fuzz_$$t.log; \
	  mkdir -p $(FUZZ_BUILD)/corpus/$$t $(FUZZ_BUILD)/timeouts/$$t tests/fuzz/regressions/$$t; \
	  echo "fuzz_$$t: $(FUZZ_RUNS) runs"; \
	  ASAN_OPTIONS=detect_leaks=1 $(UBSAN_ENV) $(FUZZ_BUILD)/fuzz_$$t -runs=$(FUZZ_RUNS) $(FUZZ_FLAGS) \
	    -artifact_prefix=tests/fuzz/regressions/$$t/ $(FUZZ_BUILD)/corpus/$$t tests/fuzz/corpus/$$t 2>&1 | \
	    tee $$log | grep -E "ERROR|SUMMARY|INFO: (fuzzed for|exiting)" || true; \
	  for f in tests/fuzz/regressions/$$t/timeout-* tests/fuzz/regressions/$$t/slow-unit-*; do \
	    [ -e "$$f" ] && mv -f "$$f" $(FUZZ_BUILD)/timeouts/$$t/; done; \
	  grep -E "^#[0-9]+: cov" $$log | tail -n 1; \
	  runs=$$(sed -n 's/^INFO: fuzzed for \([0-9]*\) iterations.*/\1/p' $$log); \
	  if grep -q "INFO: log from the inner process" $$log || [ "$${runs:-0}" -lt $(FUZZ_RUNS) ]; then \
	    echo "fuzz_$$t: a finding or an interrupted run (see $$log)"; exit 1; fi; \
	  echo "fuzz_$$t: $$runs executions, no finding; $(FUZZ_BUILD)/timeouts/$$t holds $$(ls $(FUZZ_BUILD)/timeouts/$$t | wc -l) timeout inputs to triage"; \
	done

clean:
	rm -rf build
