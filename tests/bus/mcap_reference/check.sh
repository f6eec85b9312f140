#!/usr/bin/env bash
# ctest bus.mcap_reference_reader: writes a sample file and a bus recording with our MCAP writer and reads them back with the
# reference TypeScript reader from npm (@mcap/core, pinned in package-lock.json).
#   check.sh SAMPLE_BINARY WORKDIR
set -euo pipefail

if [[ $# -ne 2 ]]; then
  echo "usage: check.sh SAMPLE_BINARY WORKDIR" >&2
  exit 2
fi
sample_binary=$1
workdir=$2
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)

# A missing reader is a failure, not a skip: the test exists to catch files only our own reader accepts.
if ! command -v node >/dev/null 2>&1; then
  echo "check.sh: node is not installed; run tools/install-deps.sh" >&2
  exit 1
fi
for package in @mcap/core @foxglove/crc; do
  if [[ ! -f "$here/node_modules/$package/package.json" ]]; then
    echo "check.sh: $here/node_modules/$package is missing; run tools/install-deps.sh" \
         "(or: npm ci --prefix $here)" >&2
    exit 1
  fi
done

mkdir -p "$workdir"
"$sample_binary" "$workdir/sample.mcap" "$workdir/sample.json"
node "$here/check.mjs" "$workdir/sample.mcap" "$workdir/sample.json"
# A bus recording (the bus's Recorder, Protobuf schemas embedded): what our reader reads of it is what
# the reference reader reads.
"$sample_binary" --bus-recording "$workdir/bus.mcap"
"$sample_binary" --describe "$workdir/bus.mcap" "$workdir/bus.json"
node "$here/check.mjs" "$workdir/bus.mcap" "$workdir/bus.json"
