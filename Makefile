# tsgflow: the two commands are `make demo` and `make test`.
BUILD   ?= build
JOBS    ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_FLAGS ?=
ifeq ($(CI),true)
CMAKE_FLAGS += -DTSG_WERROR=ON
endif

.PHONY: all deps build demo test test-sanitize test-clang bench memcheck fuzz format format-check clean

all: build

deps:
	@bash scripts/setup-deps

build: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo $(CMAKE_FLAGS) >/dev/null
	@cmake --build $(BUILD) -j $(JOBS)

# The main job: the paper's numerical study, into out/paper/.
demo: build
	@$(BUILD)/tsgflow paper -o out/paper --movies

test: build
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# The same suite under AddressSanitizer + UBSan (second CI stage).
test-sanitize: deps
	@cmake -S . -B build-san -DCMAKE_BUILD_TYPE=Debug -DTSG_SANITIZE=ON $(CMAKE_FLAGS) >/dev/null
	@cmake --build build-san -j $(JOBS)
	@cd build-san && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp:print_suppressions=0 \
	  ctest --output-on-failure -j $(JOBS)

# A clang build with -Wconversion (implicit conversions that may change a value; errors
# under CI like every warning) and its quick tests (third CI stage).
test-clang: deps
	@CC=clang cmake -S . -B build-clang -DCMAKE_BUILD_TYPE=Debug -DTSG_CONVERSION=ON $(CMAKE_FLAGS) >/dev/null
	@cmake --build build-clang -j $(JOBS)
	@cd build-clang && ctest -L quick --output-on-failure -j $(JOBS)

bench: deps
	@TSG_WITH_MUJOCO=1 bash scripts/setup-deps
	@cmake -S . -B build-bench -DCMAKE_BUILD_TYPE=Release -DTSG_BUILD_BENCH=ON >/dev/null
	@cmake --build build-bench -j $(JOBS)
	@bash bench/run.sh build-bench

# The quick C tests (ctest label "quick", tests/CMakeLists.txt) under valgrind memcheck:
# any error or definite/indirect leak fails the test (--error-exitcode); on failure the
# valgrind logs that report something are printed.
MEMCHECK_OPTS = --leak-check=full --errors-for-leak-kinds=definite,indirect \
  --show-leak-kinds=definite,indirect --error-exitcode=1 --num-callers=40 --track-origins=yes
memcheck: build
	@cd $(BUILD) && rm -f Testing/Temporary/MemoryChecker.*.log && \
	  OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 ctest -L quick -T memcheck -j $(JOBS) \
	  --overwrite MemoryCheckCommand=$$(command -v valgrind) \
	  --overwrite "MemoryCheckCommandOptions=$(MEMCHECK_OPTS)" --output-on-failure || { \
	  for f in Testing/Temporary/MemoryChecker.*.log; do \
	    grep -Eq 'ERROR SUMMARY: [1-9]|definitely lost: [1-9]|indirectly lost: [1-9]' $$f && \
	      { echo "==== $$f"; head -80 $$f; }; \
	  done; exit 1; }

# libFuzzer targets for the model loader and the builder API, FUZZ_SECONDS each.
FUZZ_SECONDS ?= 60
fuzz: deps
	@bash fuzz/run.sh $(FUZZ_SECONDS)

# Deliberate physics mutations (sign and factor of each fluid term, the added mass, the
# Munk moment, the ground, the string damping), one at a time on a copy of the tree; fails
# if any survives the test suite (tests/mutate/run.sh; not part of CI, H4).
.PHONY: mutate
mutate:
	@bash tests/mutate/run.sh $(CURDIR)

format:
	@clang-format -i $$(git ls-files '*.c' '*.h')

format-check:
	@clang-format --dry-run -Werror $$(git ls-files '*.c' '*.h')

# ---- bindings (H8): the Python package in $(BUILD)/python, the MEX file in $(BUILD)/octave ----
.PHONY: python octave
python: build
	@PYTHONPATH=$(BUILD)/python /usr/bin/python3 -c 'import tsgflow; print("tsgflow", tsgflow.__version__, "importable from $(BUILD)/python")'
octave: build
	@cmake --build $(BUILD) --target tsgflow_octave && ls $(BUILD)/octave/*.mex
# ---- end bindings ----

clean:
	rm -rf $(BUILD) build-san build-clang build-bench out
