# algebraic_surfaces: `make demo` and `make test` set everything up by themselves.
SHELL := /bin/bash
.DEFAULT_GOAL := help

PYENV_313 := $(shell pyenv prefix 3.13.0 2>/dev/null)
PYENV_311 := $(shell pyenv prefix 3.11.7 2>/dev/null)
PYTHON313 := $(if $(PYENV_313),$(PYENV_313)/bin/python3.13,$(shell command -v python3.13))
PYTHON311 := $(if $(PYENV_311),$(PYENV_311)/bin/python3.11,$(shell command -v python3.11))
VENV := .venv
VENV42 := .venv-bpy42
PY := $(VENV)/bin/python
# bpy's module links libXi, libXfixes, libXrender, libxkbcommon, libSM, libICE and libGL.
APT_PACKAGES := libegl1 libegl-mesa0 libgl1-mesa-dri mesa-vulkan-drivers \
	libxi6 libxfixes3 libxrender1 libxkbcommon0 libsm6 libice6 libgl1
# The real-window test (blender_tests/test_window.py): Debian's Blender under Xvfb; its own
# Python needs numpy, which Debian's blender package does not pull in.
WINDOW_PACKAGES := blender xvfb xauth python3-numpy
VERSION := $(shell sed -n 's/^version = "\(.*\)"/\1/p' addon/blender_manifest.toml)

.PHONY: help setup setup-bpy42 system-deps window-deps test test-fast test-bpy42 mutants lint demo zip bench gallery clean

help:
	@echo "make demo    render the Dervish through headless Blender into out/dervish.png"
	@echo "make test    set up, lint and run the whole test suite (bpy 5.3 and bpy 4.2)"
	@echo "make mutants break the renderer in scratch copies: the tests must catch every breakage"
	@echo "make bench   accuracy/time, speed vs seed, compile-time and mesh-bake benchmarks into bench/"
	@echo "make zip     build dist/algebraic_surfaces-$(VERSION).zip"

# $(call apt_install,PACKAGES,APT_OPTIONS): install the Debian packages missing (as root), else warn.
define apt_install
	@missing=""; for p in $(1); do dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	if [ -n "$$missing" ]; then \
	  if [ "$$(id -u)" = 0 ]; then \
	    echo "installing$$missing"; apt-get update -qq && \
	    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $(2) $$missing >/dev/null; \
	  else echo "warning: missing Debian packages$$missing (run as root to install them)"; fi; \
	fi
endef

system-deps:
	$(call apt_install,$(APT_PACKAGES))

window-deps:
	$(call apt_install,$(WINDOW_PACKAGES),--no-install-recommends)

$(VENV)/.stamp: requirements.txt
	@test -n "$(PYTHON313)" || { echo "error: Python 3.13 not found (pyenv prefix 3.13.0, or python3.13 on PATH)"; exit 1; }
	@test -x $(PY) || $(PYTHON313) -m venv $(VENV)
	$(PY) -m pip install -q --disable-pip-version-check -r requirements.txt
	@touch $@

$(VENV42)/.stamp: requirements-bpy42.txt
	@test -n "$(PYTHON311)" || { echo "error: Python 3.11 not found (pyenv prefix 3.11.7, or python3.11 on PATH)"; exit 1; }
	@test -x $(VENV42)/bin/python || $(PYTHON311) -m venv $(VENV42)
	$(VENV42)/bin/python -m pip install -q --disable-pip-version-check -r requirements-bpy42.txt
	@touch $@

setup: system-deps $(VENV)/.stamp
setup-bpy42: system-deps $(VENV42)/.stamp

lint: setup
	$(VENV)/bin/ruff check addon blender_tests bench
	$(VENV)/bin/ruff format --check addon blender_tests bench

test-fast: setup
	$(PY) -m pytest -q blender_tests

# Under `make test` no test may be skipped but for jsurf's files absent beside the checkout, and a
# bpy that cannot be imported is an error (blender_tests/conftest.py).
STRICT := ALGEBRAIC_SURFACES_STRICT=1

test-bpy42: setup-bpy42 zip
	$(STRICT) $(VENV42)/bin/python -m pytest -q -n 2 --dist loadfile blender_tests/test_blender_*.py

# Two workers (pytest-xdist, one per core of a two-core machine), each test file on one of them.
test: lint zip window-deps
	$(STRICT) $(PY) -m pytest -q -n 2 --dist loadfile blender_tests
	$(MAKE) --no-print-directory test-bpy42

# Realistic breakages, each in a scratch copy: the tests named for each must fail (out/mutants.md).
mutants: setup
	$(PY) -m blender_tests.mutants --report out/mutants.md

demo: setup
	$(PY) -m addon render --preset dervish --engine blender --out out/dervish.png --stats out/dervish.json

zip: setup
	$(PY) -m addon.build_zip dist/algebraic_surfaces-$(VERSION).zip

bench: setup
	$(PY) -m bench.run
	$(PY) -m bench.closeup
	$(PY) -m bench.bake
	$(PY) -m bench.redraw
	$(PY) -m bench.performance
	$(PY) -m bench.branches

gallery: setup
	$(PY) -m bench.gallery docs/gallery.png
	$(PY) -m bench.bake_picture docs/bake.png
	$(PY) -m bench.bake_picture docs/bake_steiner.png --preset steiner_roman --resolution 128
	$(PY) -m bench.closeup --picture docs/closeup.png

clean:
	rm -rf dist out .pytest_cache
