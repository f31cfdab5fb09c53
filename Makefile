# bikegen -- see README.md. Every target bootstraps its own virtual environment.
PYTHON ?= python3
VENV   ?= .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.bikegen-installed
CC     ?= cc
CSTRICT := -std=c99 -Wall -Wextra -Werror -pedantic
BUILD  := build/c

.PHONY: all derive derive-check test test-c test-py test-browser demo bench clean lib sanitize

all: test

# two stages: the run time and figures (all `make demo` needs), then the derive and test
# toolchains (make test, make derive)
RUNTIME := $(VENV)/.bikegen-runtime-installed
$(RUNTIME): pyproject.toml setup.py
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip "setuptools>=77" wheel
	$(PY) -m pip install -q -e '.[figures]'
	touch $@

$(STAMP): $(RUNTIME)
	$(PY) -m pip install -q -e '.[derive,test,figures]'
	touch $@

# (re)build the compiled kernels in place after generated/ changes
lib: $(STAMP)
	$(PY) setup.py -q build_ext --inplace

# make derive, in two cached stages:
#   expressions (SymPy derivations, CasADi functions, claims ledger -> build/expressions/*.pickle)
#     re-run only when a file in derive/ or numerics/ (procedures derive/ imports) or the
#     toolchain pins changed;
#   render (templates -> generated/, then the C library) re-run when a template changed too.
EXPR_INPUTS   := $(shell find derive numerics -type f -not -path '*__pycache__*') pyproject.toml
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
# (from scratch: an empty expression cache, which it fills, so that the suite's stale check
# renders from these expressions instead of deriving a second time)
derive-check: $(STAMP)
	rm -rf build/expressions
	$(PY) -m derive.codegen --check

# the suite on every CPU; the tests that share a derivation run on one worker (xdist groups).
# First the expression stage of make derive (from scratch when derive/ changed or on a fresh
# clone; nothing when the cache is current, as after make derive or CI's derive-check): the
# suite's stale check renders generated/ from those expressions and the claims tests take the
# ledger's rows from them, so one make test derives everything once
test-py: lib $(EXPR_STAMP)
	$(PY) -m pytest -q -n auto --dist loadgroup -m "not browser"

# the explorer in headless Chromium (Debian's chromium and chromium-driver must be installed:
# apt-get install chromium chromium-driver); not part of make test (.ci/run runs it after it,
# with BIKEGEN_REQUIRE_BROWSER=1: a missing browser fails instead of skipping)
BROWSER_STAMP := $(VENV)/.bikegen-browser-installed
$(BROWSER_STAMP): $(STAMP)
	$(PY) -m pip install -q -e '.[explore,browser]'
	touch $@

test-browser: lib $(BROWSER_STAMP)
	$(PY) -m pytest -q -p no:xdist -m browser tests/test_explore_browser.py

test: test-c test-py

demo: $(RUNTIME)
	$(PY) setup.py -q build_ext --inplace
	$(PY) -m bikegen.demo --out out

BENCH_STAMP := $(VENV)/.bikegen-bench-installed
$(BENCH_STAMP): $(STAMP)
	$(PY) -m pip install -q -e '.[bench,explore]'
	$(PY) -m pip install -q --no-deps opty==1.5.0 symbrim==0.1.0
	touch $@

bench: lib $(BENCH_STAMP)
	OPENBLAS_NUM_THREADS=1 $(PY) bench/run.py
	$(PY) bench/optimal.py --plot docs/lane_change.png

clean:
	rm -rf build out .pytest_cache

# ---- C programs: every program in tests/c/ and examples/c/, linked with the generated kernels
# and csrc/ (an archive of their objects, so each program takes the files it uses). Each program
# is built twice from this one list: o2 (-O2; run by test-c, and under valgrind memcheck by
# sanitize) and san (AddressSanitizer + UBSan, -O1; run by sanitize). The programs in
# C_REFERENCE read the benchmark reference written by tests/c/reference_input.py on stdin,
# test_whipple_rider_lean the leaning rider's written by tests/c/rider_lean_input.py.
C_PROGRAMS  := $(sort $(basename $(notdir $(wildcard tests/c/*.c examples/c/*.c))))
C_REFERENCE := test_whipple test_whipple_nonlinear test_whipple_sensitivity
C_LIB_SRC   := $(wildcard generated/c/*.c csrc/*.c)
C_HEADERS   := $(wildcard generated/c/*.h csrc/*.h tests/c/*.h)
C_INCLUDE   := -Igenerated/c -Icsrc -Itests/c
C_BUILDS    := o2 san
FLAGS_o2    := -O2
FLAGS_san   := -O1 -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g
VALGRIND    := valgrind -q --error-exitcode=3 --leak-check=full
vpath %.c generated/c csrc tests/c examples/c

# the rules of one build $(1): objects, the archive of the kernels and csrc/, programs
define c_build
$(BUILD)/$(1)/%.o: %.c $(C_HEADERS)
	@mkdir -p $$(@D)
	$(CC) $(CSTRICT) $(FLAGS_$(1)) $(C_INCLUDE) -c -o $$@ $$<
$(BUILD)/$(1)/libbikegen.a: $(patsubst %.c,$(BUILD)/$(1)/%.o,$(notdir $(C_LIB_SRC)))
	rm -f $$@
	$(AR) rcs $$@ $$^
$(BUILD)/$(1)/bin/%: $(BUILD)/$(1)/%.o $(BUILD)/$(1)/libbikegen.a
	@mkdir -p $$(@D)
	$(CC) $(CSTRICT) $(FLAGS_$(1)) -o $$@ $$^ -lm
endef
$(foreach b,$(C_BUILDS),$(eval $(call c_build,$(b))))
# (kept: make would delete these intermediate files of the chains above)
.SECONDARY: $(foreach b,$(C_BUILDS),$(C_PROGRAMS:%=$(BUILD)/$(b)/%.o) $(C_PROGRAMS:%=$(BUILD)/$(b)/bin/%))

# the script that writes each program's input (the leaning rider's: BicycleParameters' matrices
# and their eigenvalues by mpmath)
$(foreach p,$(C_REFERENCE),$(eval C_INPUT_$(p) := tests/c/reference_input.py))
C_INPUT_test_whipple_rider_lean := tests/c/rider_lean_input.py

# `$(call reference,program)`: the pipe that feeds a program its input, if it reads any
reference = $(if $(C_INPUT_$(1)),$(PY) $(C_INPUT_$(1)) |)

run-%: $(STAMP) $(BUILD)/o2/bin/%
	$(call reference,$*) $(BUILD)/o2/bin/$*
sanitize-%: $(STAMP) $(BUILD)/san/bin/%
	$(call reference,$*) $(BUILD)/san/bin/$*
valgrind-%: $(STAMP) $(BUILD)/o2/bin/%
	$(call reference,$*) $(VALGRIND) $(BUILD)/o2/bin/$*

test-c: $(C_PROGRAMS:%=run-%)
sanitize: $(C_PROGRAMS:%=sanitize-%) $(C_PROGRAMS:%=valgrind-%)
