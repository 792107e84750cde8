# lib.sh — what the shell tests share: a scratch folder, counted checks, and
# `expect CODE SUBSTRING CMD...` for an exit code and a message on stderr,
# and the sqlite3 shell with a busy timeout.
# Sourced by a test after it sets SL; ends with `finish NAME`.
set -u
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
cd "$T" || exit 1
fails=0 checks=0
ok() { checks=$((checks + 1)); }
no() { checks=$((checks + 1)); fails=$((fails + 1)); echo "FAIL: $*" >&2; }
check() { if eval "$1"; then ok; else no "$1"; fi; }
expect() {
    local code=$1 msg=$2; shift 2
    "$@" >out.txt 2>err.txt; local rc=$?
    if [ "$rc" -ne "$code" ]; then no "exit $rc (want $code): $*"; cat err.txt >&2; return; fi
    if ! grep -qF -- "$msg" err.txt; then no "stderr lacks '$msg': $*"; cat err.txt >&2; return; fi
    ok
}
# the sqlite3 shell waits for shakelab's locks like shakelab waits for its
# (a pipeline runs both at once: `$SL runs | grep "$(q ...)"`)
sqlite3() { command sqlite3 -cmd ".timeout 10000" "$@"; }
finish() {
    echo "$1: $checks checks, $fails failed"
    [ "$fails" -eq 0 ] && [ "$checks" -gt 0 ]
}
