# bikegen -- see README.md. Every target bootstraps its own virtual environment.
PYTHON ?= python3
VENV   ?= .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.bikegen-installed
CC     ?= cc
CSTRICT := -std=c99 -Wall -Wextra -Werror -pedantic
GEN_C  := generated/c/bikegen_whipple.c generated/c/bikegen_whipple.h
BUILD  := build/c

.PHONY: all derive derive-check test test-c test-py demo bench clean lib

all: test

$(STAMP): pyproject.toml setup.py
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip "setuptools>=68" wheel
	$(PY) -m pip install -q -e '.[derive,test,figures]'
	touch $@

# (re)build the compiled kernels in place after generated/ changes
lib: $(STAMP)
	$(PY) setup.py -q build_ext --inplace

derive: $(STAMP)
	$(PY) -m derive.codegen
	$(MAKE) --no-print-directory lib

derive-check: $(STAMP)
	$(PY) -m derive.codegen --check

$(BUILD)/test_whipple: tests/c/test_whipple.c $(GEN_C)
	mkdir -p $(BUILD)
	$(CC) $(CSTRICT) -O2 -Igenerated/c -o $@ tests/c/test_whipple.c generated/c/bikegen_whipple.c -lm

test-c: $(STAMP) $(BUILD)/test_whipple
	$(PY) tests/c/reference_input.py | $(BUILD)/test_whipple

test-py: lib
	$(PY) -m pytest -q

test: test-c test-py

demo: lib
	$(PY) -m bikegen.demo --out out

bench: lib
	$(PY) bench/run.py

clean:
	rm -rf build out .pytest_cache
