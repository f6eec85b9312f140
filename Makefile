# NomoFC top-level commands. Every target installs what is missing first, so each works on a
# fresh Debian 12 machine. PRESET selects the CMake preset (release, debug, asan).
PRESET ?= release
BUILD_DIR := build/$(PRESET)
JOBS ?= 2
# Seconds of libFuzzer on the wire codecs during `make test` (clang, ASan + UBSan).
FUZZ_SECONDS ?= 60

.PHONY: all deps configure build test fuzz bench match physics-report demo format check-layering clean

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

# The main job: a full 2 x 300 s game, 11 NomoFC agents against 11 of the chase baseline, on the
# embedded simulator in sync mode. Prints a progress line and the final score; the match record
# (JSON), the match report (report.html), the monitor log and every process's log go to MATCH_OUT.
MATCH_OUT ?= $(BUILD_DIR)/match
MATCH_PLAYERS ?= 11
MATCH_DURATION ?= 600
MATCH_ARGS ?=
match: build
	@$(BUILD_DIR)/bin/nomo-match --players $(MATCH_PLAYERS) --duration $(MATCH_DURATION) --left nomo --right chase \
	  --out $(MATCH_OUT) --report $(MATCH_ARGS)

# One robot walking over TCP, printed with the simulator's ground truth.
demo: build
	@$(BUILD_DIR)/bin/nomo-sim demo --seconds 15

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
