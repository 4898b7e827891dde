#!/bin/sh
# Install the build into a scratch root, then compile and run a user program against it with
# nothing but `pkg-config --cflags --libs wear`.
set -eu
build=$1
src=$2
stage=$(mktemp -d)
trap 'rm -rf "$stage"' EXIT
meson install -C "$build" --destdir "$stage" --no-rebuild --quiet >/dev/null
pc=$(find "$stage" -name wear.pc | head -n 1)
[ -n "$pc" ] || { echo "wear.pc was not installed"; exit 1; }
export PKG_CONFIG_PATH=$(dirname "$pc")
export PKG_CONFIG_SYSROOT_DIR=$stage
flags=$(pkg-config --cflags --libs wear)
cc -std=c11 -o "$stage/user_program" "$src" $flags
libdir=$(pkg-config --variable=libdir wear)
case "$libdir" in "$stage"*) ;; *) libdir="$stage$libdir" ;; esac  # pkgconf may add the sysroot
LD_LIBRARY_PATH="$libdir" "$stage/user_program"
