#!/usr/bin/env bash
# Installs the Debian 12 packages fling needs to build, test and benchmark (and, for `make fuzz`, clang-14 with
# libFuzzer and the sanitizer runtimes, and clang's OpenMP; for `make sanitize`, g++ 12's ASan and UBSan
# runtimes, which build-essential already pulls in through libgcc-12-dev: named so that they are checked).
# Does nothing when they are all present. Needs root (or sudo) only when something is missing.
# The browser viewer (web/viewer) also needs Node.js and npm, which these machines already have (nodejs from
# NodeSource, npm with it, not as Debian packages): they are checked, not installed. Its npm packages come
# from web/viewer/package-lock.json by `npm ci` during the build; chromium runs the browser tests and
# `fling render`.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libeigen3-dev libsuitesparse-dev
  nlohmann-json3-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  liburdfdom-dev libtinyxml-dev liborocos-kdl-dev libkdl-parser-dev
  coinor-libipopt-dev
  python3 python3-dev pybind11-dev python3-numpy python3-pytest python3-matplotlib
  libopenblas0-pthread
  chromium
  clang-14 libclang-rt-14-dev libomp-14-dev
  libasan8 libubsan1
)

for tool in node npm; do
  if ! command -v "$tool" > /dev/null; then
    echo "install-deps: warning: $tool not found: the browser viewer needs Node.js and npm" \
         "(Debian: apt-get install nodejs npm), or configure with -DFLING_BUILD_VIEWER=OFF" >&2
  fi
done

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
