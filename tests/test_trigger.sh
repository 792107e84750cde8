#!/usr/bin/env bash
# test_trigger.sh — triggered recording (issue 14) on the sim and replay
# drivers, checked by independent means: sox reads the files, python finds
# the trigger frame in the untriggered run's own counts, the sqlite3 shell
# reads the store.
# usage: test_trigger.sh SHAKELAB   (env SHAKELAB_SOURCE)
SL=$(realpath "$1")
SRC=${SHAKELAB_SOURCE:?}
. "$(dirname "$0")/lib.sh"
DB=$T/t.db
q() { sqlite3 -batch -noheader "$DB" "$1"; }
last() { q "SELECT max(run_id) FROM run"; }
file() { q "SELECT file_path FROM run WHERE run_id = ${1:-$(last)}"; }
rawsum() { sox "$1" -t raw - | sha256sum | cut -d' ' -f1; }
MAP=$SRC/fixtures/rig.ini
MOT=$SRC/fixtures/halfsine-0.5g-0.5s.at2
# the half-sine after 3 s at rest, 0.002 g of seeded noise, 16-bit counts
SIM="sim:motion=$MOT,mu_d=0.2,noise=0.002,seed=3,adc_bits=16,pre=3"
rec() { $SL --db "$DB" record --quiet --out runs --channels "$MAP" --hpga 0.5 --k 1/4 "$@"; }

# --- the same data: the untriggered run, then the triggered one
rec --driver "$SIM" || no "untriggered run"
U=$(file)
UN=$(sox --i -s "$U")
rec --driver "$SIM" --trigger 'table_h>0.05g' --pre-trigger 1.5 || no "triggered run"
TR=$(file)
TN=$(sox --i -s "$TR")
tf=$(q "SELECT trigger_frame FROM run WHERE run_id = $(last)")
# the ring was full: the trigger is exactly 1.5 s (150 frames) into the file
check '[ "$tf" = 150 ]'
# bit-identical to the untriggered run's matching frames (8 bytes a frame)
check '[ "$(sox "$U" -t raw - | tail -c $((TN * 8)) | sha256sum | cut -d" " -f1)" = "$(rawsum "$TR")" ]'
# python finds the trigger in the untriggered run's counts: the first frame
# whose |x - mean of the 150 frames before it| exceeds 0.05 g (1e-4 g a
# count), judged once 1 s (100 frames) is held
check 'python3 - "$U" "$UN" "$TN" "$tf" <<"PY"
import subprocess, sys
path, un, tn, tf = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
out = subprocess.run(["sox", path, "-t", "dat", "-"], capture_output=True, text=True, check=True).stdout
x = [round(float(l.split()[1]) * 32768) * 1e-4 for l in out.splitlines() if not l.startswith(";")]
assert len(x) == un
at = next(i for i in range(100, un) if abs(x[i] - sum(x[max(0, i - 150):i]) / min(i, 150)) > 0.05)
assert at == un - tn + tf, (at, un, tn, tf)
PY'
# the file says so, and the store: the condition, the frame, the length
check 'sox --i -a "$TR" >/dev/null; python3 - "$TR" <<"PY"
import struct, sys
d = open(sys.argv[1], "rb").read(); i = 12; meta = ""
while i + 8 <= len(d):
    cid, n = d[i:i+4], struct.unpack("<I", d[i+4:i+8])[0]
    if cid == b"slrn": meta = d[i+8:i+8+n].decode()
    i += 8 + n + (n & 1)
for line in ("trigger = table_h>0.05g", "trigger_frame = 150", "pre_trigger_s = 1.5"):
    assert line in meta.splitlines(), (line, meta)
assert "first_frame_utc = 20" in meta and "trigger_utc = 20" in meta, meta
PY'
check '[ "$(q "SELECT trigger, pre_trigger_s FROM run WHERE run_id = $(last)")" = "table_h>0.05g|1.5" ]'
# the trigger's UTC is trigger_frame frames after the first frame's, and the
# first frame's is now, give or take the run
check 'python3 - "$(q "SELECT first_frame_utc || \" \" || trigger_utc FROM run WHERE run_id = $(last)")" <<"PY"
import sys, datetime
a, b = (datetime.datetime.strptime(s, "%Y-%m-%dT%H:%M:%S.%fZ").replace(tzinfo=datetime.timezone.utc) for s in sys.argv[1].split())
assert abs((b - a).total_seconds() - 1.5) <= 0.0015, (a, b)
now = datetime.datetime.now(datetime.timezone.utc)
assert abs((now - a).total_seconds()) < 120, (now, a)
PY'
# the reduction takes its pre-event window from the pre-trigger part, and
# gives the untriggered run's sliding
check '[ "$(q "SELECT round(pre_event_s, 2), flags FROM reduction WHERE run_id = $(last)")" = "1.0|" ]'
check '[ "$(q "SELECT round(peak_disp_m / 0.0254, 3) FROM reduction WHERE run_id = $(last)")" = "$(q "SELECT round(peak_disp_m / 0.0254, 3) FROM reduction WHERE run_id = $(($(last) - 1))")" ]'
# runs --csv: first_frame_utc, trigger, trigger_frame, pre_trigger_s
check '$SL --db "$DB" runs --csv | python3 -c "
import csv, sys, re
rows = list(csv.DictReader(sys.stdin))
m, t = rows[0], rows[1]
assert m[\"trigger\"] == \"manual\" and m[\"trigger_frame\"] == \"\" and m[\"pre_trigger_s\"] == \"\", m
assert t[\"trigger\"] == \"table_h>0.05g\" and t[\"trigger_frame\"] == \"150\" and t[\"pre_trigger_s\"] == \"1.5\", t
assert all(re.fullmatch(r\"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d{3}Z\", r[\"first_frame_utc\"]) for r in rows), rows
"'

# --- a rising crossing fires on the same frame; a falling one never does
# (the pulse is upward; after it the mean of the frames held moves up, so
# rest reads -0.1 g below it: the falling level is set below that)
rec --driver "$SIM" --trigger 'rising:table_h>0.05g' --pre-trigger 1.5 || no "rising"
check '[ "$(rawsum "$(file)")" = "$(rawsum "$TR")" ]'
n=$(last)
expect 1 "the source ended before the trigger (falling:table_h<-0.6g) fired: nothing was recorded" \
    rec --driver "$SIM" --trigger 'falling:table_h<-0.6g'
check '[ "$(last)" = "$n" ] && [ "$(ls runs/*.wav | wc -l)" = 3 ]'
# a level in another unit of the channel's dimension: 0.4903325 m/s2 = 0.05 g
rec --driver "$SIM" --trigger 'table_h>0.4903325m/s2' --pre-trigger 1.5 || no "m/s2 level"
check '[ "$(rawsum "$(file)")" = "$(rawsum "$TR")" ]'

# --- fewer frames before the trigger than asked: the input began later
rec --driver "sim:motion=$MOT,mu_d=0.2,noise=0.002,seed=3,adc_bits=16,pre=1.2" \
    --trigger 'table_h>0.05g' --pre-trigger 3 || no "short ring"
check '[ "$(q "SELECT trigger_frame, pre_trigger_s FROM run WHERE run_id = $(last)")" = "122|3.0" ]'

# --- the controller's "test running" line, polled at every scan: the sim
# rig's line 0/0 goes high 2.5 s into the source, so the trigger is source
# frame 250 exactly, 150 frames into the file, and the data are the
# untriggered run's
rec --driver "$SIM,line=2.5" --trigger dio:0/0 --pre-trigger 1.5 || no "dio trigger"
check '[ "$(q "SELECT trigger, trigger_frame FROM run WHERE run_id = $(last)")" = "dio:0/0|150" ]'
check '[ "$(sox --i -s "$(file)")" = $((UN - 100)) ]'
check '[ "$(sox "$U" -t raw - | tail -c $(((UN - 100) * 8)) | sha256sum | cut -d" " -f1)" = "$(rawsum "$(file)")" ]'
expect 1 "sim: the one digital line is 0/0 (not 2/0)" rec --driver "$SIM,line=2.5" --trigger dio:2/0
# the board's external start: the sim rig has none
expect 1 "has no external start" rec --driver "$SIM" --trigger ext:0

# --- a fixed length: --post-trigger 1.5 s from the trigger frame
rec --driver "$SIM" --trigger 'table_h>0.05g' --pre-trigger 1.5 --post-trigger 1.5 || no "post"
check '[ "$(sox --i -s "$(file)")" = 300 ]'
check '[ "$(sox "$TR" -t raw - | head -c 2400 | sha256sum | cut -d" " -f1)" = "$(rawsum "$(file)")" ]'

# --- the longest a triggered run lasts: --duration, the frames kept included
rec --driver "$SIM" --trigger 'table_h>0.05g' --pre-trigger 1.5 --duration 2 || no "max"
check '[ "$(sox --i -s "$(file)")" = 200 ] && [ "$(q "SELECT status FROM run WHERE run_id = $(last)")" = complete ]'

# --- a stop on quiet: python finds where table_h has stayed within 0.01 g of
# the pre-trigger mean for 0.5 s (50 frames) after the trigger
rec --driver "$SIM" --trigger 'table_h>0.05g' --pre-trigger 1.5 --stop-quiet 0.5 \
    --quiet-level 0.01g || no "quiet"
check 'python3 - "$TR" "$(sox --i -s "$(file)")" <<"PY"
import subprocess, sys
out = subprocess.run(["sox", sys.argv[1], "-t", "dat", "-"], capture_output=True, text=True, check=True).stdout
x = [round(float(l.split()[1]) * 32768) * 1e-4 for l in out.splitlines() if not l.startswith(";")]
off = sum(x[:150]) / 150
run = 0
for i in range(150, len(x)):
    run = run + 1 if abs(x[i] - off) < 0.01 else 0
    if run == 50:
        break
assert int(sys.argv[2]) == i + 1, (sys.argv[2], i + 1)
PY'
check '[ "$(q "SELECT status FROM run WHERE run_id = $(last)")" = complete ]'

# --- nothing before the trigger: SIGINT while armed leaves no run, no file
n=$(last)
nf=$(ls runs/*.wav | wc -l)
# (shakelab itself in the background: a shell function there would be a
# subshell, and the signal its)
$SL --db "$DB" record --quiet --out runs --channels "$MAP" --hpga 0.5 --k 1/4 \
    --driver "sim:motion=$MOT,mu_d=0.2,pre=30" --trigger 'table_h>0.05g' --speed realtime \
    2>armed.err & pid=$!
sleep 1; kill -INT $pid; wait $pid; rc=$?
check '[ $rc = 1 ] && grep -q "stopped before the trigger (table_h>0.05g) fired: nothing was recorded" armed.err'
check '[ "$(last)" = "$n" ] && [ "$(ls runs/*.wav | wc -l)" = "$nf" ]'

# --- live status while armed: on a terminal (script(1)), the trigger
# channel's level against the trigger, then the run's own line (at 4 times
# real time the 3 s before the motion are 0.75 s armed: three statuses)
script -qec "stty cols 200; $SL --db $DB record --driver '$SIM' --channels $MAP --hpga 0.5 --k 1/4 --speed 4 --out runs --trigger 'table_h>0.05g'" \
    /dev/null >tty.txt 2>&1
check 'grep -q "armed | table_h .* g, trigger table_h>0.05g" tty.txt && grep -q "frames | table_h" tty.txt'
n=$(last)
nf=$(ls runs/*.wav | wc -l)

# --- SIGKILL after the trigger: the file holds the frames kept before it and
# every one written since, the untriggered run's frames from 1.5 s before
# the trigger on; recover finalises it
$SL --db "$DB" record --quiet --out runs --channels "$MAP" --hpga 0.5 --k 1/4 --driver "$SIM" \
    --trigger 'table_h>0.05g' --pre-trigger 1.5 --speed realtime & pid=$!
for _ in $(seq 300); do
    [ "$(q "SELECT count(*) FROM run WHERE run_id > $n AND status = 'recording'")" = 1 ] && break
    sleep 0.05
done
sleep 0.8; kill -KILL $pid; wait $pid 2>/dev/null
id=$(last)
check '[ "$id" = $((n + 1)) ]'
$SL --db "$DB" recover "$id" >/dev/null || no "recover the killed triggered run"
K=$(file "$id")
KN=$(sox --i -s "$K")
check '[ "$KN" -ge 150 ] && [ "$(q "SELECT status, frames FROM run WHERE run_id = $id")" = "aborted|$KN" ]'
check '[ "$(sox "$U" -t raw - | tail -c $((TN * 8)) | head -c $((KN * 8)) | sha256sum | cut -d" " -f1)" = "$(rawsum "$K")" ]'
n=$(last)
nf=$(ls runs/*.wav | wc -l)

# --- refused, naming what is wrong
expect 2 "at least 1 s" rec --driver "$SIM" --trigger 'table_h>0.05g' --pre-trigger 0.5
expect 2 "go with --trigger" rec --driver "$SIM" --pre-trigger 2
expect 2 "--stop-quiet S and --quiet-level LEVEL go together" \
    rec --driver "$SIM" --trigger 'table_h>0.05g' --stop-quiet 1
expect 2 "no channel or role 'table_x'" rec --driver "$SIM" --trigger 'table_x>0.05g'
expect 2 "channel 'table_h' is in g, not in in" rec --driver "$SIM" --trigger 'table_h>0.05in'
expect 2 "'<' goes with falling:CH<LEVEL" rec --driver "$SIM" --trigger 'table_h<0.05g'
expect 1 "sim: no digital line (give line=S in the sim address)" rec --driver "$SIM" --trigger dio:0/0
expect 1 "has no digital lines" $SL --db "$DB" record --quiet --out runs --channels "$MAP" \
    --driver "replay:$TR" --trigger dio:0/0
check '[ "$(last)" = "$n" ] && [ "$(ls runs/*.wav | wc -l)" = "$nf" ]'

finish test_trigger
