#!/usr/bin/env bash
# Builds the original ROCKET6G (CADAC++, public in github.com/SwaggyTyrion/CADAC, folder
# example/ROCKET6G) for side-by-side timings (bench/side_by_side.py, make bench CADAC_BIN=...).
# Nothing of it enters this repository: the sources are copied from a checkout the user gives
# into OUT, patched there and compiled there.
#
#   scripts/build-original.sh CADAC_CHECKOUT OUT     # e.g. git clone
#                                                    #   https://github.com/SwaggyTyrion/CADAC
#   make bench CADAC_BIN=OUT/rocket6g_original
#
# Its two header fixes for g++ (the code was written for Visual C++):
#   utility_header.hpp: member declarations qualified with their own class (`Matrix
#     Matrix::diamat_vec(...)` inside class Matrix), which g++ refuses: the qualification goes;
#   global_header.hpp: strcpy without <cstring>, which MSVC's headers bring in: it is included.
# Compiled as the benchmarks compare it: g++ -O2, all translation units at once.
set -euo pipefail
if [[ $# -ne 2 ]]; then
  echo "usage: scripts/build-original.sh CADAC_CHECKOUT OUT" >&2
  exit 2
fi
src="$1/example/ROCKET6G"
out="$2"
if [[ ! -f "$src/utility_header.hpp" || ! -f "$src/global_header.hpp" ]]; then
  echo "build-original: $src: no ROCKET6G sources there (utility_header.hpp, global_header.hpp)" >&2
  exit 2
fi
mkdir -p "$out"
cp "$src"/*.cpp "$src"/*.hpp "$out"/
# Drop the class's own qualification from the declarations inside class Matrix.
sed -i -e 's/\bMatrix::\([A-Za-z_][A-Za-z_0-9]*\) *(/\1(/' \
       -e 's/\(Matrix\|double *&\) *Matrix::operator/\1 operator/' "$out/utility_header.hpp"
# <cstring> before the first include.
sed -i '0,/^#include/s//#include <cstring>\n#include/' "$out/global_header.hpp"
(cd "$out" && g++ -O2 -w -o rocket6g_original ./*.cpp)
echo "build-original: $out/rocket6g_original (run it in a directory holding input.asc and its decks)"
