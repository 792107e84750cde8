#!/usr/bin/env bash
# test_attack.sh — shakelab against a hostile user: crafted and damaged
# stores, foreign databases, read-only stores. Each attack gets a clear
# message and exit 1, and the file is left byte for byte as it was (checked
# with sha256sum); the sqlite3 shell crafts the rows.
# usage: test_attack.sh SHAKELAB   (env SHAKELAB_SOURCE)
SL=$(realpath "$1")
SRC=${SHAKELAB_SOURCE:?}
. "$(dirname "$0")/lib.sh"
MOT=$SRC/fixtures/halfsine-0.5g-0.5s.at2

# a store with a motion set, a campaign and a friction estimate, closed
$SL --db good.db motion import --name m "$MOT" >/dev/null || no "import"
$SL --db good.db friction add pull --force 20 --normal 100 >/dev/null || no "friction"
$SL --db good.db predict --motions m --mu-d friction --hpga 0.3,0.5 --k 0 >/dev/null || no "predict"
# and two runs in its cells (peaks 0.4 and 1.2 in at HPGA 0.5, k 0)
sqlite3 good.db "INSERT INTO run (run_id, target_hpga_g, target_k, driver_uri, rate_hz, started_at, status)
    VALUES (1, 0.5, 0, 'x', 100, 't', 'complete'), (2, 0.5, 0, 'x', 100, 't', 'complete');
  INSERT INTO reduction (run_id, processing_version, processing, peak_disp_m, flags)
    VALUES (1, 1, '{}', 0.4 * 0.0254, ''), (2, 1, '{}', 1.2 * 0.0254, '')"
[ ! -e good.db-wal ] || no "the store was not checkpointed on close"

# untouched CMD...: the command fails with exit 1 and MESSAGE, and the store
# (STORE) is byte-identical afterwards, with no WAL left beside it
untouched() {
    local store=$1 msg=$2; shift 2
    local before; before=$(sha256sum <"$store")
    expect 1 "$msg" "$@"
    check '[ "$(sha256sum <"$store")" = "$before" ] && [ ! -e "$store-wal" ]'
}
# craft DB SQL: a copy of the good store with SQL applied, CHECKs off
craft() {
    cp good.db "$1"
    sqlite3 "$1" "PRAGMA ignore_check_constraints = ON; $2" || no "craft $1"
}

# --- item 1: stored sizes are checked against the blob before use
craft huge.db "UPDATE motion SET n_samples = 2305843009213693953, acc_ms2 = zeroblob(8)"
untouched huge.db "motion 1 (halfsine-0.5g-0.5s.at2) of set 1 is damaged: the row says 2305843009213693953 samples, its blob holds 8 bytes" \
    $SL --db huge.db predict --motions m --mu-d 0.2 --hpga 0.5 --k 0
craft empty.db "UPDATE motion SET n_samples = 0, acc_ms2 = x''"
untouched empty.db "is damaged: the row says 0 samples, its blob holds 0 bytes" \
    $SL --db empty.db predict --motions m --mu-d 0.2 --hpga 0.5 --k 0
untouched empty.db "is damaged" $SL --db empty.db motion export m exp
craft short.db "UPDATE motion SET acc_ms2 = substr(acc_ms2, 1, 100)"
untouched short.db "its blob holds 100 bytes" $SL --db short.db predict --motions m --mu-d 0.2
craft dt.db "UPDATE motion SET dt_s = -0.01"
untouched dt.db "its time step is -0.01 s" $SL --db dt.db predict --motions m --mu-d 0.2
craft grid.db "UPDATE campaign SET hpga_grid_g = '[0.3, \"x\"]'"
untouched grid.db "campaign 1 is damaged: its HPGA grid" $SL --db grid.db report --campaign 1 --out r.html
craft json.db "UPDATE campaign SET friction_estimate = '{not json'"
untouched json.db "campaign 1 is damaged" $SL --db json.db report --campaign 1 --out r.html
craft cell.db "UPDATE prediction_cell SET n = 0"
untouched cell.db "campaign 1 is damaged: its cell at HPGA 0.3, k 0 has 0 motions" \
    $SL --db cell.db compare --campaign 1
craft exceed.db "UPDATE prediction_exceed SET n_exceed = 5"
untouched exceed.db "campaign 1 is damaged: its cell at HPGA 0.3, k 0 has 1 motions and P 5" \
    $SL --db exceed.db compare --campaign 1
craft exceed3.db "UPDATE prediction_exceed SET n_exceed = 5 WHERE cell_id = (SELECT cell_id FROM prediction_cell WHERE hpga_g = 0.3)"
untouched exceed3.db "campaign 1 is damaged: its cell at HPGA 0.3, k 0 has 1 motions and P 5" \
    $SL --db exceed3.db compare --campaign 1 --fits

# --- item 2: a schema version no shakelab writes is refused, untouched
for v in -1 -2147483648 99; do
    cp good.db v.db
    sqlite3 v.db "PRAGMA user_version = $v"
    want="which no shakelab writes"
    [ "$v" = 99 ] && want="written by a newer shakelab (schema 99"
    untouched v.db "$want" $SL --db v.db motion list
    untouched v.db "$want" $SL --db v.db motion generate --name x --count 1 --seed 1
done

# --- item 12: another application's database, refused untouched; empty
# and non-SQLite files too
sqlite3 foreign.db "CREATE TABLE photo (id INTEGER PRIMARY KEY, name TEXT); INSERT INTO photo VALUES (1, 'cat')"
untouched foreign.db "is not a shakelab store (an SQLite database of another application)" \
    $SL --db foreign.db motion generate --name x --count 1 --seed 1
untouched foreign.db "is not a shakelab store" $SL --db foreign.db runs
sqlite3 foreign2.db "CREATE TABLE run (x); PRAGMA user_version = 3"
untouched foreign2.db "is not a shakelab store (an SQLite database of another application, schema version 3)" \
    $SL --db foreign2.db friction add tilt --angle 10
sqlite3 app.db "CREATE TABLE t (x); PRAGMA application_id = 42; PRAGMA user_version = 5"
untouched app.db "is not a shakelab store" $SL --db app.db runs
head -c 4096 /dev/urandom >random.db
untouched random.db "random.db: not a shakelab store" $SL --db random.db runs
untouched random.db "random.db" $SL --db random.db reduce --all
size=$(stat -c %s good.db)
head -c $((size / 2)) good.db >truncated.db
untouched truncated.db "truncated.db" $SL --db truncated.db compare --campaign 1
untouched truncated.db "truncated.db" $SL --db truncated.db motion generate --name x --count 1 --seed 1

# --- item 19: a read-only command never makes a store
expect 1 "no store at fresh.db" $SL --db fresh.db runs
for c in "compare" "report --out r.html" "motion list" "friction summary" "motion export m d"; do
    expect 1 "no store at fresh.db" $SL --db fresh.db $c
done
check '[ ! -e fresh.db ] && [ ! -e r.html ]'
: >zero.db
untouched zero.db "no store at zero.db (an empty database)" $SL --db zero.db runs

# --- item 12: a store on a read-only filesystem: reading works, writing says so
if mkdir -p ro && mount -t tmpfs -o size=8m tmpfs ro 2>/dev/null; then
    cp good.db ro/s.db
    mount -o remount,ro ro
    before=$(sha256sum <ro/s.db)
    check '$SL --db ro/s.db runs >/dev/null'
    check '$SL --db ro/s.db motion list --csv | grep -q "^1,m,import,1,"'
    check '$SL --db ro/s.db compare --campaign 1 --csv | grep -q "^0.5,0.000000,2,0.800000,"'
    check '$SL --db ro/s.db report --campaign 1 --out ro-report.html >/dev/null && [ -s ro-report.html ]'
    check '$SL --db ro/s.db friction summary --csv | grep -q "^all,1,0.200000,"'
    expect 1 "ro/s.db: the store is read-only, and this command writes to it" \
        $SL --db ro/s.db friction add tilt --angle 10
    expect 1 "the store is read-only" $SL --db ro/s.db reduce --all
    expect 1 "the store is read-only" $SL --db ro/s.db motion generate --name x --count 1
    check '[ "$(sha256sum <ro/s.db)" = "$before" ]'
    umount ro
else
    echo "test_attack: cannot mount a read-only filesystem here; that check is skipped"
fi

# --- item 4: two stores recording into one folder never share a file, and
# a run's file must be its own
MAP=$SRC/fixtures/rig.ini
SIM="sim:motion=$MOT,hpga=0.5,k=0.25,mu_d=0.2,adc_bits=16"
mkdir shared
$SL --db A.db record --quiet --driver "$SIM,seed=1" --channels "$MAP" --out shared || no "A records"
$SL --db B.db record --quiet --driver "$SIM,seed=2,noise=0.01" --channels "$MAP" --out shared || no "B records"
fa=$(sqlite3 A.db "SELECT file_path FROM run WHERE run_id = 1")
fb=$(sqlite3 B.db "SELECT file_path FROM run WHERE run_id = 1")
check '[ -s "$fa" ] && [ -s "$fb" ] && [ "$fa" != "$fb" ] && [ "$(ls shared/*.wav | wc -l)" = 2 ] && [ "$(ls shared/*.html | wc -l)" = 2 ]'
check '[ "$(sqlite3 A.db "SELECT sha256 FROM run")" = "$(sha256sum <"$fa" | cut -d" " -f1)" ]'
# a store made again after rm: a new identity, a new name
rm A.db
$SL --db A.db record --quiet --driver "$SIM,seed=3" --channels "$MAP" --out shared || no "A again"
check '[ "$(ls shared/*.wav | wc -l)" = 3 ] && [ "$(ls shared/*.html | wc -l)" = 3 ]'
fa=$(sqlite3 A.db "SELECT file_path FROM run WHERE run_id = 1")
check '$SL --db A.db reduce 1 >/dev/null'
# another store's file put in the run's place, or the file changed, is refused
cp "$fa" keep.wav
cp "$fb" "$fa"
expect 1 "is not run 1's file: it holds run 1 of another store" $SL --db A.db reduce 1
expect 1 "is not run 1's file" $SL --db A.db runs set 1 --marker-left-in 1
cp keep.wav "$fa"
python3 -c "import sys; d = bytearray(open(sys.argv[1], 'rb').read()); d[-2] ^= 1; open(sys.argv[1], 'wb').write(d)" "$fa"
expect 1 "has changed since run 1 was recorded" $SL --db A.db reduce 1
cp keep.wav "$fa"
check '$SL --db A.db reduce 1 >/dev/null'
# an existing file is never written over (a run id taken again by hand)
before=$(sha256sum <"$fa")
sqlite3 A.db "DELETE FROM run_model; DELETE FROM reduction; DELETE FROM channel; DELETE FROM run; DELETE FROM sqlite_sequence" 2>/dev/null
expect 1 "the file exists" $SL --db A.db record --quiet --driver "$SIM" --channels "$MAP" --out shared
check '[ "$(sha256sum <"$fa")" = "$before" ] && [ "$(sqlite3 A.db "SELECT count(*) FROM run")" = 0 ]'

# --- item 18: runs reduce from any folder: files are kept relative to the store
mkdir -p lab/sub
(cd lab && $SL --db s.db record --quiet --driver "$SIM" --channels "$MAP" --out runs) || no "lab record"
check '[ "$(sqlite3 lab/s.db "SELECT file_path FROM run")" = "$(cd lab && ls runs/*.wav)" ]'
check '(cd lab/sub && $SL --db ../s.db reduce 1 >/dev/null) && $SL --db lab/s.db reduce 1 >/dev/null'
check '(cd / && $SL --db "$T/lab/s.db" reduce --all >/dev/null)'
(cd lab/sub && $SL --db ../s.db record --quiet --driver "$SIM" --channels "$MAP" --out "$T/elsewhere") || no "outside record"
check 'sqlite3 lab/s.db "SELECT file_path FROM run WHERE run_id = 2" | grep -q "^$T/elsewhere/run-000002-"'
check '$SL --db lab/s.db reduce 2 >/dev/null'

# --- item 9: a run is never judged dead while its recorder holds it
$SL --db live.db record --quiet --driver "$SIM,post=30" --channels "$MAP" --speed realtime --out lr & pid=$!
for i in $(seq 50); do [ "$(sqlite3 live.db "SELECT count(*) FROM run" 2>/dev/null)" = 1 ] && break; sleep 0.1; done
check '$SL --db live.db runs --csv | grep -q "^1,.*,recording,"'
expect 1 "run 1 is still being recorded (its file is locked)" $SL --db live.db recover 1
sqlite3 live.db "UPDATE run SET status = 'interrupted'"   # as an older shakelab could
expect 1 "run 1 is still being recorded (its file is locked)" $SL --db live.db recover 1
kill -INT $pid; wait $pid
check 'sqlite3 live.db "SELECT status, message FROM run" | grep -Eqx "stopped\|stopped by a signal after [0-9]+ of 3301 frames"'

# --- item 5: what is written into the file's metadata reads back as written
LBL=$'lab\nphys0 = 0 3 0 0 @ 0\n[run]\ntarget_hpga_g = 9'
NAME=$'kobe ; # 100%\n'
$SL --db inj.db record --quiet --driver "$SIM" --channels "$MAP" --out inj \
    --label "$LBL" --record-name "$NAME" --hpga 0.5 --k 0.25 --rep 1 || no "injection record"
live=$(sqlite3 inj.db "SELECT hpga_ms2, k, peak_disp_m FROM reduction")
check '$SL --db inj.db reduce 1 >/dev/null'
check '[ "$(sqlite3 inj.db "SELECT hpga_ms2, k, peak_disp_m FROM reduction")" = "$live" ]'
check '[ "$(sqlite3 inj.db "SELECT label FROM run")" = "$LBL" ]'
check '[ "$(sqlite3 inj.db "SELECT record_name || \"|\" FROM run")" = "$NAME|" ]'
# and a replay carries them exactly
check '$SL --db inj.db record --quiet --driver "replay:$(sqlite3 inj.db "SELECT file_path FROM run")" --out inj >/dev/null'
check '[ "$(sqlite3 inj.db "SELECT record_name || \"|\" FROM run WHERE run_id = 2")" = "$NAME|" ]'
check '[ "$(sqlite3 inj.db "SELECT hpga_ms2, k, peak_disp_m FROM reduction WHERE run_id = 2")" = "$live" ]'

# --- item 6: every map record accepts reads back from the file it wrote
sed 's/^scale = 0.0001$/poly = 0x1p-1074,0.0001/' "$MAP" >sub.ini
# (the LVDT's 1e-3 in a count and seven terms of 17 digits: a 201-character line)
poly8=$(python3 -c "print(','.join('%.17g' % x for x in [-1.2345678901234567e-5, 0.0010000000000000002, -1.2345678901234567e-15, -2.2250738585072014e-308, -5e-324, -3.3333333333333335e-127, -1.1111111111111111e-135, -5e-324]))")
[ ${#poly8} -gt 193 ] || no "the poly line is not longer than 200"
sed "s/^scale = 0.001$/poly = $poly8/" "$MAP" >poly8.ini
for m in sub poly8; do
    check '$SL --db $m.db record --quiet --driver "$SIM" --channels $m.ini --out $m >/dev/null'
    check '$SL --db $m.db reduce 1 >/dev/null'
done
check '[ "$(sqlite3 sub.db "SELECT poly FROM channel WHERE name = \"table_h\"")" = "4.9406564584124654e-324,0.0001" ]'
check '[ "$(sqlite3 poly8.db "SELECT poly FROM channel WHERE name = \"lvdt\"")" = "$poly8" ]'
# an indented map, and a long comment whose tail looks like a key
sed 's/^/    /' "$MAP" >indent.ini
check '$SL --db indent.db record --quiet --driver "$SIM" --channels indent.ini --out indent >/dev/null'
{ printf '; %0300d full_scale = 0.01\n' 0; cat "$MAP"; } >comment.ini
check '$SL --db comment.db record --quiet --driver "$SIM" --channels comment.ini --out comment >/dev/null'
check '[ "$(sqlite3 comment.db "SELECT full_scale FROM channel WHERE name = \"table_h\"")" = 2.0 ]'
{ cat "$MAP"; printf 'x%0300d\n' 0; } >tail.ini
expect 1 "tail.ini:33: not a valid INI line" $SL --db tail.db record --quiet --driver "$SIM" --channels tail.ini --out tail

# --- item 8: the documented worst case, 64 channels with 63-character names
# and 8-term polynomials, records, reduces and reads back
python3 - "$poly8" >wide.ini <<'PY'
import sys
roles = ["table_h", "table_v", "block_h", "lvdt"]
print("[acquisition]\nrate = 100")
for i in range(64):
    name = ("%02d" % i) + "n" * 61
    role = roles[i] if i < 4 else "other"
    unit = "in" if role == "lvdt" else "g"
    poly = sys.argv[1] if role == "lvdt" else "0,0.0001,0,0,0,0,0,1e-300"
    print(f"[channel {name}]\ninput = {i}\nrole = {role}\nunit = {unit}\npoly = {poly}\nfull_scale = 20")
PY
check '$SL --db wide.db record --quiet --driver "$SIM" --channels wide.ini --out wide >/dev/null'
check '[ "$(sqlite3 wide.db "SELECT count(*), sum(length(name)) FROM channel")" = "64|4032" ]'
check '$SL --db wide.db reduce 1 >/dev/null'
check '$SL --db wide.db record --quiet --driver "replay:$(sqlite3 wide.db "SELECT file_path FROM run")" --out wide >/dev/null'
check '[ "$(sqlite3 wide.db "SELECT count(DISTINCT hpga_ms2) FROM reduction")" = 1 ]'

# --- item 11: a failing command keeps nothing
check '[ "$(sqlite3 A.db "SELECT count(*) FROM run")" = 0 ]'
expect 1 "replay: missing.wav: cannot open" $SL --db A.db record --quiet --driver replay:missing.wav --channels "$MAP"
expect 1 "sim: unknown option 'motoin'" $SL --db A.db record --quiet --driver "sim:motoin=$MOT" --channels "$MAP"
check '[ "$(sqlite3 A.db "SELECT count(*) FROM run")" = 0 ]'
before=$(sqlite3 lab/s.db "SELECT run_id, reduced_at FROM reduction ORDER BY run_id")
expect 1 "run 999" $SL --db lab/s.db reduce 1 999
check '[ "$(sqlite3 lab/s.db "SELECT run_id, reduced_at FROM reduction ORDER BY run_id")" = "$before" ]'
mv lab/runs lab/gone
expect 1 "lab/runs/run-000001-" $SL --db lab/s.db runs set 1 --marker-left-in 1
mv lab/gone lab/runs
check '[ -z "$(sqlite3 lab/s.db "SELECT marker_left_m FROM run WHERE run_id = 1")" ]'
expect 1 "campaign 1 is damaged" $SL --db grid.db report --campaign 1 --out failed.html
check '[ ! -e failed.html ] && [ -z "$(ls -a | grep "failed.html")" ]'

# --- item 17: replay reads a file through the map stored inside it
python3 - "$MAP" >lvdt-first.ini <<'PY'
import sys
text = open(sys.argv[1]).read()
head, *secs = text.split("\n[channel ")
secs = ["[channel " + s for s in secs]
print(head.rstrip() + "\n\n" + secs[3].rstrip() + "\n\n" + "\n\n".join(s.rstrip() for s in secs[:3]))
PY
$SL --db lin.db record --quiet --driver "$SIM" --channels lvdt-first.ini --out lin \
    --record-name kobe --hpga 0.5 --k 0.25 --rep 3 || no "lvdt-first record"
src=$(sqlite3 lin.db "SELECT file_path FROM run")
check '$SL --db lin.db record --quiet --driver "replay:$src" --out lin >/dev/null'
check '$SL --db lin.db record --quiet --driver "replay:$src" --channels lvdt-first.ini --out lin >/dev/null'
check '[ "$(sqlite3 lin.db "SELECT count(DISTINCT printf(\"%.12g %.12g %.12g\", hpga_ms2, k, peak_disp_m)) FROM reduction")" = 1 ]'
check '[ "$(sqlite3 lin.db "SELECT record_name, target_hpga_g, target_k, rep FROM run WHERE run_id = 2")" = "kobe|0.5|0.25|3" ]'
sha=$(sha256sum <"$T/lin/$(basename "$src")" | cut -d" " -f1)
id=$(sqlite3 lin.db "SELECT uuid FROM store_identity")
check '[ "$(sqlite3 lin.db "SELECT source_run_id, source_store, source_sha256 FROM run WHERE run_id = 2")" = "1|$id|$sha" ]'
# a map that disagrees is refused, naming the first difference
expect 1 "the map given disagrees with the one lin/run-000001-$(cut -c1-8 <<<"$id").wav was recorded with: file channel 0 is 'table_h' in it, 'lvdt' in the file" \
    $SL --db lin.db record --quiet --driver "replay:$src" --channels "$MAP" --out lin
sed 's/^scale = 0.001$/scale = 0.002/' lvdt-first.ini >lin2.ini
expect 1 "channel 'lvdt' converts its counts otherwise than the file's" $SL --db lin.db record --quiet --driver "replay:$src" --channels lin2.ini --out lin
check '[ "$(sqlite3 lin.db "SELECT count(*) FROM run")" = 3 ]'

# --- a file whose map names an input past its channels is refused when read
# back (4 channels: inputs 0 to 3), even with its hash made to match
$SL --db inp.db record --quiet --driver "$SIM" --channels "$MAP" --out inp || no "inp record"
fi=$(sqlite3 inp.db "SELECT file_path FROM run")
python3 - "$fi" <<'PY' || no "patch the map inside $fi"
import sys
d = open(sys.argv[1], 'rb').read()
old = b"[channel lvdt]\ninput = 3\n"
assert d.count(old) == 1, d.count(old)
open(sys.argv[1], 'wb').write(d.replace(old, b"[channel lvdt]\ninput = 4\n"))
PY
sqlite3 inp.db "UPDATE run SET sha256 = '$(sha256sum <"$fi" | cut -d' ' -f1)'"
expect 1 "channel 'lvdt' is input 4 of 4" $SL --db inp.db reduce 1

# --- item 13: --csv is RFC 4180 (python's csv module reads every field back);
# the terminal's tables keep one line a row
LBL2=$'a,b "c"\nd'
$SL --db csv.db record --quiet --driver "$SIM" --channels "$MAP" --out csvruns --label "$LBL2" \
    --record-name 'x,y' --hpga 0.5 --k 1/4 --rep 1 || no "csv record"
$SL --db csv.db motion import --name 'set, "one"' "$MOT" >/dev/null || no "csv import"
check '$SL --db csv.db runs --csv >runs.csv && $SL --db csv.db motion list --csv >sets.csv'
check 'python3 - "$LBL2" <<PY
import csv, sys
runs = list(csv.reader(open("runs.csv", newline="")))
sets = list(csv.reader(open("sets.csv", newline="")))
assert len(runs) == 2 and len(runs[1]) == len(runs[0]) == 50, runs
assert runs[1][1] == sys.argv[1] and runs[1][2] == "x,y" and runs[1][6] == "complete", runs
assert len(sets) == 2 and len(sets[1]) == len(sets[0]) and sets[1][1] == "set, \"one\"", sets
PY'
check '[ "$($SL --db csv.db runs --wide | wc -l)" = 2 ] && $SL --db csv.db runs --wide | grep -q "a,b \"c\"?d"'
# motion export keeps each motion's name and source, and import reads them back
check '$SL --db good.db motion export m exp >/dev/null && [ -s "exp/000_halfsine-0.5g-0.5s.at2.txt" ]'
check '$SL --db re.db motion import --name again exp/*.txt >/dev/null'
check '[ "$(sqlite3 re.db "SELECT name, source FROM motion")" = "halfsine-0.5g-0.5s.at2|$MOT" ]'
check '[ "$(sqlite3 re.db "SELECT hex(acc_ms2) FROM motion")" = "$(sqlite3 good.db "SELECT hex(acc_ms2) FROM motion")" ]'

# --- items 14 and 20: records as they come: the AT2 units line, the older
# PEER header, a byte order mark; a record of zeros refused in shakelab's words
sed 's/IN UNITS OF G$/IN UNITS OF CM\/SEC\/SEC/' "$MOT" >cm.at2
check '$SL --db units.db motion import --name cm cm.at2 >/dev/null'
check '[ "$(sqlite3 units.db "SELECT printf(\"%.6f\", peak_acc_ms2) FROM motion")" = 0.005000 ]'
sed 's/IN UNITS OF G$/IN UNITS OF FURLONGS\/FORTNIGHT\/FORTNIGHT/' "$MOT" >fur.at2
expect 1 "fur.at2:3: AT2 units 'FURLONGS/FORTNIGHT/FORTNIGHT' are not ones shakelab knows" \
    $SL --db units.db motion import --name fur fur.at2
expect 1 "cm.at2:3: the file is in CM/SEC/SEC, not in g as given" \
    $SL --db units.db motion import --name cm2 --unit g cm.at2
{ head -3 "$MOT"; echo "   201    0.0100    NPTS, DT"; tail -n +5 "$MOT"; } >old.at2
check '$SL --db units.db motion import --name old old.at2 >/dev/null'
check '[ "$(sqlite3 units.db "SELECT n_samples, dt_s FROM motion WHERE name = '"'old.at2'"'")" = "201|0.01" ]'
{ printf '\xef\xbb\xbf'; cat "$MOT"; } >bom.at2
check '$SL --db units.db motion import --name bom bom.at2 >/dev/null'
printf '0\n0.0\n-0\n' >zero.txt
expect 1 "zero.txt: all 3 samples are zero: no motion to scale" \
    $SL --db units.db motion import --name z --dt 0.01 zero.txt
printf '0.1\n0.2\0\n0.3\n' >nul.txt
expect 1 "nul.txt:2: a NUL byte" $SL --db units.db motion import --name n --dt 0.01 nul.txt
check '[ "$(sqlite3 units.db "SELECT count(*) FROM motion_set")" = 3 ]'

# --- item 15: numbers and names, refused as usage errors naming the option
P=($SL --db good.db predict --motions m --mu-d 0.2)
expect 2 "--thresholds: 1 is given twice" "${P[@]}" --thresholds 1,1
expect 2 "--hpga: 1e-10 is outside [0.001, 10] g" "${P[@]}" --hpga 1e-10:2e-10:1e-10
expect 2 "--hpga: 1e+300 is outside [0.001, 10] g" "${P[@]}" --hpga 1e300:1e300:1
expect 2 "--hpga: 1e+300 is outside [0.001, 10] g" "${P[@]}" --hpga 1e300
expect 2 "--hpga: an empty item in '0.3,,0.4'" "${P[@]}" --hpga 0.3,,0.4
expect 2 "--mu-d: 0.2 and 0.2000000000001 are one grid value (to 1e-09)" \
    $SL --db good.db predict --motions m --mu-d 0.2,0.2000000000001
expect 2 "--name: empty" "${P[@]}" --name ''
expect 2 "--surface: empty" $SL --db good.db friction add tilt --angle 10 --surface ''
expect 2 "--label: empty" $SL --db good.db record --driver "$SIM" --channels "$MAP" --label ''
check '[ "$(sqlite3 good.db "SELECT count(*) FROM campaign")" = 1 ]'
# a range's values as written: 0.1:0.3:0.1 is 0.1, 0.2, 0.3 (not 0.30000000000000004)
check '"${P[@]}" --hpga 0.1:0.3:0.1 --k 0 --name r --csv | cut -d, -f1 | sort -u | tr "\n" " " | grep -qx "0.1 0.2 0.3 hpga_g "'
# a surface name with a quote keeps the friction JSON whole; a name taken is said to be
check '$SL --db q.db motion import --name m "$MOT" >/dev/null && $SL --db q.db friction add pull --force 20 --normal 100 --surface '"'"'a"b'"'"' >/dev/null'
check '$SL --db q.db predict --motions m --mu-d friction --surface '"'"'a"b'"'"' --hpga 0.5 --k 0 --name '"'"'c"1'"'"' >/dev/null'
check '[ "$(sqlite3 q.db "SELECT json_valid(friction_estimate), json_extract(friction_estimate, '"'"'$.surface'"'"') FROM campaign")" = "1|a\"b" ]'
expect 1 "a campaign named 'c\"1' already exists" \
    $SL --db q.db predict --motions m --mu-d 0.2 --hpga 0.5 --k 0 --name 'c"1'
sqlite3 q.db "INSERT INTO run (run_id, target_hpga_g, target_k, driver_uri, rate_hz, started_at, status)
    VALUES (1, 0.5, 0, 'x', 100, 't', 'complete');
  INSERT INTO reduction (run_id, processing_version, processing, peak_disp_m, flags)
    VALUES (1, 1, '{}', 0.01, '')"
check '$SL --db q.db report --out q.html >/dev/null && grep -q "a&quot;b" q.html'

# --- item 16: the report: every stored string escaped, in the page and in
# its figures as PLplot draws them (its '#' escapes are not the user's)
NAME3='<b>&x#u"q'
$SL --db h.db motion import --name '<i>set' "$MOT" >/dev/null || no "h import"
$SL --db h.db predict --motions '<i>set' --mu-d 0.2 --hpga 0.5 --k 1/3 --name c >/dev/null || no "h predict"
$SL --db h.db record --quiet --driver "sim:motion=$MOT,hpga=0.5,k=0.3333333333,mu_d=0.2,adc_bits=16" \
    --channels "$MAP" --record-name "$NAME3" --hpga 0.5 --k 1/3 --rep 1 --out h || no "h record"
sqlite3 h.db "UPDATE campaign SET software_version = '<script>alert(1)</script>'"
check '$SL --db h.db report --campaign c --out h.html >/dev/null'
check '! grep -q "<script>alert\|<b>&x\|<i>set" h.html && grep -q "&lt;script&gt;alert(1)&lt;/script&gt;" h.html'
check 'python3 - "$NAME3" <<PY
import html, re, sys
page = open("h.html").read()
texts = [html.unescape(re.sub(r"<[^>]*>", "", t)) for t in re.findall(r"<text[^>]*>(.*?)</text>", page, re.S)]
want = "run 1: " + sys.argv[1] + ", HPGA "
assert any(t.startswith(want) for t in texts), [t for t in texts if t.startswith("run")]
assert "<figcaption>run 1: &lt;b&gt;&amp;x#u&quot;q, HPGA " in page
PY'
# --out a symlink: the link is replaced, the file it pointed at is untouched
echo "keep me" >victim.txt
ln -s victim.txt link.html
check '$SL --db h.db report --campaign c --out link.html >/dev/null'
check '[ "$(cat victim.txt)" = "keep me" ] && [ ! -L link.html ] && [ -s link.html ]'
# a full disk: the reason, and no file left
if mkdir -p full && mount -t tmpfs -o size=64k tmpfs full 2>/dev/null; then
    expect 1 "full/r.html: write failed: No space left on device" \
        $SL --db h.db report --campaign c --out full/r.html
    check '[ -z "$(ls -A full)" ]'
    cat /dev/zero >full/filler 2>/dev/null # until it is full
    expect 1 "No space left on device" $SL --db h.db motion export '<i>set' full/exp
    check '[ -z "$(ls -A full/exp 2>/dev/null)" ]'
    umount full
else
    echo "test_attack: cannot mount a small filesystem here; the full-disk checks are skipped"
fi

# --- every store shakelab made here holds no row whose parent is gone
for db in good.db A.db B.db lab/s.db live.db inj.db sub.db poly8.db indent.db comment.db wide.db \
    lin.db inp.db csv.db re.db units.db q.db h.db; do
    check '[ -e "$db" ] && [ -z "$(sqlite3 "$db" "PRAGMA foreign_key_check")" ]'
done

finish test_attack
