#!/usr/bin/env bash
# test_threads.sh — the threaded parts on several threads: SIMQKE motions
# and a campaign give the same bytes with 1 thread and with 4 (the work is
# shared, every result has its own slot). Built with -Db_sanitize=thread
# (.ci/test's build-tsan), the same commands are ThreadSanitizer's: any race
# it sees ends the command with exit 66.
# usage: test_threads.sh SHAKELAB
SL=$(realpath "$1")
. "$(dirname "$0")/lib.sh"
export TSAN_OPTIONS="halt_on_error=1 exitcode=66 ${TSAN_OPTIONS:-}"

for t in 1 4; do
    check '$SL --db t$t.db motion generate --name m --count 24 --duration 4 --seed 11 --threads $t >/dev/null'
    check '$SL --db t$t.db predict --motions m --mu-d 0.1,0.2 --hpga 0.2:1.0:0.2 --k 0,1/3 --threads $t --csv >p$t.csv'
done
check '[ "$(sqlite3 t1.db "SELECT hex(acc_ms2) FROM motion ORDER BY idx")" = "$(sqlite3 t4.db "SELECT hex(acc_ms2) FROM motion ORDER BY idx")" ]'
check '[ "$(sqlite3 t1.db "SELECT count(*), sum(peak_disp_m), group_concat(hex(peak_disp_m), \"\") FROM prediction")" = "$(sqlite3 t4.db "SELECT count(*), sum(peak_disp_m), group_concat(hex(peak_disp_m), \"\") FROM prediction")" ]'
check 'cmp -s p1.csv p4.csv'
check '[ "$(sqlite3 t4.db "SELECT count(*) FROM prediction")" = $((24 * 2 * 5 * 2)) ]'

finish test_threads
