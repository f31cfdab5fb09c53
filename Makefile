# bikegen -- see README.md. Every target bootstraps its own virtual environment.
PYTHON ?= python3
VENV   ?= .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.bikegen-installed
CC     ?= cc
CSTRICT := -std=c99 -Wall -Wextra -Werror -pedantic
GEN_C  := generated/c/bikegen_whipple.c generated/c/bikegen_whipple.h
# the hand-written numerics the generated C calls, compiled into every C program
CSRC   := $(wildcard csrc/*.c) $(wildcard csrc/*.h)
CSRC_C := $(wildcard csrc/*.c)
BUILD  := build/c

.PHONY: all derive derive-check test test-c test-py demo bench clean lib sanitize

all: test

$(STAMP): pyproject.toml setup.py
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip "setuptools>=68" wheel
	$(PY) -m pip install -q -e '.[derive,test,figures]'
	touch $@

# (re)build the compiled kernels in place after generated/ changes
lib: $(STAMP)
	$(PY) setup.py -q build_ext --inplace

# make derive, in two cached stages:
#   expressions (SymPy derivations, CasADi functions, claims ledger -> build/expressions/*.pickle)
#     re-run only when a file in derive/ or the toolchain pins changed;
#   render (templates -> generated/, then the C library) re-run when a template changed too.
EXPR_INPUTS   := $(shell find derive -type f -not -path '*__pycache__*') pyproject.toml
EXPR_STAMP    := build/expressions.stamp
RENDER_INPUTS := $(shell find templates -type f)
DERIVE_STAMP  := build/derive.stamp

derive: $(DERIVE_STAMP)

$(EXPR_STAMP): $(STAMP) $(EXPR_INPUTS)
	$(PY) -m derive.codegen --expressions
	mkdir -p build && touch $@

$(DERIVE_STAMP): $(EXPR_STAMP) $(RENDER_INPUTS)
	$(PY) -m derive.codegen
	$(MAKE) --no-print-directory lib
	mkdir -p build && touch $@

# CI: re-derive from scratch (no cache) and compare with the committed generated/
derive-check: $(STAMP)
	$(PY) -m derive.codegen --check --no-cache

$(BUILD)/test_whipple: tests/c/test_whipple.c $(GEN_C) $(CSRC)
	mkdir -p $(BUILD)
	$(CC) $(CSTRICT) -O2 -Igenerated/c -Icsrc -Itests/c -o $@ tests/c/test_whipple.c generated/c/bikegen_whipple.c $(CSRC_C) -lm

$(BUILD)/weave_speed: examples/c/weave_speed.c $(GEN_C) $(CSRC)
	mkdir -p $(BUILD)
	$(CC) $(CSTRICT) -O2 -Igenerated/c -Icsrc -o $@ examples/c/weave_speed.c generated/c/bikegen_whipple.c $(CSRC_C) -lm

test-c: $(STAMP) $(BUILD)/test_whipple $(BUILD)/weave_speed
	$(PY) tests/c/reference_input.py | $(BUILD)/test_whipple
	$(BUILD)/weave_speed

test-py: lib
	$(PY) -m pytest -q

test: test-c test-py

demo: lib
	$(PY) -m bikegen.demo --out out

BENCH_STAMP := $(VENV)/.bikegen-bench-installed
$(BENCH_STAMP): $(STAMP)
	$(PY) -m pip install -q -e '.[bench]'
	touch $@

bench: lib $(BENCH_STAMP)
	$(PY) bench/run.py

# the C tests under AddressSanitizer + UndefinedBehaviorSanitizer, and under valgrind memcheck
SAN := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g
$(BUILD)/test_whipple_san: tests/c/test_whipple.c $(GEN_C) $(CSRC)
	mkdir -p $(BUILD)
	$(CC) $(CSTRICT) -O1 $(SAN) -Igenerated/c -Icsrc -Itests/c -o $@ tests/c/test_whipple.c generated/c/bikegen_whipple.c $(CSRC_C) -lm

$(BUILD)/test_whipple_nonlinear_san: tests/c/test_whipple_nonlinear.c generated/c/bikegen_whipple_nonlinear.c $(CSRC)
	mkdir -p $(BUILD)
	$(CC) $(CSTRICT) -O1 $(SAN) -Igenerated/c -Icsrc -o $@ tests/c/test_whipple_nonlinear.c generated/c/bikegen_whipple_nonlinear.c $(CSRC_C) -lm

$(BUILD)/test_plant_san: tests/c/test_plant.c generated/c/bikegen_plant.c $(CSRC)
	mkdir -p $(BUILD)
	$(CC) $(CSTRICT) -O1 $(SAN) -Igenerated/c -Icsrc -o $@ tests/c/test_plant.c generated/c/bikegen_plant.c $(CSRC_C) -lm

sanitize: $(STAMP) $(BUILD)/test_whipple_san $(BUILD)/test_whipple $(BUILD)/test_whipple_nonlinear_san $(BUILD)/test_whipple_nonlinear $(BUILD)/test_plant_san $(BUILD)/test_plant
	$(PY) tests/c/reference_input.py | $(BUILD)/test_whipple_san
	$(PY) tests/c/reference_input.py | valgrind -q --error-exitcode=3 --leak-check=full $(BUILD)/test_whipple
	$(PY) tests/c/reference_input.py | $(BUILD)/test_whipple_nonlinear_san
	$(PY) tests/c/reference_input.py | valgrind -q --error-exitcode=3 --leak-check=full $(BUILD)/test_whipple_nonlinear
	$(BUILD)/test_plant_san
	valgrind -q --error-exitcode=3 --leak-check=full $(BUILD)/test_plant

clean:
	rm -rf build out .pytest_cache

# nonlinear Whipple kernels: C test program, run by `make test-c`
.PHONY: test-c-nonlinear
test-c: test-c-nonlinear
$(BUILD)/test_whipple_nonlinear: tests/c/test_whipple_nonlinear.c generated/c/bikegen_whipple_nonlinear.c generated/c/bikegen_whipple_nonlinear.h $(CSRC)
	mkdir -p $(BUILD)
	$(CC) $(CSTRICT) -O2 -Igenerated/c -Icsrc -o $@ tests/c/test_whipple_nonlinear.c generated/c/bikegen_whipple_nonlinear.c $(CSRC_C) -lm
test-c-nonlinear: $(STAMP) $(BUILD)/test_whipple_nonlinear
	$(PY) tests/c/reference_input.py | $(BUILD)/test_whipple_nonlinear

# controller plant (Chidzonga & Eitelberg): C test program, run by `make test-c`
.PHONY: test-c-plant
test-c: test-c-plant
$(BUILD)/test_plant: tests/c/test_plant.c generated/c/bikegen_plant.c generated/c/bikegen_plant.h $(CSRC)
	mkdir -p $(BUILD)
	$(CC) $(CSTRICT) -O2 -Igenerated/c -Icsrc -o $@ tests/c/test_plant.c generated/c/bikegen_plant.c $(CSRC_C) -lm
test-c-plant: $(STAMP) $(BUILD)/test_plant
	$(BUILD)/test_plant

# sensitivity kernels: C test program (finite differences of the plain kernels), in test-c and sanitize
SENS_C := generated/c/bikegen_whipple_sensitivity.c generated/c/bikegen_whipple.c
.PHONY: test-c-sensitivity
test-c: test-c-sensitivity
$(BUILD)/test_whipple_sensitivity: tests/c/test_whipple_sensitivity.c $(SENS_C) generated/c/bikegen_whipple_sensitivity.h $(CSRC)
	mkdir -p $(BUILD)
	$(CC) $(CSTRICT) -O2 -Igenerated/c -Icsrc -o $@ tests/c/test_whipple_sensitivity.c $(SENS_C) $(CSRC_C) -lm
$(BUILD)/test_whipple_sensitivity_san: tests/c/test_whipple_sensitivity.c $(SENS_C) $(CSRC)
	mkdir -p $(BUILD)
	$(CC) $(CSTRICT) -O1 $(SAN) -Igenerated/c -Icsrc -o $@ tests/c/test_whipple_sensitivity.c $(SENS_C) $(CSRC_C) -lm
test-c-sensitivity: $(STAMP) $(BUILD)/test_whipple_sensitivity
	$(PY) tests/c/reference_input.py | $(BUILD)/test_whipple_sensitivity
sanitize: sanitize-sensitivity
.PHONY: sanitize-sensitivity
sanitize-sensitivity: $(STAMP) $(BUILD)/test_whipple_sensitivity_san $(BUILD)/test_whipple_sensitivity
	$(PY) tests/c/reference_input.py | $(BUILD)/test_whipple_sensitivity_san
	$(PY) tests/c/reference_input.py | valgrind -q --error-exitcode=3 --leak-check=full $(BUILD)/test_whipple_sensitivity
