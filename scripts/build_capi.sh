#!/usr/bin/env bash
# Build freightdyn's C/Fortran library for use without Rust: shared and static libraries, the C
# header, the Fortran module (source, and the compiled .mod when gfortran is present) and a
# pkg-config file, in dist/ (or the folder given as the first argument).
#
#   bash scripts/build_capi.sh [DIST]
#   cc -std=c99 host.c $(PKG_CONFIG_PATH=DIST/lib/pkgconfig pkg-config --cflags --libs freightdyn)
#
# Layout: DIST/include/freightdyn.h, DIST/include/freightdyn.f90 (+ freightdyn.mod),
# DIST/lib/libfreightdyn_capi.{so,a}, DIST/lib/pkgconfig/freightdyn.pc, DIST/examples/.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
dist="$(mkdir -p "${1:-$root/dist}" && cd "${1:-$root/dist}" && pwd)"
crate="$root/crates/freightdyn-capi"

cargo build --release -p freightdyn-capi --lib --manifest-path "$root/Cargo.toml"
target="${CARGO_TARGET_DIR:-$root/target}/release"
version="$(sed -n 's/^version = "\(.*\)"/\1/p' "$root/Cargo.toml" | head -n 1)"

mkdir -p "$dist/include" "$dist/lib/pkgconfig" "$dist/examples"
cp "$crate/include/freightdyn.h" "$crate/include/freightdyn.f90" "$dist/include/"
cp "$target/libfreightdyn_capi.so" "$target/libfreightdyn_capi.a" "$dist/lib/"
cp "$crate/examples/wheelset_host.c" "$crate/examples/fastsim_element.f90" "$dist/examples/"
if command -v gfortran >/dev/null 2>&1; then
    (cd "$dist/include" && gfortran -std=f2008 -c freightdyn.f90 -o /dev/null -J .)
fi
cat >"$dist/lib/pkgconfig/freightdyn.pc" <<PC
prefix=$dist
libdir=\${prefix}/lib
includedir=\${prefix}/include

Name: freightdyn
Description: freightdyn C ABI: wheel/rail force element, creep, contact geometry, compiled models (SI units)
Version: $version
Cflags: -I\${includedir}
Libs: -L\${libdir} -Wl,-rpath,\${libdir} -lfreightdyn_capi
Libs.private: -lm -lpthread -ldl
PC
echo "freightdyn C ABI $version in $dist"
echo "compile: cc -std=c99 host.c \$(PKG_CONFIG_PATH=$dist/lib/pkgconfig pkg-config --cflags --libs freightdyn)"
