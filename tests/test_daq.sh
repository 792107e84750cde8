#!/usr/bin/env bash
# test_daq.sh — recording end to end, checked by independent tools: sox reads
# what shakelab writes and writes what shakelab replays; sha256sum checks the
# stored hashes; the sqlite3 shell reads the run log.
# usage: test_daq.sh SHAKELAB   (env SHAKELAB_SOURCE, SHAKELAB_SHARED)
SL=$(realpath "$1")
SRC=${SHAKELAB_SOURCE:?}
. "$(dirname "$0")/lib.sh"
DB=$T/d.db
q() { sqlite3 -batch -noheader "$DB" "$1"; }
frames() { sox --i -s "$1"; }
rawsum() { sox "$1" -t raw - | sha256sum | cut -d' ' -f1; }

cat >map.ini <<'M'
[acquisition]
rate = 100

[channel table_h]
input = 0
role = table_h
unit = g
scale = 0.0001
full_scale = 2.0

[channel table_v]
input = 1
role = table_v
unit = g
scale = 0.0001

[channel block_h]
input = 2
role = block_h
unit = g
scale = 0.0001

[channel lvdt]
input = 3
role = lvdt
unit = in
scale = 0.001
full_scale = 10
M
MOT=$SRC/fixtures/halfsine-0.5g-0.5s.at2
SIM="sim:motion=$MOT,hpga=0.5,k=0.25,mu_s=0.3,mu_d=0.21,noise=0.002,seed=3,adc_bits=16"

# --- the driver table
check '$SL record --driver list | grep -q "^sim "'
check '$SL record --driver list | grep -q "^replay "'

# --- a run from the simulated rig; sox reads it
$SL --db "$DB" record --driver "$SIM" --channels map.ini --record-name hs --hpga 0.5 --k 1/4 \
    --rep 1 --quiet || no "sim record"
# the file: runs/run-NNNNNN-IDENTITY.wav, kept relative to the store's folder
F1=$(q "SELECT file_path FROM run WHERE run_id = 1")
check '[ -r "$F1" ] && echo "$F1" | grep -Eqx "runs/run-000001-[0-9a-f]{8}\.wav"'
check '[ "$(basename "$F1" .wav | cut -d- -f3)" = "$(q "SELECT substr(uuid, 1, 8) FROM store_identity")" ]'
n1=$(frames $F1)
check '[ "$n1" = 501 ]'                              # 1 s pre + 2 s motion + 2 s post, 100 S/s
check '[ "$(sox --i -c $F1)" = 4 ] && [ "$(sox --i -r $F1)" = 100 ] && [ "$(sox --i -b $F1)" = 16 ]'
check '[ "$(q "SELECT status, frames, rate_hz FROM run WHERE run_id = 1")" = "complete|501|100.0" ]'
check '[ "$(q "SELECT sha256 FROM run WHERE run_id = 1")" = "$(sha256sum $F1 | cut -d" " -f1)" ]'
check '[ "$(q "SELECT count(*) FROM channel WHERE run_id = 1")" = 4 ]'
roles=$(q "SELECT group_concat(role || ':' || unit, ',') FROM (SELECT * FROM channel WHERE run_id = 1 ORDER BY idx)")
check '[ "$roles" = "table_h:g,table_v:g,block_h:g,lvdt:in" ]'
# the table peak is HPGA (0.5 g = 5000 counts at 1e-4 g/count) to the noise:
# 0.002 g is 20 counts of sigma, and the largest of the ten samples within 1 %
# of the top lies within -2.5 sigma (the top sample alone would have to fall
# that low) and +4 sigma (p ~ 3e-4 that one of ten passes it); seeded: 5007
peak=$(sox $F1 -n remix 1 stat 2>&1 | awk '/Maximum amplitude/ { print $3 }')
check 'awk -v p="$peak" "BEGIN { c = p * 32768; exit !(c > 4950 && c < 5080) }"'
check '$SL --db "$DB" runs --csv | head -1 | grep -qx "run_id,label,record_name,target_hpga_g,target_k,rep,status,frames,file,hpga_g,vpga_g,k,peak_disp_in,acc_at_peak_g,residual_disp_in,mu_d_identified,flags,surface,counts,not_counted_why,excluded_why,marker_left_in,marker_right_in,slid,noise_rms_g:table_h,noise_rms_g:table_v,noise_rms_g:block_h,noise_rms_in:lvdt,k_peaks,mu_d_vs_friction,spectrum_ratio_mean,spectrum_ratio_min,spectrum_ratio_max,first_frame_utc,trigger,trigger_frame,pre_trigger_s,command_lag_ms,command_peak_ratio,plan,plan_run_id,model_peak_disp_in_friction,model_peak_disp_in_identified,model_acc_at_peak_g_friction,model_acc_at_peak_g_identified,model_residual_disp_in_friction,model_residual_disp_in_identified,model_mu_d_friction,model_vertical,model_stale"'
check '$SL --db "$DB" runs --csv | grep -q "^1,,hs,0.5,0.250000,1,complete,501,$F1,"'

# --- round trip: replay the run and record it again
$SL --db "$DB" record --driver replay:$F1 --channels map.ini --record-name hs --hpga 0.5 --k 1/4 \
    --rep 1 --quiet || no "replay"
F2=$(q "SELECT file_path FROM run WHERE run_id = 2")
check '[ "$(frames $F2)" = 501 ] && [ "$(rawsum $F1)" = "$(rawsum $F2)" ]'
# same metadata apart from ids, times and the driver: the stored maps are equal
chunk() { python3 - "$1" "$2" <<'P'
import struct, sys
d = open(sys.argv[1], 'rb').read(); i = 12
while i + 8 <= len(d):
    cid, n = d[i:i+4], struct.unpack('<I', d[i+4:i+8])[0]
    if cid == sys.argv[2].encode(): sys.stdout.write(d[i+8:i+8+n].decode().rstrip('\0')); break
    i += 8 + n + (n & 1)
P
}
check '[ -n "$(chunk $F1 slmp)" ] && [ "$(chunk $F1 slmp)" = "$(chunk $F2 slmp)" ]'
# (the sim driver's own provenance, like its URI, is the source's, not the run's)
check '[ "$(chunk $F1 slrn | grep -vE "^(run_id|driver|first_frame_utc|sim_[a-z_]*) =")" = "$(chunk $F2 slrn | grep -vE "^(run_id|driver|first_frame_utc|source_[a-z0-9_]*) =")" ]'
# and the replay says where it came from: the run, its store, its file's hash
check '[ "$(chunk $F2 slrn | grep -E "^source_")" = "$(printf "source_run_id = 1\nsource_store = %s\nsource_sha256 = %s" "$(q "SELECT uuid FROM store_identity")" "$(sha256sum <$F1 | cut -d" " -f1)")" ]'
check '[ "$(q "SELECT source_run_id, source_sha256 = (SELECT sha256 FROM run WHERE run_id = 1) FROM run WHERE run_id = 2")" = "1|1" ]'

# --- sox writes, shakelab replays: integer PCM, 24-bit PCM, float, FLAC
sox -n -r 100 -c 4 -b 16 s16.wav synth 3 sine 1 sine 2 sine 3 sine 4 vol 0.5
sox -n -r 100 -c 4 -b 24 s24.wav synth 3 sine 1 sine 2 sine 3 sine 4 vol 0.5
sox -n -r 100 -c 4 -e floating-point -b 32 f32.wav synth 3 sine 1 sine 2 sine 3 sine 4 vol 0.5
sox s16.wav s16.flac
for f in s16.wav s24.wav f32.wav s16.flac; do
    $SL --db "$DB" record --driver replay:$f --channels map.ini --quiet || no "replay $f"
    last=$(q "SELECT file_path FROM run ORDER BY run_id DESC LIMIT 1")
    check '[ "$(frames $last)" = 300 ]'
    # the same values, read back by sox in one common encoding
    check '[ "$(sox $f -e floating-point -b 64 -t raw - | sha256sum)" = "$(sox $last -e floating-point -b 64 -t raw - | sha256sum)" ]'
done

# --- live status: on a terminal only (script(1) gives the recorder one)
# (a 200-column terminal shows it all; on a 60-column one each status line is
# cut to 60 columns, the \r before it taking none)
script -qec "stty cols 200; $SL --db $DB record --driver '$SIM' --channels map.ini --speed 20 --out live" \
    /dev/null >tty.txt 2>&1
check 'grep -q "frames | table_h" tty.txt && grep -q "(peak " tty.txt && grep -q "overruns 0" tty.txt'
script -qec "stty cols 60; $SL --db $DB record --driver '$SIM' --channels map.ini --speed 20 --out live" \
    /dev/null >tty60.txt 2>&1
check 'grep -q "frames | table_h" tty60.txt && [ "$(tr "\r" "\n" <tty60.txt | grep "frames |" | awk "length > 60" | wc -l)" = 0 ]'
$SL --db "$DB" record --driver "$SIM" --channels map.ini --speed 20 --out live >/dev/null 2>notty.txt
check '[ ! -s notty.txt ]'

# --- a run deliberately off its targets: the first run (the sim at 0.5 g and
# k = 0.25) replayed as one that says 0.4 g and 0.3. The deviations are
# recomputed here from the stored peaks, to 1e-12 (the same double
# operations in another order), as recorded and as `reduce` makes them again
# from the stored run
$SL --db "$DB" record --driver "replay:$F1" --record-name off --hpga 0.4 --k 0.3 \
    --rep 1 --quiet || no "off-target record"
off=$(q "SELECT max(run_id) FROM run")
devs() { q "SELECT abs(hpga_deviation - (hpga_ms2 / (0.4 * 9.80665) - 1)) < 1e-12,
                   abs(k_deviation - (k - 0.3)) < 1e-12,
                   hpga_deviation BETWEEN 0.2 AND 0.3, k_deviation BETWEEN -0.1 AND 0,
                   instr(flags, 'hpga_off_target') > 0 FROM reduction WHERE run_id = $off"; }
# (0.5 / 0.4 - 1 = 0.25 and 0.25 - 0.3 = -0.05; the bands hold the 0.002 g noise's
# few counts on a peak of 5000, and keep the two apart)
check '[ "$(devs)" = "1|1|1|1|1" ]'
$SL --db "$DB" reduce "$off" >/dev/null || no "reduce $off"
check '[ "$(devs)" = "1|1|1|1|1" ]'
# `runs --csv` shows the stored reduction's k (to its 6 decimals), not another column
check '[ "$($SL --db "$DB" runs --csv | awk -F, -v id=$off "\$1 == id { print \$12 }")" = "$(q "SELECT printf('"'"'%.6f'"'"', k) FROM reduction WHERE run_id = $off")" ]'

# --- a realtime run, watched from outside: --duration 2 at 100 S/s is exactly
# 200 frames (sox and python's wave count them); while it records, a second
# process finds its file locked (flock -n, util-linux); and strace counts its
# fsyncs of the file: the README promises one at least every second, so a
# 2 s run makes at least 2 besides the one at its close
RT="sim:motion=$MOT,hpga=0.5,mu_d=0.2,post=30,adc_bits=16"
if command -v strace >/dev/null && strace -o /dev/null true 2>/dev/null; then
    # (LeakSanitizer cannot run under ptrace: an ASan build's leak check is
    # left to the other runs)
    TRACE=(env "ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0"
        strace -f -y -o fsync.txt -e trace=fsync,fdatasync)
else
    TRACE=(); echo "test_daq: strace cannot run here; the fsync count is skipped"
fi
"${TRACE[@]}" $SL --db "$DB" record --driver "$RT" --channels map.ini --speed realtime \
    --duration 2 --quiet --out rt & pid=$!
# the run is seen once its row is committed, and it is committed with its file locked
for _ in $(seq 100); do [ "$(q "SELECT count(*) FROM run WHERE status = 'recording'")" = 1 ] && break; sleep 0.05; done
frt=$(q "SELECT file_path FROM run WHERE status = 'recording'")
check '[ -n "$frt" ] && [ -e "$frt" ] && ! flock -n "$frt" true'
wait $pid || no "realtime record"
check '[ "$(frames "$frt")" = 200 ] && [ "$(python3 -c "import wave, sys; print(wave.open(sys.argv[1]).getnframes())" "$frt")" = 200 ]'
check '[ "$(q "SELECT frames FROM run WHERE file_path = '"'$frt'"'")" = 200 ]'
check 'flock -n "$frt" true'   # and let go when the run is over
if [ ${#TRACE[@]} -gt 0 ]; then
    nsync=$(grep -c "f\(data\)\?sync([0-9]*<[^>]*/$(basename "$frt")>) = 0" fsync.txt)
    echo "test_daq: a 2 s realtime run: $nsync fsyncs of its file"
    check '[ "$nsync" -ge 3 ]'
fi

# --- a run left 'recording' whose file is gone: its recorder is gone too
sqlite3 "$DB" "INSERT INTO run (driver_uri, rate_hz, started_at, status, file_path)
    VALUES ('sim:x', 100, 't', 'recording', 'runs/gone.wav')"
gone=$(q "SELECT max(run_id) FROM run")
check '$SL --db "$DB" runs --csv | grep -q "^$gone,.*,interrupted,"'
check '[ "$(q "SELECT status FROM run WHERE run_id = $gone")" = interrupted ]'

# --- SIGINT ends a run cleanly
# (the signal 1.2 s after the run is seen: its row is committed just before
# its first frame, so the recorder's start-up, slow under a sanitizer, is
# not counted)
before=$(q "SELECT max(run_id) FROM run")
$SL --db "$DB" record --driver "sim:motion=$MOT,hpga=0.5,mu_d=0.2,post=30" --channels map.ini \
    --speed realtime --quiet & pid=$!
for _ in $(seq 200); do
    [ "$(q "SELECT count(*) FROM run WHERE run_id > $before AND status = 'recording'")" = 1 ] && break
    sleep 0.05
done
sleep 1.2; kill -INT $pid; wait $pid; rc=$?
check '[ $rc = 0 ]'
id=$(q "SELECT max(run_id) FROM run")
# (the source had 3300 frames more: stopped short, the run is kept and counts nowhere)
check 'q "SELECT status, message FROM run WHERE run_id = $id" | grep -Eqx "stopped\|stopped by a signal after [0-9]+ of 3301 frames"'
nf=$(frames $(q "SELECT file_path FROM run WHERE run_id = $id"))
# (1.2 s after the run is seen at 100 S/s is 120 frames: less the poll's
# 0.05 s and a block of 10 frames, more the signal's delivery and the block
# under way, up to 0.8 s on a loaded machine)
check '[ "$nf" -gt 80 ] && [ "$nf" -lt 200 ] && [ "$(q "SELECT frames FROM run WHERE run_id = $id")" = "$nf" ]'

# --- SIGKILL at random instants: nothing that reached the file is lost
FULLSIM="sim:motion=$MOT,hpga=0.5,k=0.25,mu_d=0.2,post=30,noise=0.001,seed=9,adc_bits=16"
$SL --db "$DB" record --driver "$FULLSIM" --channels map.ini --quiet --out full || no "full"
full=$(ls full/*.wav)
for i in 1 2 3 4; do
    $SL --db "$DB" record --driver "$FULLSIM" --channels map.ini --speed 4 --quiet --out kill & pid=$!
    sleep "$(awk -v s=$RANDOM 'BEGIN { printf "%.2f", 0.4 + (s % 1800) / 1000 }')"
    kill -KILL $pid; wait $pid 2>/dev/null
    id=$(q "SELECT max(run_id) FROM run")
    f=$(q "SELECT file_path FROM run WHERE run_id = $id")
    check '[ "$(q "SELECT status FROM run WHERE run_id = $id")" = recording ]'
    check '$SL --db "$DB" runs --csv | grep -q "^$id,.*,interrupted,"'
    n=$(frames $f)
    check '[ "$n" -gt 0 ]'
    # the killed file's samples are exactly the first n frames of the full run
    bytes=$((n * 4 * 2))
    check '[ "$(sox $f -t raw - | sha256sum)" = "$(sox $full -t raw - | head -c $bytes | sha256sum)" ]'
    $SL --db "$DB" recover $id >/dev/null || no "recover $id"
    check '[ "$(q "SELECT status, frames, sha256 FROM run WHERE run_id = $id")" = "aborted|$n|$(sha256sum $f | cut -d" " -f1)" ]'
    # and reduced: its HPGA is the largest table count sox finds in the file (1e-4 g a count)
    peak=$(sox "$f" -n remix 1 stat 2>&1 | awk '/^Maximum amplitude/ { a = $3 } /^Minimum amplitude/ { b = -$3 }
        END { print 3.2768 * (a > b ? a : b) }')
    # (within 5e-4 g: the reduction removes the pre-event mean, 100 samples of
    # the 0.001 g noise, so 1e-4 g of spread, at five times that; a count is 1e-4 g)
    h=$(q "SELECT hpga_ms2 / 9.80665 FROM reduction WHERE run_id = $id")
    echo "test_daq: killed at frame $n: HPGA $h g, the file's peak $peak g"
    check 'awk -v h="$h" -v p="$peak" "BEGIN { exit !(h != \"\" && h - p < 5e-4 && p - h < 5e-4) }"'
done
expect 1 "nothing to recover" $SL --db "$DB" recover 1

# --- bad input: a clear message, exit 1
printf 'not audio\n' >text.wav
cat >map6.ini <<'M'
[channel x]
input = 5
role = other
unit = V
M
expect 1 "unknown driver 'nope'" $SL --db "$DB" record --driver nope:x --channels map.ini
# a source that cannot be opened leaves nothing: no run, no id used, no file
before=$(q "SELECT count(*), max(run_id) FROM run"); files=$(find . -name '*.wav' | wc -l)
expect 1 "cannot open" $SL --db "$DB" record --driver replay:missing.wav --channels map.ini
check '[ "$(q "SELECT count(*), max(run_id) FROM run")" = "$before" ] && [ "$(find . -name "*.wav" | wc -l)" = "$files" ]'
expect 1 "text.wav: not a readable sound file" $SL --db "$DB" record --driver replay:text.wav --channels map.ini
expect 1 "has 4 channels; channel 'x' needs input 5" $SL --db "$DB" record --driver replay:s16.wav --channels map6.ini
expect 1 "is at 100 samples/s, not 200 (--rate)" $SL --db "$DB" record --driver replay:s16.wav --channels map.ini --rate 200
touch afile
expect 1 "afile/out: cannot write there" $SL --db "$DB" record --driver replay:s16.wav --channels map.ini --out afile/out
expect 1 "missing.ini: cannot open" $SL --db "$DB" record --driver replay:s16.wav --channels missing.ini
if $SL record --driver list | grep -q '^comedi '; then
    expect 1 "comedi: /dev/nonexistent0: no such device" $SL --db "$DB" record --driver comedi:/dev/nonexistent0 --channels map.ini
    expect 1 "comedi: /dev/null: not a comedi device" $SL --db "$DB" record --driver comedi:/dev/null --channels map.ini
    expect 1 "comedi: unknown option 'gain=2' (comedi:DEVICE[,cal=FILE])" $SL --db "$DB" record --driver comedi:/dev/null,gain=2 --channels map.ini
    expect 1 "comedi: cal=nope.cal: cannot read it" $SL --db "$DB" record --driver comedi:/dev/null,cal=nope.cal --channels map.ini
else   # a build without libcomedi says so
    expect 1 "comedi was not built" $SL --db "$DB" record --driver comedi:/dev/comedi0 --channels map.ini
fi
expect 1 "sim: hpga=G (> 0) is required" $SL --db "$DB" record --driver "sim:motion=$MOT,mu_d=0.2" --channels map.ini
expect 2 "--k: 11 is outside [-10, 10]" $SL --db "$DB" record --driver replay:s16.wav --channels map.ini --k 11
# a full disk: the file-size limit stops the writes; the run fails, the file reads
# (a fresh store, far below the 2 MB limit; the run would be 19 MB)
big="sim:motion=$MOT,hpga=0.5,mu_d=0.2,post=6000"
DB=$T/small.db
( ulimit -f 2048; $SL --db "$DB" record --driver "$big" --channels map.ini --quiet --out full2 ) \
    >out.txt 2>err.txt; rc=$?
check '[ $rc = 1 ] && grep -q "write failed" err.txt'
id=$(q "SELECT max(run_id) FROM run")
check '[ "$(q "SELECT status FROM run WHERE run_id = $id")" = failed ]'
f=$(q "SELECT file_path FROM run WHERE run_id = $id")
n=$(frames $f)
check '[ "$n" -gt 1000 ] && [ "$(q "SELECT frames FROM run WHERE run_id = $id")" = "$n" ]'

# --- the stores this test made hold no row whose parent is gone
for db in "$T/d.db" "$T/small.db"; do
    check '[ -z "$(sqlite3 "$db" "PRAGMA foreign_key_check")" ] && [ "$(sqlite3 "$db" "PRAGMA integrity_check")" = ok ]'
done

finish test_daq
