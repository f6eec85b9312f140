#!/usr/bin/env bash
# Installs the Debian 12 packages NomoFC needs, only those that are missing.
# Idempotent: a second run installs nothing. Runs apt-get as root or through sudo.
set -euo pipefail

packages=(
  # toolchain
  cmake g++ ninja-build ccache make pkg-config clang clang-format libclang-rt-14-dev
  # libraries (see docs in README: every one is a Debian 12 package)
  libeigen3-dev libboost-dev libboost-system-dev libompl-dev libceres-dev libbox2d-dev libode-dev
  libgtest-dev libgmock-dev libbenchmark-dev libtomlplusplus-dev libcli11-dev libspdlog-dev
  libfmt-dev nlohmann-json3-dev libzmq3-dev cppzmq-dev libprotobuf-dev protobuf-compiler
  # distributed gait tuning (nomo-gait-tune --mpi)
  openmpi-bin libopenmpi-dev libboost-mpi-dev
  # plots and reference checks
  python3 python3-matplotlib python3-cmaes
  # the viewer's browser test (headless)
  chromium
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q '^install ok installed$'; then
    missing+=("$p")
  fi
done

# The reference MCAP reader for the bus's recording test (npm, from its lock file): Node.js and npm
# from Debian unless the machine has them.
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  missing+=(nodejs npm)
fi

npm_test_deps() {
  local root dir
  root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
  dir="$root/tests/bus/mcap_reference"
  if [ ! -d "$dir/node_modules/@mcap/core" ]; then
    echo "install-deps: npm ci in $dir"
    (cd "$dir" && npm ci --no-audit --no-fund --loglevel=error)
  fi
  # The viewer: three.js and Vite to build it, playwright-core for its browser test.
  dir="$root/viewer"
  if [ ! -f "$dir/node_modules/.package-lock.json" ] || [ "$dir/package-lock.json" -nt "$dir/node_modules/.package-lock.json" ]; then
    echo "install-deps: npm ci in $dir"
    (cd "$dir" && npm ci --no-audit --no-fund --loglevel=error)
  fi
}

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  npm_test_deps
  exit 0
fi

if [ "$(id -u)" -eq 0 ]; then
  sudo_cmd=()
elif command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; then
  sudo_cmd=(sudo)
else
  echo "install-deps: missing packages: ${missing[*]}" >&2
  echo "install-deps: run as root or with password-less sudo, or install them yourself:" >&2
  echo "  apt-get install ${missing[*]}" >&2
  exit 1
fi

echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
npm_test_deps
echo "install-deps: done"
