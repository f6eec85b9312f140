# NomoFC top-level commands. Every target installs what is missing first, so each works on a
# fresh Debian 12 machine. PRESET selects the CMake preset (release, debug, asan).
PRESET ?= release
BUILD_DIR := build/$(PRESET)
JOBS ?= 2
# Seconds of libFuzzer on the wire codecs during `make test` (clang, ASan + UBSan).
FUZZ_SECONDS ?= 60

.PHONY: all deps configure build test fuzz bench format check-layering clean

all: build

deps:
	@bash tools/install-deps.sh

configure: deps
	@cmake --preset $(PRESET) >/dev/null

build: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)

test: build
	@python3 tools/check_layering.py .
	@bash tools/run-fuzz.sh $(FUZZ_SECONDS)
	@cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

fuzz: deps
	@bash tools/run-fuzz.sh $(FUZZ_SECONDS)

bench: build
	@set -e; for b in $(BUILD_DIR)/bench/nomo-bench-*; do \
	  [ -x "$$b" ] || continue; echo "== $$b"; "$$b" --benchmark_min_time=0.2; done

format: deps
	@git ls-files '*.h' '*.cc' | xargs -r clang-format -i

check-layering:
	@python3 tools/check_layering.py .

clean:
	rm -rf build
