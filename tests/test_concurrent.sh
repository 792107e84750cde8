#!/usr/bin/env bash
# test_concurrent.sh — the store shared while a large campaign is written:
# a run starts at once (the campaign lets go of the write lock every quarter
# of a second and a waiting command goes first), the campaign is seen by no
# query and no view until it is complete, and one whose writer is killed is
# removed by the next predict. The sqlite3 shell watches from outside.
# usage: test_concurrent.sh SHAKELAB   (env SHAKELAB_SOURCE)
SL=$(realpath "$1")
SRC=${SHAKELAB_SOURCE:?}
. "$(dirname "$0")/lib.sh"
MOT=$SRC/fixtures/halfsine-0.5g-0.5s.at2
MAP=$SRC/fixtures/rig.ini
SIM="sim:motion=$MOT,hpga=0.5,k=0.25,mu_d=0.2,adc_bits=16"

# 1000 short motions; a campaign of 2,000,000 predictions (100 HPGA x 4 k x
# 5 mu_d) takes seconds to write, most of it in the store
$SL --db s.db motion generate --name m --count 1000 --duration 2 --seed 3 >/dev/null || no "generate"
BIG=(predict --motions m --mu-d 0.1,0.2,0.3,0.4,0.5 --hpga 0.01:1.0:0.01 --k 0,0.25,0.5,0.75)
writing() { [ "$(sqlite3 s.db "SELECT count(*) FROM campaign WHERE status = 'writing'")" = 1 ]; }
# wait_writing PID: until the campaign is being written (or PID is gone)
wait_writing() {
    for _ in $(seq 600); do writing && return 0; kill -0 "$1" 2>/dev/null || return 1; sleep 0.05; done
    return 1
}
now_ms() { date +%s%3N; }

# --- a run starts while the campaign is written, and the campaign is not seen
t0=$(now_ms)
$SL --db alone.db record --quiet --driver "$SIM" --channels "$MAP" --out runs || no "record alone"
alone=$(($(now_ms) - t0))
$SL --db s.db "${BIG[@]}" --name big >/dev/null & pid=$!
if wait_writing $pid; then
    # a turn lasts 0.25 s; the store's busy timeout, which an older shakelab
    # ran into, is 5 s. A loaded machine can slow one record by more than a
    # second on its own, so the best of up to three while the campaign is
    # written is judged: a record that waits for the busy timeout is slow
    # every time
    waited=999999 tries=0
    while [ $tries -lt 3 ] && { [ $tries = 0 ] || writing; }; do
        t0=$(now_ms)
        $SL --db s.db record --quiet --driver "$SIM" --channels "$MAP" --out runs ||
            no "record during the campaign's write"
        w=$(($(now_ms) - t0)) tries=$((tries + 1))
        [ "$w" -lt "$waited" ] && waited=$w
        [ "$waited" -lt $((alone + 1000)) ] && break
    done
    check '[ "$waited" -lt $((alone + 1000)) ]'
    echo "test_concurrent: record during the campaign's write: ${waited} ms, best of $tries (alone: ${alone} ms)"
    if writing; then # still being written: no query or view shows it
        expect 1 "no campaign 'big'" $SL --db s.db compare --campaign big
        check '[ "$(sqlite3 s.db "SELECT count(*) FROM cell_prediction")" = 0 ]'
        check '[ "$(sqlite3 s.db "SELECT count(*) FROM prediction_full")" = 0 ]'
        check '[ "$(sqlite3 s.db "SELECT count(*) FROM campaign WHERE name = '"'big'"'")" = 1 ]'
        check '[ "$(sqlite3 s.db "SELECT count(*) FROM prediction")" -gt 0 ]' # in turns, committed
        expect 1 "a campaign named 'big' is being written by another predict" \
            $SL --db s.db predict --motions m --mu-d 0.2 --hpga 0.5 --k 0 --name big
    else
        echo "test_concurrent: the campaign was written before it could be watched"
    fi
else
    no "the campaign was never seen being written"
fi
wait $pid || no "the large predict failed"
check '[ "$(sqlite3 s.db "SELECT status, (SELECT count(*) FROM prediction) FROM campaign")" = "complete|2000000" ]'
check '[ "$(sqlite3 s.db "SELECT count(*) FROM cell_prediction")" = $((2000 * 8)) ]'
check '[ "$(sqlite3 s.db "SELECT group_concat(DISTINCT status) FROM run")" = complete ]'
check '[ -z "$(sqlite3 s.db "PRAGMA foreign_key_check")" ]'

# --- a writer killed in the middle: its campaign is never seen, and the
# next predict removes it with every row of it
$SL --db s.db "${BIG[@]}" --name doomed >/dev/null & pid=$!
if wait_writing $pid; then
    kill -KILL $pid
    wait $pid 2>/dev/null
    check '[ "$(sqlite3 s.db "SELECT status FROM campaign WHERE name = '"'doomed'"'")" = writing ]'
    expect 1 "no campaign 'doomed'" $SL --db s.db report --campaign doomed --out r.html
    check '[ "$(sqlite3 s.db "SELECT count(*) FROM cell_prediction")" = $((2000 * 8)) ]'
    check '$SL --db s.db predict --motions m --mu-d 0.2 --hpga 0.5 --k 0 --name after >/dev/null'
    camps=$(sqlite3 s.db "SELECT group_concat(name || ' ' || status, ',') FROM campaign")
    if [ "$camps" = "big complete,after complete" ]; then ok; else no "campaigns: $camps"; fi
    check '[ "$(sqlite3 s.db "SELECT count(*) FROM prediction")" = 2001000 ]'
    check '[ "$(sqlite3 s.db "SELECT count(*) FROM prediction_cell")" = 2001 ]'
    check '[ -z "$(sqlite3 s.db "PRAGMA foreign_key_check")" ]'
    # the name is free again
    check '$SL --db s.db predict --motions m --mu-d 0.2 --hpga 0.5 --k 0 --name doomed >/dev/null'
else
    no "the doomed campaign was never seen being written"
fi

# --- another program holding the write lock longer than the busy timeout:
# the command says so, and writes nothing
python3 -c "
import sqlite3, sys, time
c = sqlite3.connect('s.db', isolation_level=None)
c.execute('BEGIN IMMEDIATE')
open('held', 'w').close()
time.sleep(7)
c.execute('ROLLBACK')" & holder=$!
for _ in $(seq 100); do [ -e held ] && break; sleep 0.05; done
before=$(sqlite3 s.db "SELECT count(*) FROM friction_test")
t0=$(now_ms)
expect 1 "s.db: another command has been writing to the store for 5 s; try again when it is done" \
    $SL --db s.db friction add tilt --angle 10
waited=$(($(now_ms) - t0))
# as the message says: it waited 5 s (by its own clock, after its start-up,
# so not less) and gave up before the holder let go at 7 s
echo "test_concurrent: gave up after ${waited} ms"
check '[ "$waited" -ge 5000 ] && [ "$waited" -lt 7000 ]'
wait $holder
check '[ "$(sqlite3 s.db "SELECT count(*) FROM friction_test")" = "$before" ]'

finish test_concurrent
