#!/usr/bin/env bash
# headers.sh — every header compiles on its own (it includes what it uses).
# usage: headers.sh CC SRCDIR BUILDDIR
set -u
cc=$1 src=$2 bld=$3
n=0 bad=0
for h in "$src"/src/*/*.h "$src"/drivers/*.h; do
    n=$((n + 1))
    if ! printf '#include "%s"\n' "$h" | "$cc" -std=c11 -Wall -Wextra -Werror -D_POSIX_C_SOURCE=200809L \
        -I"$src" -I"$src/src" -I"$bld" -include "$bld/sl_version.h" -fsyntax-only -x c - ; then
        echo "FAIL: $h does not compile on its own" >&2
        bad=$((bad + 1))
    fi
done
echo "headers: $n headers, $bad failed"
[ "$bad" -eq 0 ] && [ "$n" -gt 0 ]
