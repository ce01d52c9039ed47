#!/usr/bin/env bash
# Installs the build tree BUILD into a fresh prefix, then configures, builds and runs tests/consumer against it:
# find_package(fling) from an installed tree, as a user's project would.
set -euo pipefail
build=$1
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d "${TMPDIR:-/tmp}/fling-consumer.XXXXXX")
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
cmake -S "$here" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release > "$work/configure.log" \
  || { cat "$work/configure.log"; exit 1; }
cmake --build "$work/build" > "$work/build.log" || { cat "$work/build.log"; exit 1; }
"$work/build/consumer"
# The installed Python package imports from the prefix alone (no build tree on the path).
site=$(find "$work/prefix" -type d -name dist-packages | head -n 1)
if [ -n "$site" ]; then
  (cd "$work" && PYTHONPATH="$site" "${PYTHON:-/usr/bin/python3}" -c "import fling; print('python:', fling.__file__)")
fi
