#!/usr/bin/env bash
# Idempotent set-up for a fresh Debian 12 machine: the Debian packages that are missing, a
# Python virtual environment (.venv) with pinned tools, and a configured, compiled build/.
# Sourced by run-demo and run-tests; safe to run again (it only does what is missing).
set -euo pipefail
top=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$top"

debian_packages=(
  build-essential pkg-config ninja-build cmake patchelf
  python3-dev python3-venv
  libhdf5-dev          # core: HDF5 output (hdf5-serial)
  libsundials-dev      # quench plugin: CVODE + KLU
  libsuitesparse-dev   # elastic plugin: CHOLMOD
  libcgal-dev          # remesh plugin: CGAL (header-only)
  clang libclang-rt-14-dev  # libFuzzer targets, sanitizer runtime
)
missing=()
for p in "${debian_packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing Debian packages: ${missing[*]}"
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The Debian python (3.11): the venv gets meson, meson-python and the runtime packages.
if [ ! -x .venv/bin/python ]; then
  echo "setup: creating .venv"
  /usr/bin/python3 -m venv .venv
fi
stamp=.venv/.requirements-installed
if [ ! -f "$stamp" ] || [ requirements.txt -nt "$stamp" ]; then
  echo "setup: installing Python packages into .venv"
  .venv/bin/python -m pip install -q --upgrade pip
  .venv/bin/python -m pip install -q -r requirements.txt
  touch "$stamp"
fi
export PATH="$top/.venv/bin:$PATH"

if [ ! -f build/build.ninja ]; then
  meson setup build
fi
meson compile -C build
