#!/usr/bin/env bash
# `pip install .` as a user runs it: a fresh venv of PYTHON (with --system-site-packages, so
# Debian's python3-numpy serves it), the checkout ROOT installed into it through
# pyproject.toml (scikit-build-core from PyPI), then `import tclvm` from a folder outside
# the checkout. The installed module must be the venv's, report the CMake project's
# version, and compute what the build tree's module (BUILD/python) computes.
#   pip_install.sh ROOT BUILD PYTHON
# It builds the library a second time, which ccache makes a matter of seconds when BUILD was
# built with it (scripts/build.sh does, where ccache is installed): the wheel's CMake build
# uses BUILD's compiler and launcher and lives in BUILD/pip-wheel, one level below BUILD like
# BUILD's own lib/, tools/, python/, so that every compile command reads as BUILD's does
# (ccache's hash has the compiler's name and, under its base_dir, paths relative to the
# working directory). Then it runs by default; without ccache (a full build, up to half an
# hour on 2 cores) only with TCLVM_PIP_INSTALL_TEST=1. TCLVM_PIP_INSTALL_TEST=0 skips it.
# Exit 77 (ctest: skipped) when skipped, when PYTHON cannot make a venv, or when PyPI cannot
# be reached.
set -euo pipefail
root=$1 build=$2 python=$3
here="$(cd "$(dirname "$0")" && pwd)"
work="$build/pip-install"
skip() { echo "skipped: $*"; exit 77; }

# BUILD's compiler and launcher, as its CMake cache has them.
cache_value() { sed -n "s/^$1:[A-Z]*=//p" "$build/CMakeCache.txt" | head -1; }
cxx="$(cache_value CMAKE_CXX_COMPILER)" launcher="$(cache_value CMAKE_CXX_COMPILER_LAUNCHER)"
[[ -n $cxx ]] || { echo "pip_install: no CMAKE_CXX_COMPILER in $build/CMakeCache.txt" >&2; exit 1; }
case "${TCLVM_PIP_INSTALL_TEST:-}" in
  0) skip "TCLVM_PIP_INSTALL_TEST=0" ;;
  1) ;;
  "") [[ $(basename "$launcher") == ccache ]] ||
        skip "$build is built without ccache, so this is a second full build of the library: run it with TCLVM_PIP_INSTALL_TEST=1 ctest -L install" ;;
  *) echo "pip_install: TCLVM_PIP_INSTALL_TEST='$TCLVM_PIP_INSTALL_TEST': use 1 (run) or 0 (skip)" >&2; exit 1 ;;
esac
"$python" -c "import ensurepip, venv" 2>/dev/null || skip "$python cannot make a venv (Debian: apt-get install python3-venv)"
rm -rf "$work/venv" "$work/probe"
mkdir -p "$work"
"$python" -m venv --system-site-packages "$work/venv"
pip=("$work/venv/bin/pip" --disable-pip-version-check)
# Debian 12 has no scikit-build-core package: pip's isolated build fetches it from PyPI.
"${pip[@]}" download --quiet --no-deps -d "$work/probe" "scikit-build-core>=0.10" >/dev/null 2>&1 ||
  skip "PyPI is not reachable (pip install . fetches scikit-build-core from it)"

settings=(--config-settings=build-dir="$build/pip-wheel" --config-settings=cmake.define.CMAKE_CXX_COMPILER="$cxx")
[[ -n $launcher ]] && settings+=(--config-settings=cmake.define.CMAKE_CXX_COMPILER_LAUNCHER="$launcher")
start=$SECONDS
echo "pip install $root into $work/venv (CMake build in $build/pip-wheel, $cxx${launcher:+ through $launcher}) ..."
"${pip[@]}" install --quiet "${settings[@]}" "$root"
echo "pip install took $((SECONDS - start)) s"

outside="$(mktemp -d)"
trap 'rm -rf "$outside"' EXIT
cp "$here/module_check.py" "$outside/"
cd "$outside"
installed="$(env -u PYTHONPATH "$work/venv/bin/python" module_check.py)"
in_tree="$(PYTHONPATH="$build/python" "$python" module_check.py)"
echo "installed: $installed"
echo "build tree: $in_tree"
version="$(sed -n 's/^project(tclvm VERSION \([0-9.]*\).*/\1/p' "$root/CMakeLists.txt")"
"$python" "$here/compare.py" "$installed" "$in_tree" "$work/venv" "$version"
