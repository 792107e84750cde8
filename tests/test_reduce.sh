#!/usr/bin/env bash
# test_reduce.sh — reduction and friction end to end, against independent
# answers: the exact solver run by `shakelab slide` on the same input, files
# made with sox whose peaks are known, and the report's friction numbers.
# usage: test_reduce.sh SHAKELAB   (env SHAKELAB_SOURCE, SHAKELAB_SHARED)
SL=$(realpath "$1")
SRC=${SHAKELAB_SOURCE:?}
. "$(dirname "$0")/lib.sh"
DB=$T/r.db
# every sqlite3 here is lib.sh's, with a busy timeout; and each runs after the
# shakelab before it has ended (none beside a writer: see the runs CSV below)
q() { sqlite3 -batch -noheader "$DB" "$1"; }
within() { awk -v a="$1" -v b="$2" -v t="$3" 'BEGIN { exit !(a != "" && b != 0 && (a - b) / b <= t && (b - a) / b <= t) }'; }
last() { q "SELECT max(run_id) FROM run"; }
red() { q "SELECT $1 FROM reduction WHERE run_id = ${2:-$(last)}"; }
flags() { red flags "${1:-}"; }

# the rig's map: accelerometers at 1e-4 g a count (2 g full scale), the LVDT
# at 1e-3 in a count (20 in stroke)
cp "$SRC/fixtures/rig.ini" map.ini

# --- 0. the bundled recorded run (fixtures/halfsine-run.wav, written by an
# earlier shakelab) replays and reduces to the solver's answer; sox reads it
FR=$SRC/fixtures/halfsine-run.wav
check '[ "$(sox --i -c "$FR")" = 4 ] && [ "$(sox --i -r "$FR")" = 100 ] && [ "$(sox --i -s "$FR")" = 501 ]'
peak=$(sox "$FR" -n remix 1 stat 2>&1 | awk '/^Maximum amplitude/ { print 3.2768 * $3 }')
check 'within "$peak" 0.5 2e-4'                        # the table's peak count, 1e-4 g each
$SL --db "$DB" record --quiet --channels map.ini --driver "replay:$FR" \
    --record-name halfsine --hpga 0.5 --k 1/4 --rep 1 || no "replay the fixture"
want=$($SL slide "$SRC/fixtures/halfsine-0.5g-0.5s.at2" --hpga 0.5 --k 1/4 --mu-d 0.2 --csv | tail -1)
# the file holds counts (1e-4 g, 1e-3 in) of a noiseless run: each number is
# the solver's to the counts. HPGA: half a count in 0.5 g is 1e-4 (2e-4 allows
# the offset's); VPGA 0.125 g, 8e-4 a count; the peak 9.433 in, 1.1e-4 a count
# of 1e-3 in; acc at the peak and mu_d, 0.2 g, 5e-4 a count. The block stops
# after the pulse, the floor at rest: acc at the peak is mu_d g exactly
check 'within "$(red "hpga_ms2 / 9.80665")" 0.5 2e-4'
check 'within "$(red k)" 0.25 1e-3'
check 'within "$(red "peak_disp_m / 0.0254")" "$(echo "$want" | cut -d, -f1)" 2e-4'
check 'within "$(red "acc_at_peak_ms2 / 9.80665")" "$(echo "$want" | cut -d, -f2)" 5e-4'
check 'within "$(red mu_d_identified)" 0.2 5e-4'
check '[ -z "$(flags)" ]'
check '[ "$(sox "$FR" -t raw - | sha256sum)" = "$(sox "$(q "SELECT file_path FROM run WHERE run_id = $(last)")" -t raw - | sha256sum)" ]'

# --- 1. a run from a real record reduces to the solver's own answer
R=${SHAKELAB_SHARED:-}/records/Kobe_Japan_1995__KJM-000.txt
if [ -r "$R" ]; then
    $SL --db "$DB" record --quiet --record-name kobe --hpga 0.5 --k 1/3 --rep 1 --channels map.ini \
        --driver "sim:motion=$R,dt=0.02,hpga=0.5,k=0.333333333,mu_s=0.3,mu_d=0.21,noise=0.002,seed=4,adc_bits=16" ||
        no "sim record"
    want=$($SL slide "$R" --dt 0.02 --hpga 0.5 --k 1/3 --mu-s 0.3 --mu-d 0.21 --csv | tail -1 | cut -d, -f1)
    got_h=$(red "hpga_ms2 / 9.80665"); got_k=$(red k); got_p=$(red "peak_disp_m / 0.0254"); got_m=$(red mu_d_identified)
    want_a=$($SL slide "$R" --dt 0.02 --hpga 0.5 --k 1/3 --mu-s 0.3 --mu-d 0.21 --csv | tail -1 | cut -d, -f2)
    got_a=$(red "acc_at_peak_ms2 / 9.80665")
    echo "test_reduce: Kobe sim run: HPGA $got_h g, k $got_k, peak $got_p in (solver $want), mu_d $got_m, acc at peak $got_a g (solver $want_a)"
    # the sim adds Gaussian noise of 0.002 g to each accelerometer sample and
    # none to the LVDT (counts of 1e-3 in). HPGA: the peak sample's noise,
    # 3 sigma = 0.006 g, 1.2 % of 0.5 g (1.5 % with the neighbours it may
    # lift over it); k: VPGA's noise is 1.2 % of 0.167 g, 3 % is 2.5 sigma
    # (seed fixed); the peak: a count (1.8e-4 of 5.54 in) and sampling the
    # stop at 100 S/s (mu_d g dt^2 / 8 = 2.6e-5 m, 1.8e-4): 5e-4; mu_d: the
    # median of ~108 samples of sigma 0.0022 (the stored scatter) varies by
    # 2.7e-4, 0.13 %: 3 sigma and half a count, 0.5 %; acc at the peak is one
    # block sample, 3 sigma of its noise 0.006 g = 2.9 % of 0.209 g: 3 %
    check 'within "$got_h" 0.5 0.015'
    check 'within "$got_k" 0.333333333 0.03'
    check 'within "$got_p" "$want" 5e-4'
    check 'within "$got_m" 0.21 0.005'
    check '[ -z "$(flags)" ]'
    check 'within "$got_a" "$want_a" 0.03'
    check '[ "$(red "json_extract(processing, '"'"'$.version'"'"')")" = 3 ]'
else
    echo "test_reduce: $R absent, the real-record check is skipped"
fi

# --- 2. files made with sox: known peaks, and each flag from a file made to raise it
# four channels at 100 S/s, 16-bit counts; the map's 1e-4 g/count makes full
# scale 3.2767 g > 2 g full_scale, so clipping is what reaches 2 g. The clean
# run holds together: table_h 1 s at rest, then a 1 Hz sine of 0.4 g, table_v
# 0.3 of it (k = 0.3), the LVDT out and back from rest, x = 2.5 in (1 - cos(pi
# t / 2)) / 2 over the 4 s, and the block's acceleration the table's plus x''.
# Each file made to fail is the clean run with one fault, and raises that
# fault's flag and no other (python writes the counts, sox the files)
cat >gen.py <<"P"
import math, random, struct
def clean():
    rows = []
    for i in range(500):
        t = i / 100
        u = max(0.0, t - 1)
        th = 0.4 * math.sin(2 * math.pi * u) if t >= 1 else 0.0
        tv = 0.12 * math.sin(2 * math.pi * u) if t >= 1 else 0.0
        x = 2.5 * (1 - math.cos(math.pi * u / 2)) / 2 if t >= 1 else 0.0
        xdd = 2.5 * 0.0254 * (math.pi / 2) ** 2 / 2 * math.cos(math.pi * u / 2) if t >= 1 else 0.0
        rows.append([th / 1e-4, tv / 1e-4, (th + xdd / 9.80665) / 1e-4, x / 0.001])
    return rows
def pcm(name, rows):
    s = [round(v) for r in rows for v in r]
    open(name, "wb").write(struct.pack("<%dh" % len(s), *s))
pcm("clean.raw", clean())
r = clean()
for i in range(300, 320): r[i][0] = 20000          # table_h held at its 2 g full scale
pcm("clip.raw", r)
r = clean()
for row in r: row[1] = 0                           # table_v silent
pcm("flat.raw", r)
r = clean(); r[300][0] = 1.9 / 1e-4                # one sample of 1.9 g in table_h
pcm("spike.raw", r)
r = clean()
for row in r: row[3] = min(row[3] * 10, 20000)     # the LVDT past its 20 in stroke
pcm("stroke.raw", r)
r = clean(); g = random.Random(7)
for i in range(100): r[i][0] += g.gauss(0, 0.03 / 1e-4)   # table_h shaking before the motion
pcm("noisy.raw", r)
# a NaN in table_h, in a float WAV of counts (sox clips NaN to -1, so this
# one is written directly: a 44-byte IEEE-float header and the samples)
r = clean(); r[250][0] = float("nan")
s = [float(v) for row in r for v in row]
data = struct.pack("<%df" % len(s), *s)
hdr = b"RIFF" + struct.pack("<I", 36 + len(data)) + b"WAVEfmt " + struct.pack("<IHHIIHH", 16, 3, 4, 100, 1600, 16, 32) + b"data" + struct.pack("<I", len(data))
open("nan.wav", "wb").write(hdr + data)
P
python3 gen.py || no "write the counts"
for f in clean clip flat spike stroke noisy; do
    sox -t raw -r 100 -e signed -b 16 -c 4 $f.raw $f.wav || no "sox $f"
done
check '[ "$(sox --i -s nan.wav)" = 500 ] && [ "$(sox --i -s clean.wav)" = 500 ]'
rec() { $SL --db "$DB" record --quiet --channels map.ini --driver "replay:$1" "${@:2}"; }
rec clean.wav --hpga 0.4 --k 0.3 || no "record clean"
check 'within "$(red "hpga_ms2 / 9.80665")" 0.4 0.001'
check 'within "$(red k)" 0.3 0.002'
check 'awk -v d="$(red hpga_deviation)" -v k="$(red k_deviation)" "BEGIN { exit !(d * d < 1e-6 && k * k < 4e-6) }"'
check '[ "$(red "round(pre_event_s, 2)")" = 1.0 ]'
check 'within "$(red "peak_disp_m / 0.0254")" 2.5 0.002'
check '[ -z "$(flags)" ]'
# the faults, each alone: table_h held at its 2 g full scale for 0.2 s; table_v
# silent; one sample of 1.9 g in table_h; the LVDT driven past its 20 in
# stroke; table_h shaking (0.03 g rms) before the motion; a NaN in table_h
# (a float WAV, as sox would clip a NaN)
for f in clip:clipped:table_h flat:flat:table_v spike:spike:table_h stroke:lvdt_stroke \
    noisy:noisy_pre:table_h nan:nonfinite:table_h; do
    rec "${f%%:*}.wav" || no "record ${f%%:*}"
    check '[ "$(flags)" = "${f#*:}" ]'
done
# achieved HPGA more than 10 % off the target
rec clean.wav --hpga 0.5
check 'flags | grep -q "hpga_off_target"'
rec clean.wav --hpga 0.42
check '! flags | grep -q "hpga_off_target"'
# a map without some roles: the values it can, a flag for the rest
printf '[channel table_h]\ninput = 0\nrole = table_h\nunit = g\nscale = 0.0001\n' >only_h.ini
$SL --db "$DB" record --quiet --channels only_h.ini --driver replay:clean.wav || no "partial map"
check 'within "$(red "hpga_ms2 / 9.80665")" 0.4 0.001'
check 'flags | grep -q "no_table_v" && flags | grep -q "no_lvdt" && flags | grep -q "no_block_h"'
check '[ "$(red "peak_disp_m IS NULL")" = 1 ]'
# the CSV of runs carries the reduction
# (the CSV written and the store closed first, then the run id read: the
# sqlite3 shell never beside shakelab, busy timeout or not)
$SL --db "$DB" runs --csv >runs.csv || no "runs --csv"
id=$(last)
check 'grep "^$id," runs.csv | grep -q ",0.400[0-9]*,,,,,,,\"no_table_v,no_block_h,no_lvdt\",default,0,no target,,,,,[0-9.e-]*,,,,,,,,,[0-9TZ:.-]*,manual,,,,,,,,,,,,,,,0$"'

# the reduction made while each run streamed in is, to the bit, that of its
# file read back (reduce again); every column at 17 digits
every() { q "SELECT run_id, processing, $(for c in hpga_ms2 hpga_time_s vpga_ms2 vpga_time_s k \
    peak_disp_m peak_disp_time_s acc_at_peak_ms2 peak_block_acc_ms2 residual_disp_m slide_time_s \
    mu_d_identified mu_d_scatter hpga_deviation k_deviation pre_event_s; do
    printf "printf('%%!.17g', %s), " $c; done) mu_d_samples, flags FROM reduction ORDER BY run_id"; }
every >streamed.txt
$SL --db "$DB" reduce --all >/dev/null || no "reduce --all"
every >reread.txt
check '[ "$(wc -l <streamed.txt)" -ge 10 ] && cmp -s streamed.txt reread.txt'

# --- 3. permanent markers against the LVDT (residual 2.5 sin(pi/2 x 4)... the clean run)
id=$(q "SELECT min(run_id) FROM run WHERE file_path LIKE '%' AND run_id IN (SELECT run_id FROM reduction WHERE flags = '' AND abs(peak_disp_m / 0.0254 - 2.5) < 0.01)")
res=$(red "abs(residual_disp_m) / 0.0254" "$id")
$SL --db "$DB" runs set "$id" --marker-left-in "$res" --marker-right-in "$res" >/dev/null || no "runs set"
check '! flags "$id" | grep -q markers_disagree'
$SL --db "$DB" runs set "$id" --marker-left-in 3 --marker-right-in 3 >/dev/null
check 'flags "$id" | grep -q markers_disagree'
check 'within "$(q "SELECT marker_left_m / 0.0254 FROM run WHERE run_id = $id")" 3 1e-12'
expect 1 "no run 999" $SL --db "$DB" runs set 999 --marker-left-in 1

# --- 4. reduce --all after a change of processing = each run alone
$SL --db "$DB" reduce --all --lowpass 20 >/dev/null || no "reduce --all"
q "SELECT run_id, hpga_ms2, k, peak_disp_m, mu_d_identified, flags, processing FROM reduction ORDER BY run_id" >all.txt
for id in $(q "SELECT run_id FROM reduction ORDER BY run_id"); do
    $SL --db "$DB" reduce "$id" --lowpass 20 >/dev/null || no "reduce $id"
done
q "SELECT run_id, hpga_ms2, k, peak_disp_m, mu_d_identified, flags, processing FROM reduction ORDER BY run_id" >one.txt
check '[ -s all.txt ] && cmp -s all.txt one.txt'
check '[ "$(q "SELECT count(*) FROM reduction WHERE json_extract(processing, '"'"'$.lowpass.cutoff_hz'"'"') = 20")" = "$(q "SELECT count(*) FROM reduction")" ]'
expect 2 "give RUN ids or --all" $SL --db "$DB" reduce
expect 2 "bad processing option" $SL --db "$DB" reduce --all --lowpass -1
expect 2 "bad processing option" $SL --db "$DB" reduce --all --lowpass 20 --lowpass-order 3
# the options given are the ones used, and stored
$SL --db "$DB" reduce "$id" --lowpass 15 --lowpass-order 2 --pre-event 0.5 --spike-fraction 0.3 >/dev/null ||
    no "reduce with options"
proc() { red "json_extract(processing, '\$.$1')" "$id"; }
check '[ "$(proc lowpass.order) $(proc lowpass.cutoff_hz) $(proc pre_event_s) $(proc spike_fraction)" = "2 15 0.5 0.3" ]'

# --- 5. friction: the report's numbers, and bad values refused
FDB=$T/f.db
for f in 14.0 14.5 14.2 14.6 14.2; do $SL --db "$FDB" friction add pull --force $f --normal 100 >/dev/null; done
# tan 24.40 deg = 0.45357, tan 24.54 deg = 0.45648: mean 0.45503
for a in 24.40 24.54; do $SL --db "$FDB" friction add tilt --angle $a >/dev/null; done
$SL --db "$FDB" friction summary --csv >fr.csv
check '[ "$(head -1 fr.csv)" = "method,n,mu_s,scale,mu_d" ]'
check 'grep -q "^pull,5,0.143000,0.7,0.100100$" fr.csv'
mu_t=$(python3 -c "import math; print('%.6f' % ((math.tan(math.radians(24.40)) + math.tan(math.radians(24.54))) / 2))")
check 'grep -q "^tilt,2,$mu_t,0.7," fr.csv'
check 'awk -F, "/^all,/ { exit !(\$2 == 7 && sprintf(\"%.3f\", \$3) == \"0.299\" && sprintf(\"%.3f\", \$5) == \"0.209\") }" fr.csv'
check '$SL --db "$FDB" friction summary --scale 0.8 --csv | grep -q "^all,7,0.2[0-9]*,0.8,"'
expect 2 "--normal: 0 is outside (0, 1e+09] N" $SL --db "$FDB" friction add pull --force 1 --normal 0
expect 2 "--force: -1 is outside [0, 1e+09] N" $SL --db "$FDB" friction add pull --force -1 --normal 10
expect 2 "--angle: 90 is outside [0, 90) degrees" $SL --db "$FDB" friction add tilt --angle 90
expect 2 "--angle: -1 is outside [0, 90) degrees" $SL --db "$FDB" friction add tilt --angle -1
expect 2 "pull or tilt" $SL --db "$FDB" friction add slide --angle 3
expect 1 "no friction tests for surface 'raised-floor'" $SL --db "$FDB" friction summary --surface raised-floor
check '[ "$(sqlite3 "$FDB" "SELECT count(*) FROM friction_test")" = 7 ]'
# predict at mu_d from friction, and the campaign says which estimate it used
$SL --db "$FDB" motion generate --name m --count 4 --seed 3 >/dev/null
$SL --db "$FDB" predict --motions m --mu-d friction --hpga 0.5 --k 0 --csv >pf.csv || no "predict friction"
mud=$(sqlite3 "$FDB" "SELECT mu_d_grid, mu_d_source, json_extract(friction_estimate, '\$.mu_d'), json_extract(friction_estimate, '\$.scale_source') FROM campaign")
check 'echo "$mud" | grep -q "|friction|0.209[0-9]*|Table C1"'
check 'awk -F, "NR == 2 { exit !(sprintf(\"%.4f\", \$3) == \"0.2093\") }" pf.csv'
expect 1 "no friction tests for surface 'other'" $SL --db "$FDB" predict --motions m --mu-d friction --surface other

# --- saturation: raw codes at the converter's end are no measurement. The
# sim rig's 12-bit ADC at 1e-4 g a count ends at 0.2048 g: a 0.5 g run
# saturates the table and the block (issue 13's case); HPGA, k and mu_d are
# refused, not reported as 0.2048 g and 0.81
MOTF=$SRC/fixtures/halfsine-0.5g-0.5s.at2
$SL --db "$DB" record --quiet --channels map.ini --hpga 0.5 --k 1/4 \
    --driver "sim:motion=$MOTF,mu_s=0.3,mu_d=0.21,noise=0.002,adc_bits=12" || no "12-bit record"
check 'flags | grep -q "saturated:table_h" && flags | grep -q "saturated:block_h"'
check '! flags | grep -q "hpga_off_target\|k_off_target"'
check '[ "$(red "hpga_ms2 IS NULL AND k IS NULL AND mu_d_identified IS NULL")" = 1 ]'
check '[ "$(q "SELECT flag_reason FROM run_count WHERE run_id = $(last)")" = saturated ]'
# the same file reduced again from its file (its codes line) says the same
$SL --db "$DB" reduce "$(last)" >/dev/null || no "reduce the 12-bit run"
check 'flags | grep -q "saturated:table_h" && [ "$(red "hpga_ms2 IS NULL")" = 1 ]'
check 'grep -aq "codes0 = -2048 2047" "$(q "SELECT file_path FROM run WHERE run_id = $(last)")"'
# at 16 bits the same run is clean of it
$SL --db "$DB" record --quiet --channels map.ini --hpga 0.5 --k 1/4 \
    --driver "sim:motion=$MOTF,mu_s=0.3,mu_d=0.21,noise=0.002,adc_bits=16" || no "16-bit record"
check '! flags | grep -q saturated && [ "$(red "hpga_ms2 IS NOT NULL")" = 1 ]'
# a file made by sox, clipped at its 16-bit full scale (a sine driven 6 dB
# over): saturated at the end codes, and clipped at the map's full_scale
# (3.2767 g = 32767 counts of 1e-4 g); the same sine 6 dB under is neither
sox -q -n -r 100 -b 16 -c 4 hot.wav synth 6 sine 2 gain -h 6 2>/dev/null ||
    sox -q -n -r 100 -b 16 -c 4 hot.wav synth 6 sine 2 gain 6 2>/dev/null
sox -q -n -r 100 -b 16 -c 4 cool.wav synth 6 sine 2 gain -6
sed 's/^full_scale = 2.0$/full_scale = 3.2767/' map.ini >fs.ini
$SL --db "$DB" record --quiet --channels fs.ini --driver replay:hot.wav || no "replay hot"
check 'flags | grep -q "saturated:table_h" && flags | grep -q "clipped:table_h"'
$SL --db "$DB" record --quiet --channels fs.ini --driver replay:cool.wav || no "replay cool"
check '! flags | grep -q "saturated\|clipped"'

# --- noise floors (issue 13, item 2): the pre-event window's rms per
# sensor, in runs --csv; k by least squares, so that noise does not raise it:
# at 0.002 g of noise the reduced k at k = 0 is within 0.01 and at k = 1/3
# within 2 % (VPGA / HPGA, k_peaks, is about 0.025 and 0.3345); no clean run
# at noise 0 to 0.01 g raises a flag; a table peak within 3 times its noise
# is below_noise
for nz in 0 0.002 0.01; do
    for k in 0 1/3; do
        $SL --db "$DB" record --quiet --channels map.ini --hpga 0.5 --k $k \
            --driver "sim:motion=$MOTF,mu_s=0.3,mu_d=0.21,noise=$nz,seed=8,adc_bits=16" ||
            no "noise $nz k $k"
        check '[ -z "$(flags)" ]'
        if [ "$nz" = 0.002 ]; then
            got=$(red k)
            if [ "$k" = 0 ]; then
                check 'awk -v k="$got" "BEGIN { exit !(k < 0.01 && k > -0.01) }"'
            else
                check 'within "$got" 0.333333333 0.02'
            fi
        fi
    done
done
$SL --db "$DB" runs --csv >noise.csv
check 'python3 - noise.csv <<"PY"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))[-6:]
for r, nz in zip(rows, [0, 0, 0.002, 0.002, 0.01, 0.01]):
    for ch in ("table_h", "table_v", "block_h"):
        got = float(r["noise_rms_g:" + ch])
        # the rms of ~100 samples of the noise: 7 % a standard error
        assert (got == 0) if nz == 0 else abs(got / nz - 1) < 0.3, (ch, got, nz)
    assert r["slid"] == "1" and float(r["noise_rms_in:lvdt"]) == 0, r
PY'
$SL --db "$DB" record --quiet --channels map.ini --hpga 0.005 --k 0 \
    --driver "sim:motion=$MOTF,mu_s=0.3,mu_d=0.21,noise=0.002,seed=8,adc_bits=16" || no "tiny"
check 'flags | grep -q "below_noise:table_h" && [ "$(red "slide_time_s")" = 0.0 ]'
check '$SL --db "$DB" runs --csv | python3 -c "import csv, sys; assert list(csv.DictReader(sys.stdin))[-1][\"slid\"] == \"0\""'

# --- k in its physical range (issue 13, item 6): the vertical in opposite
# phase is recorded and reduced with its sign (k_peaks, a ratio of peaks,
# has none); the solver at k = -1/4 gives what the sim rig's LVDT shows
$SL --db "$DB" record --quiet --channels map.ini --hpga 0.5 --k -1/4 \
    --driver "sim:motion=$MOTF,mu_s=0.3,mu_d=0.21,adc_bits=16" || no "record at k = -1/4"
check 'within "$(red k)" -0.25 0.002 && within "$(red k_peaks)" 0.25 0.002 && [ -z "$(flags)" ]'
want=$($SL slide "$MOTF" --hpga 0.5 --k -1/4 --mu-s 0.3 --mu-d 0.21 --csv | tail -1 | cut -d, -f1)
check 'within "$(red "peak_disp_m / 0.0254")" "$want" 2e-4'
expect 1 "makes the normal force g + k a vanish at t = " $SL slide "$MOTF" --hpga 0.5 --k -3 --mu-d 0.2

# --- the LVDT against the accelerometers (issue 13, item 8): each slide's
# travel, the double integral of (block - table) from rest, agrees with the
# LVDT's on a clean run; the same counts read through a map whose LVDT scale
# is twice the true one raise lvdt_accel_disagree and no other flag
$SL --db "$DB" record --quiet --channels map.ini --hpga 0.5 --k 1/4 \
    --driver "sim:motion=$MOTF,mu_s=0.3,mu_d=0.21,noise=0.002,seed=4,adc_bits=16" || no "clean run"
check '[ -z "$(flags)" ]'
sox "$(q "SELECT file_path FROM run WHERE run_id = $(last)")" lv.wav
sed '/^\[channel lvdt\]/,$ s/^scale = 0.001$/scale = 0.002/' map.ini >lv2.ini
check '[ "$(grep -c "^scale = 0.002$" lv2.ini)" = 1 ]'
$SL --db "$DB" record --quiet --channels lv2.ini --driver replay:lv.wav --hpga 0.5 --k 1/4 ||
    no "replay through a wrong LVDT scale"
check '[ "$(flags)" = lvdt_accel_disagree ]'
$SL --db "$DB" record --quiet --channels map.ini --driver replay:lv.wav --hpga 0.5 --k 1/4 ||
    no "replay through the right map"
check '[ -z "$(flags)" ]'

# --- a low-pass never changes the sliding side (issue 13, item 3): on
# noise-free sim runs (the fixture, and Kobe when ../shared is there) at
# 20 and 10 Hz the acceleration at the peak moves by <= 0.01 g and mu_d by
# <= 0.002 (the block is read as recorded; only mu_d's g + yg is filtered)
LP=$T/lp.db
for m in "$MOTF" ${SHAKELAB_SHARED:+"$SHAKELAB_SHARED/records/Kobe_Japan_1995__KJM-000.txt,dt=0.02"}; do
    [ -r "${m%%,*}" ] || continue
    $SL --db "$LP" record --quiet --channels map.ini --hpga 0.5 --k 1/3 \
        --driver "sim:motion=$m,mu_s=0.3,mu_d=0.21" || no "lowpass run"
done
lpv() { sqlite3 -csv "$LP" "SELECT acc_at_peak_ms2 / 9.80665, mu_d_identified FROM reduction ORDER BY run_id"; }
lpv >lp0.csv
for hz in 20 10; do
    $SL --db "$LP" reduce --all --lowpass $hz >/dev/null || no "reduce --lowpass $hz"
    lpv >lp$hz.csv
    check 'python3 - lp0.csv lp$hz.csv <<"PY"
import csv, sys
a, b = (list(csv.reader(open(p))) for p in sys.argv[1:3])
assert len(a) == len(b) > 0
for x, y in zip(a, b):
    assert abs(float(x[0]) - float(y[0])) <= 0.01 and abs(float(x[1]) - float(y[1])) <= 0.002, (x, y)
PY'
done
check '[ "$(sqlite3 "$LP" "SELECT DISTINCT json_extract(processing, '"'"'$.lowpass.cutoff_hz'"'"') FROM reduction")" = 10 ]'

# --- the achieved table motion against its input (issue 13, item 8): the
# 5 %-damped spectrum of table_h over the input's scaled to the target, at
# 14 periods over 0.1-2 s, against python's own SDOF (Newmark's average
# acceleration, 20 sub-steps a sample) on the file's counts as sox reads
# them and on the input written again from its formula. They agree to 4e-4
# (shakelab samples the peak at h/T <= 0.1 on both sides, python finer)
SP=$T/sp.db
python3 - <<"PY"
import math
for name, t0, n in (("hs.txt", 0.5, 201), ("long.txt", 1.0, 301)):
    with open(name, "w") as f:
        for i in range(n):
            t = i * 0.01
            f.write("%.17g\n" % (0.5 * math.sin(math.pi * t / t0) if t <= t0 else 0.0))
PY
cat >sdof.py <<"PY"
import math, subprocess, sys
# 5 %-damped SDOF by Newmark's average acceleration, 20 sub-steps a sample
# (excitation linear between samples), from rest, 2 periods of rest after
def psa(acc, dt, T, zeta=0.05, sub=20):
    w = 2 * math.pi / T
    a = list(acc) + [0.0] * int(math.ceil(2 * T / dt))
    h = dt / sub
    k = w * w + 2 * zeta * w * 2 / h + 4 / (h * h)
    u = v = 0.0
    acc0 = -a[0] - 2 * zeta * w * v - w * w * u
    top = 0.0
    for i in range(1, len(a)):
        for j in range(1, sub + 1):
            p = -(a[i - 1] + (a[i] - a[i - 1]) * j / sub)
            rhs = p + (4 / (h * h) * u + 4 / h * v + acc0) + 2 * zeta * w * (2 / h * u + v)
            un = rhs / k
            vn = 2 / h * (un - u) - v
            acc0 = 4 / (h * h) * (un - u) - 4 / h * v - acc0
            u, v = un, vn
            top = max(top, abs(u))
    return w * w * top
wav, pre_s, inp = sys.argv[1], float(sys.argv[2]), sys.argv[3]
out = subprocess.run(['sox', wav, '-t', 'dat', '-'], capture_output=True, text=True, check=True).stdout
th = [float(l.split()[1]) * 32768 * 1e-4 for l in out.splitlines() if not l.startswith(';')]
npre = int(round(pre_s * 100))
mu = sum(th[:npre]) / npre
th = [x - mu for x in th]
x = [float(l) for l in open(inp)]
s = 0.5 / max(abs(v) for v in x)
r = []
for i in range(14):
    T = 0.1 * 20 ** (i / 13)
    r.append(psa(th, 0.01, T) / (s * psa(x, 0.01, T)))
print('%.6f,%.6f,%.6f' % (sum(r) / 14, min(r), max(r)))
PY
$SL --db "$SP" motion import --name halfsine "$MOTF" >/dev/null || no "import the half-sine"
$SL --db "$SP" motion import --name longer --dt 0.01 long.txt >/dev/null || no "import a longer pulse"
spr() { sqlite3 -csv "$SP" "SELECT spectrum_ratio_mean, spectrum_ratio_min, spectrum_ratio_max FROM reduction WHERE run_id = (SELECT max(run_id) FROM run)"; }
spf() { sqlite3 "$SP" "SELECT flags || '|' || coalesce(spectrum_input, '') FROM reduction WHERE run_id = (SELECT max(run_id) FROM run)"; }
sprec() { $SL --db "$SP" record --quiet --channels map.ini --hpga 0.5 --k 1/4 "$@"; }
agree() { # stored ratios against python's, on run file $1 and input $2
    python3 - "$(spr)" "$(python3 sdof.py "$1" 1.0 "$2")" <<"PY"
import sys
a, b = ([float(x) for x in s.split(",")] for s in sys.argv[1:3])
assert all(abs(x - y) <= 2e-3 * y for x, y in zip(a, b)), (a, b)
PY
}
# the fixture's run, named by the stored half-sine: the input it was made of
sprec --driver "replay:$FR" --record-name halfsine || no "replay as halfsine"
check '[ "$(spf)" = "|the stored motion '"'halfsine'"'" ]'
check 'agree "$FR" hs.txt'
# the same run named by a pulse twice as long: off target, that flag alone
sprec --driver "replay:$FR" --record-name longer || no "replay as longer"
check '[ "$(spf)" = "spectrum_off_target|the stored motion '"'longer'"'" ]'
check 'agree "$FR" long.txt'
# the right input at a target the table missed, low and high: every ratio
# is achieved / target HPGA, beyond 20 % on one side, flagged with the HPGA
sprec --driver "replay:$FR" --record-name halfsine --hpga 0.7 || no "replay at 0.7 g"
check '[ "$(spf)" = "hpga_off_target,spectrum_off_target|the stored motion '"'halfsine'"'" ]'
check 'python3 -c "import sys; m, lo, hi = map(float, sys.argv[1].split(\",\")); assert abs(hi - 0.5 / 0.7) < 1e-3 and hi - lo < 2e-4" "$(spr)"'
sprec --driver "replay:$FR" --record-name halfsine --hpga 0.4 || no "replay at 0.4 g"
check '[ "$(spf)" = "hpga_off_target,spectrum_off_target|the stored motion '"'halfsine'"'" ]'
check 'python3 -c "import sys; m, lo, hi = map(float, sys.argv[1].split(\",\")); assert abs(lo - 0.5 / 0.4) < 1e-3 and hi - lo < 2e-4" "$(spr)"'
# a record no store holds: not compared, and said so
sprec --driver "replay:$FR" --record-name elsewhere || no "replay as elsewhere"
check '[ "$(spf)" = "|not compared: no stored motion '"'elsewhere'"', and the driver plays none" ] && [ "$(spr)" = ",," ]'
# the sim driver's own motion, with 0.002 g of noise on the table
sprec --driver "sim:motion=$MOTF,mu_d=0.2,noise=0.002,adc_bits=16" || no "sim run"
check '[ "$(spf)" = "|the driver'"'"'s motion $MOTF" ]'
check 'agree "$(sqlite3 "$SP" "SELECT file_path FROM run WHERE run_id = (SELECT max(run_id) FROM run)")" hs.txt'
# reduce --all gives the same as the run's own reduction as it streamed by
spr >sp1.csv
$SL --db "$SP" reduce --all >/dev/null || no "reduce --all with spectra"
check '[ "$(spr)" = "$(cat sp1.csv)" ]'

# --- the table against its controller (issue 14, item 5): the sim rig's
# command leads the table by 34 ms at 1 / 0.8 of it. The reduction's lag is
# where the cross-correlation of command and table peaks; python finds it
# on the files' own counts (its own sums, the same parabola), and both are
# 34 ms within 1 ms; the achieved-to-commanded peak is 0.8 like against like
# (the table's motion: 1 s of the acceleration of (1 - cos 2 pi t)^2 / 4, so
# it starts and ends at zero and its velocity and displacement come back to
# zero, as a table's drive does; the peaks, sampled 0.4 of a sample apart,
# differ by up to (2 pi 2 Hz x 4 ms)^2 / 2 = 1.3e-3)
CT=$T/ctl.db
python3 -c "
import math
for i in range(101):
    u = 2 * math.pi * i / 100
    print(math.sin(u) ** 2 + math.cos(u) - math.cos(u) ** 2)" >cyc.txt
CSIM="sim:motion=cyc.txt,dt=0.01,mu_d=0.2,adc_bits=24,cmd_lag=0.034,cmd_gain=0.8"
ctl() { printf '[acquisition]\nrate = 100\n[channel table_h]\ninput = 0\nrole = table_h\nunit = g\nscale = 0.0001\n'
    printf '[channel cmd]\ninput = 1\nrole = command_h\nunit = %s\nscale = %s\n' "$1" "$2"
    [ -z "${3:-}" ] || printf '[channel fb]\ninput = 2\nrole = feedback_h\nunit = mm\nscale = 0.001\n'; }
ctl g 0.0001 fb >ca.ini; ctl mm 0.001 fb >cd.ini; ctl mm 0.001 >cn.ini
for m in ca cd cn; do
    $SL --db "$CT" record --quiet --channels $m.ini --hpga 0.5 --driver "$CSIM" || no "controller run $m"
done
$SL --db "$CT" record --quiet --channels map.ini --hpga 0.5 --driver "$CSIM" || no "no controller"
$SL --db "$CT" runs --csv >ctl.csv || no "runs --csv"
check 'python3 - ctl.csv $(sqlite3 "$CT" "SELECT file_path FROM run ORDER BY run_id") <<"PY"
import csv, subprocess, sys
rows = list(csv.DictReader(open(sys.argv[1])))
def chans(path, scales):
    out = subprocess.run(["sox", path, "-t", "dat", "-"], capture_output=True, text=True, check=True).stdout
    cols = [[float(v) for v in l.split()[1:]] for l in out.splitlines() if not l.startswith(";")]
    # 24-bit counts: sox gives count / 2^23; each channel to SI
    return [[round(c[k] * 2 ** 23) * scales[k] for c in cols] for k in range(len(scales))]
def lag_ms(x, y, rate=100.0):
    x = [v - sum(x[:100]) / 100 for v in x]; y = [v - sum(y[:100]) / 100 for v in y]
    n = len(x)
    cc = lambda l: sum(x[i] * y[i + l] for i in range(max(0, -l), min(n, n - l)))
    best = max(range(-50, 51), key=cc)
    a, b, c = cc(best - 1), cc(best), cc(best + 1)
    return 1000 * (best + 0.5 * (a - c) / (a - 2 * b + c)) / rate
g = 9.80665
acc = lambda d: [0.0] + [(d[i + 1] - 2 * d[i] + d[i - 1]) * 1e4 for i in range(1, len(d) - 1)] + [0.0]
ca = chans(sys.argv[2], [1e-4 * g, 1e-4 * g, 1e-6])
cd = chans(sys.argv[3], [1e-4 * g, 1e-6, 1e-6])
cn = chans(sys.argv[4], [1e-4 * g, 1e-6])
want = [lag_ms(ca[1], ca[0]), lag_ms(cd[1], cd[2]), lag_ms(acc(cn[1]), cn[0])]
for r, w in zip(rows[:3], want):
    got = float(r["command_lag_ms"])
    assert abs(got - w) < 0.05 and abs(got - 34) < 1.0, (got, w)
assert abs(float(rows[0]["command_peak_ratio"]) - 0.8) < 2e-3, rows[0]
assert abs(float(rows[1]["command_peak_ratio"]) - 0.8) < 2e-3, rows[1]
assert rows[2]["command_peak_ratio"] == "" and rows[3]["command_lag_ms"] == "" and rows[3]["command_peak_ratio"] == "", rows
print("test_reduce: command lag %.3f, %.3f, %.3f ms (python %.3f, %.3f, %.3f; the rig 34)" % tuple([float(r["command_lag_ms"]) for r in rows[:3]] + want))
PY'

finish test_reduce
