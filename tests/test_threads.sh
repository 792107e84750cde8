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

# reduce --all: the files read and reduced on 1 and on 4 threads give the
# same reductions, to the bit, in the same order (the store is read and
# written on one thread; the spectrum check runs in the workers)
MAP=${SHAKELAB_SOURCE:?}/fixtures/rig.ini
MOT=$SHAKELAB_SOURCE/fixtures/halfsine-0.5g-0.5s.at2
for i in 1 2 3 4 5 6 7; do
    check '$SL --db r.db record --quiet --out runs --channels "$MAP" --hpga 0.5 --k 1/4 \
        --driver "sim:motion=$MOT,mu_d=0.2,noise=0.002,seed=$i,adc_bits=16" >/dev/null'
done
red() { sqlite3 r.db "SELECT run_id, flags, spectrum_input, hex(hpga_ms2), hex(k), hex(peak_disp_m),
    hex(mu_d_identified), hex(spectrum_ratio_mean), hex(spectrum_ratio_max) FROM reduction ORDER BY run_id"; }
for t in 1 4; do
    check '$SL --db r.db reduce --all --threads $t >/dev/null'
    red >red$t.txt
done
check '[ "$(wc -l <red1.txt)" = 7 ] && cmp -s red1.txt red4.txt && grep -q "the driver" red4.txt'

finish test_threads
