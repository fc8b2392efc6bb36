# The two set-up commands of README.md:
#   make run    install, then run the main job (the full tabletop scene)
#   make test   install (Python packages, and Debian's chromium for the browser tests), then run the tests
VENV ?= .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed

.PHONY: run test install chromium

install: $(STAMP)

$(STAMP): pyproject.toml
	test -x $(PY) || python3 -m venv $(VENV)
	$(PY) -m pip install -q --disable-pip-version-check -e '.[test]'
	touch $(STAMP)

run: install
	$(VENV)/bin/testbed run $(ARGS)

test: install chromium
	$(PY) -m pytest -q $(ARGS)

# Debian's chromium for the browser tests (root, or sudo where there is one)
chromium:
	@command -v chromium >/dev/null || { SUDO=$$(command -v sudo || true); \
	  $$SUDO apt-get update -q && DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -q chromium; }
