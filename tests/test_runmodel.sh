#!/usr/bin/env bash
# test_runmodel.sh — the model at each run's achieved input (lab/runmodel.h)
# against an answer shakelab did not make: sox reads the run's file to text,
# Python turns its counts into g by the channel map the store keeps and takes
# off the mean of the pre-event window the reduction reports, and `shakelab
# slide --vertical` solves those samples; the stored model must agree to
# 1e-6. Then the friction-test mu_d it used against the friction tests, the
# stale model after new tests, the run_compare view, a run without table_v.
# usage: test_runmodel.sh SHAKELAB   (env SHAKELAB_SOURCE)
SL=$(realpath "$1")
SRC=${SHAKELAB_SOURCE:?}
. "$(dirname "$0")/lib.sh"
DB=$T/m.db
q() { sqlite3 -batch -noheader "$DB" "$1"; }
within() { awk -v a="$1" -v b="$2" -v t="$3" 'BEGIN { exit !(a != "" && b != "" && (a - b <= t * (b < 0 ? -b : b)) && (b - a <= t * (b < 0 ? -b : b))) }'; }

# a 20 s motion: 1 s at rest, then three tones under a sine window (Python)
python3 - <<"P"
import math
with open("motion.txt", "w") as f:
    for i in range(2000):
        t = i * 0.01
        w = math.sin(math.pi * (t - 1) / 18) if 1 <= t <= 19 else 0.0
        a = w * (math.sin(2 * math.pi * 1.1 * t) + 0.6 * math.sin(2 * math.pi * 2.3 * t + 1) + 0.3 * math.sin(2 * math.pi * 4.1 * t))
        f.write("%.9f\n" % a)
P
cp "$SRC/fixtures/rig.ini" map.ini
for f in 30.2 29.8 30.1; do $SL --db "$DB" friction add pull --force $f --normal 100 >/dev/null || no "friction add"; done
$SL --db "$DB" friction add tilt --angle 16.5 >/dev/null || no "friction add tilt"
$SL --db "$DB" record --quiet --record-name tones --hpga 0.5 --k 1/3 --rep 1 --channels map.ini \
    --driver "sim:motion=motion.txt,dt=0.01,hpga=0.5,k=0.333333333,mu_s=0.3,mu_d=0.21,noise=0.002,seed=7,adc_bits=16" ||
    no "sim record"

# the oracle: writes h.txt and v.txt (g, offsets off) for run $1; prints
# nothing else. Counts: sox prints each 16-bit sample as count / 32768 to
# 14 digits, which rounds back to the count.
oracle() {
    python3 - "$DB" "$1" <<"P"
import os, sqlite3, subprocess, sys
db, run = sys.argv[1], int(sys.argv[2])
c = sqlite3.connect(db)
path = c.execute("SELECT file_path FROM run WHERE run_id = ?", (run,)).fetchone()[0]
path = os.path.join(os.path.dirname(db), path)
rate, pre = c.execute("SELECT rate_hz, pre_event_s FROM run JOIN reduction USING (run_id) WHERE run_id = ?", (run,)).fetchone()
bits = int(subprocess.run(["sox", "--i", "-b", path], capture_output=True, text=True).stdout)
dat = subprocess.run(["sox", path, "-t", "dat", "-"], capture_output=True, text=True).stdout
rows = [l.split() for l in dat.splitlines() if l.strip() and not l.startswith(";")]
npre = round(pre * rate)
for role, out in (("table_h", "h.txt"), ("table_v", "v.txt")):
    ch = c.execute("SELECT idx, unit, scale, offset FROM channel WHERE run_id = ? AND role = ?", (run, role)).fetchone()
    if ch is None:
        continue
    idx, unit, scale, off = ch
    assert unit == "g"
    x = [off + scale * round(float(r[1 + idx]) * 2 ** (bits - 1)) for r in rows]
    mu = sum(x[:npre]) / npre
    with open(out, "w") as f:
        for v in x:
            f.write("%.17g\n" % (v - mu))
P
}
model() { q "SELECT $1 FROM run_model WHERE run_id = $2 AND mu_source = '$3'"; }

# --- 1. run 1, both sources: the stored model is slide's on sox's samples
oracle 1 || no "the oracle"
check '[ -s h.txt ] && [ -s v.txt ] && [ "$(wc -l <h.txt)" = "$(q "SELECT frames FROM run WHERE run_id = 1")" ]'
check '[ "$(q "SELECT count(*) FROM run_model WHERE run_id = 1 AND vertical = '"'measured'"'")" = 2 ]'
for src in friction identified; do
    mus=$(model mu_s 1 $src) mud=$(model mu_d 1 $src)
    got=$($SL slide h.txt --dt 0.01 --vertical v.txt --mu-s "$mus" --mu-d "$mud" --csv --digits 17 | tail -1)
    echo "test_runmodel: run 1 at the $src mu_d $mud (mu_s $mus): stored $(model "peak_disp_m / 0.0254" 1 $src) in, slide on sox's samples $(echo "$got" | cut -d, -f1) in"
    check 'within "$(model "peak_disp_m / 0.0254" 1 $src)" "$(echo "$got" | cut -d, -f1)" 1e-6'
    check 'within "$(model "acc_at_peak_ms2 / 9.80665" 1 $src)" "$(echo "$got" | cut -d, -f2)" 1e-6'
    check 'within "$(model "residual_disp_m / 0.0254" 1 $src)" "$(echo "$got" | cut -d, -f3)" 1e-6'
    check 'within "$(model slide_time_s 1 $src)" "$(echo "$got" | cut -d, -f4)" 1e-6'
    check 'awk -v x="$(echo "$got" | cut -d, -f1)" "BEGIN { exit !(x > 0.5) }"'  # it slid
done
# the vertical matters: the same samples without it give another answer
flat=$($SL slide h.txt --dt 0.01 --mu-s "$(model mu_s 1 friction)" --mu-d "$(model mu_d 1 friction)" --csv --digits 17 | tail -1 | cut -d, -f1)
check '! within "$flat" "$(model "peak_disp_m / 0.0254" 1 friction)" 1e-3'
# the friction source: 0.7 x the mean of the method means (pull 0.300333,
# tilt tan 16.5 deg), breaking away at that mean; identified: the reduction's
want_mus=$(python3 -c "import math; print(((30.2 + 29.8 + 30.1) / 300 + math.tan(math.radians(16.5))) / 2)")
check 'within "$(model mu_s 1 friction)" "$want_mus" 1e-12'
check 'within "$(model mu_d 1 friction)" "$(python3 -c "print(0.7 * $want_mus)")" 1e-12'
check '[ "$(model mu_d 1 identified)" = "$(q "SELECT mu_d_identified FROM reduction WHERE run_id = 1")" ]'
check '[ "$(model mu_s 1 identified)" = "$(model mu_s 1 friction)" ]'
# the run_compare view: measured over model, in inches
check '[ "$(q "SELECT abs(ratio_friction - peak_disp_in / model_peak_disp_in_friction) < 1e-12 FROM run_compare WHERE run_id = 1")" = 1 ]'
check '[ "$(q "SELECT abs(model_peak_disp_in_friction * 0.0254 - (SELECT peak_disp_m FROM run_model WHERE run_id = 1 AND mu_source = '"'friction'"')) < 1e-15 FROM run_compare WHERE run_id = 1")" = 1 ]'

# --- 1b. the run file describes itself to Python's soundfile (Debian's
# python3-soundfile, on libsndfile, not shakelab): its comment gives each
# channel's unit and conversion, the same as the store's channel table, and
# with them soundfile's integer samples give the reduction's HPGA
SFPY=python3
$SFPY -c "import soundfile" 2>/dev/null || SFPY=/usr/bin/python3
check '$SFPY - "$DB" <<PY
import os, re, sqlite3, sys
import soundfile
c = sqlite3.connect(sys.argv[1])
path = os.path.join(os.path.dirname(sys.argv[1]), c.execute("SELECT file_path FROM run WHERE run_id = 1").fetchone()[0])
f = soundfile.SoundFile(path)
conv = {m[1]: (m[2], m[3], float(m[4]), float(m[5])) for m in re.findall(r" (\d+) (\S+) \((\S+)\): (\S+) = ([-0-9.e+]+) \+ ([-0-9.e+]+) x;", f.comment)}
assert f.comment.startswith("shakelab run file, 4 channels") and len(conv) == 4, f.comment
for name, role, unit, scale, offset in c.execute("SELECT name, role, unit, scale, offset FROM channel WHERE run_id = 1"):
    assert conv[name][:2] == (role, unit) and abs(conv[name][2] - offset) < 1e-12 and abs(conv[name][3] - scale) <= 1e-12 * scale, (name, conv[name])
x = f.read(dtype="int16")[:, 0]
g = [conv["table_h"][2] + conv["table_h"][3] * v for v in x]
rate, pre, hpga = c.execute("SELECT rate_hz, pre_event_s, hpga_ms2 FROM run JOIN reduction USING (run_id) WHERE run_id = 1").fetchone()
mu = sum(g[: round(pre * rate)]) / round(pre * rate)
peak = max(abs(v - mu) for v in g)
assert abs(peak * 9.80665 - hpga) <= 1e-9 * hpga, (peak * 9.80665, hpga)
PY'

# --- 2. runs --csv: the interface's columns, the stored values to print precision
$SL --db "$DB" runs --csv >runs.csv 2>runs.err || no "runs --csv"
col() { python3 -c "import csv,sys; r=list(csv.DictReader(open('runs.csv'))); print(r[$1 - 1]['$2'])"; }
check 'within "$(col 1 model_peak_disp_in_friction)" "$(model "peak_disp_m / 0.0254" 1 friction)" 1e-6'
check 'within "$(col 1 model_peak_disp_in_identified)" "$(model "peak_disp_m / 0.0254" 1 identified)" 1e-6'
check 'within "$(col 1 model_acc_at_peak_g_friction)" "$(model "acc_at_peak_ms2 / 9.80665" 1 friction)" 1e-5'
check '[ "$(col 1 model_vertical)" = measured ] && [ "$(col 1 model_stale)" = 0 ] && [ ! -s runs.err ]'
# measured against the model at identified mu_d: the sim's own solver at mu_d
# 0.21 on the noise-free table, against the measured (0.002 g) input at the
# identified mu_d: within 2 %
echo "test_runmodel: run 1 measured $(col 1 peak_disp_in) in, model at identified mu_d $(col 1 model_peak_disp_in_identified) in, at friction mu_d $(col 1 model_peak_disp_in_friction) in"
check 'within "$(col 1 peak_disp_in)" "$(col 1 model_peak_disp_in_identified)" 0.02'

# --- 3. new friction tests: the model at the old mu_d is stale until reduce
$SL --db "$DB" friction add pull --force 25 --normal 100 >/dev/null || no "friction add"
$SL --db "$DB" runs --csv >runs.csv 2>runs.err || no "runs --csv"
check '[ "$(col 1 model_stale)" = 1 ] && [ -z "$(col 1 model_peak_disp_in_friction)" ] && [ -n "$(col 1 model_peak_disp_in_identified)" ]'
check 'grep -q "run.s model at the friction-test mu_d was solved at another mu_d.*shakelab reduce" runs.err'
check '$SL --db "$DB" runs show 1 | grep -q "stale, the friction tests changed since"'
$SL --db "$DB" reduce --all >/dev/null || no "reduce --all"
$SL --db "$DB" runs --csv >runs.csv 2>runs.err || no "runs --csv"
check '[ "$(col 1 model_stale)" = 0 ] && [ -n "$(col 1 model_peak_disp_in_friction)" ] && [ ! -s runs.err ]'
want_mus=$(python3 -c "import math; print(((30.2 + 29.8 + 30.1 + 25) / 400 + math.tan(math.radians(16.5))) / 2)")
check 'within "$(model mu_d 1 friction)" "$(python3 -c "print(0.7 * $want_mus)")" 1e-12'

# --- 4. a rig without table_v: the vertical is none, the model is slide's at k 0
python3 - <<"P"
src = open("map.ini").read().split("[channel table_v]")
rest = src[1].split("[channel block_h]")
open("map2.ini", "w").write(src[0] + "[channel block_h]" + rest[1].replace("input = 2", "input = 1").replace("input = 3", "input = 2"))
P
$SL --db "$DB" record --quiet --record-name tones --hpga 0.5 --k 0 --rep 1 --channels map2.ini \
    --driver "sim:motion=motion.txt,dt=0.01,hpga=0.5,k=0,mu_s=0.3,mu_d=0.21,noise=0.002,seed=8,adc_bits=16" ||
    no "sim record without table_v"
rm -f h.txt v.txt
oracle 2 || no "the oracle"
check '[ -s h.txt ] && [ ! -e v.txt ]'
check '[ "$(q "SELECT group_concat(vertical) FROM run_model WHERE run_id = 2")" = "none,none" ]'
check '[ -z "$(q "SELECT offset_v_ms2 FROM run_model WHERE run_id = 2 LIMIT 1")" ]'
got=$($SL slide h.txt --dt 0.01 --mu-s "$(model mu_s 2 friction)" --mu-d "$(model mu_d 2 friction)" --csv --digits 17 | tail -1)
check 'within "$(model "peak_disp_m / 0.0254" 2 friction)" "$(echo "$got" | cut -d, -f1)" 1e-6'

# --- 5. compare --per-run: the view's numbers run by run, and per cell the
# mean and sample sd of the ratios (Python's statistics)
$SL --db "$DB" record --quiet --record-name tones --hpga 0.5 --k 1/3 --rep 2 --channels map.ini \
    --driver "sim:motion=motion.txt,dt=0.01,hpga=0.5,k=0.333333333,mu_s=0.3,mu_d=0.21,noise=0,seed=9,adc_bits=16" 2>/dev/null ||
    no "sim record without noise"
$SL --db "$DB" compare --per-run --csv >pr.csv 2>pr.err || no "compare --per-run --csv"
check 'python3 - "$DB" <<PY
import csv, sqlite3, statistics, sys
rows = list(csv.DictReader(open("pr.csv")))
c = sqlite3.connect(sys.argv[1])
view = {r[0]: r[1:] for r in c.execute("SELECT run_id, peak_disp_in, model_peak_disp_in_friction, model_peak_disp_in_identified, ratio_friction, ratio_identified, target_hpga_g, target_k FROM run_compare WHERE hard_reason IS NULL AND flag_reason IS NULL")}
runs = [r for r in rows if r["level"] == "run"]
assert sorted(int(r["run_id"]) for r in runs) == sorted(view) and len(runs) == 3, (runs, view)
for r in runs:
    v = view[int(r["run_id"])]
    for got, want in zip((r["peak_disp_in"], r["model_peak_disp_in_friction"], r["model_peak_disp_in_identified"], r["ratio_friction"], r["ratio_identified"]), v):
        assert abs(float(got) - want) <= 1e-6 * (1 + abs(want)), (r, v)
cells = [r for r in rows if r["level"] == "cell"]
assert len(cells) == 2, cells
for cl in cells:
    mine = [r for r in runs if float(r["target_hpga_g"]) == float(cl["target_hpga_g"]) and abs(float(r["target_k"]) - float(cl["target_k"])) < 1e-9]
    assert int(cl["n_runs"]) == len(mine) > 0
    for src in ("friction", "identified"):
        x = [float(r["ratio_" + src]) for r in mine if r["ratio_" + src]]
        assert abs(float(cl["ratio_" + src]) - statistics.mean(x)) <= 1e-6, (cl, x)
        if len(x) > 1:
            assert abs(float(cl["sd_ratio_" + src]) - statistics.stdev(x)) <= 1e-6, (cl, x)
        else:
            assert cl["sd_ratio_" + src] == "", cl
PY'
check '[ ! -s pr.err ]'
# without the sim's noise, and with friction tests that give the sim's own
# mu_s 0.3 and mu_d 0.21, the model is the sim's solution: within the LVDT's
# count (1e-3 in of 9.6 in) and the identified mu_d's rounding (measured:
# 1e-5 and 2e-5)
D2=$T/exact.db
$SL --db "$D2" friction add pull --force 30 --normal 100 >/dev/null || no "friction add"
$SL --db "$D2" record --quiet --record-name tones --hpga 0.5 --k 1/3 --rep 1 --channels map.ini \
    --driver "sim:motion=motion.txt,dt=0.01,hpga=0.5,k=0.333333333,mu_s=0.3,mu_d=0.21,noise=0,seed=9,adc_bits=16" 2>/dev/null ||
    no "sim record without noise"
r2() { sqlite3 -batch -noheader "$D2" "SELECT $1 FROM run_compare WHERE run_id = 1"; }
echo "test_runmodel: no noise, friction at the sim's: measured / model $(r2 ratio_friction) (friction mu_d), $(r2 ratio_identified) (identified mu_d $(r2 mu_d_identified))"
check 'within "$(r2 ratio_friction)" 1 2e-4 && within "$(r2 ratio_identified)" 1 2e-4'
$SL --db "$DB" compare --per-run >pr.txt || no "compare --per-run"
check 'grep -q "^3 .*tones" pr.txt && grep -q "ratio_id (sd)" pr.txt'
expect 2 "no campaign, so no --campaign" $SL --db "$DB" compare --per-run --fits
expect 2 "no campaign, so no --campaign" $SL --db "$DB" compare --per-run --campaign x
$SL --db "$DB" friction add tilt --angle 17 >/dev/null || no "friction add"
$SL --db "$DB" compare --per-run --csv >pr.csv 2>pr.err || no "compare --per-run after new tests"
check 'grep -q "3 runs. model at the friction-test mu_d were solved at another mu_d .*left out" pr.err'
check '[ "$(grep -c "^run," pr.csv)" = 3 ] && [ -z "$(grep "^run,1," pr.csv | cut -d, -f12)" ] && [ -n "$(grep "^run,1," pr.csv | cut -d, -f13)" ]'

finish test_runmodel
