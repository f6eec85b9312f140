# NomoFC top-level commands. Every target installs what is missing first, so each works on a
# fresh Debian 12 machine. PRESET selects the CMake preset (release, debug, asan).
PRESET ?= release
BUILD_DIR := build/$(PRESET)
JOBS ?= 2
# Seconds of libFuzzer on the wire codecs during `make test` (clang, ASan + UBSan).
FUZZ_SECONDS ?= 60

.PHONY: all deps configure build test fuzz bench match physics-report format check-layering clean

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

# The most complete end-to-end job so far: the embedded simulator with one robot walking over TCP
# (CPG walk, a turn on the spot), then every real-server physics experiment replayed and compared.
match: build
	@$(BUILD_DIR)/bin/nomo-sim demo --seconds 15
	@$(MAKE) --no-print-directory physics-report

physics-report: build
	@mkdir -p $(BUILD_DIR)/physics
	@set -e; for f in ../shared/traces/physics/*.jsonl; do \
	  n=$$(basename $$f .jsonl); v=""; [ "$$n" = E5_ball_roll ] && v="--ball-vel 3 0 0"; \
	  $(BUILD_DIR)/bin/nomo-sim replay $$f --out $(BUILD_DIR)/physics/$$n.jsonl $$v >/dev/null; done
	@/usr/bin/python3 tools/compare_physics.py ../shared/traces/physics $(BUILD_DIR)/physics --plots docs/physics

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
