#!/usr/bin/env bash
# test_drive.sh — drive files (issue 15, items 4-6 and 8): a plan's runs
# made into the table's command signals and checked by tools that are not
# shakelab's — python reads the CSV and integrates it itself, sox reads the
# WAV, python's own RIFF reading finds its metadata — then checked against a
# table's limits, replayed through the sim rig and reduced back to the
# planned HPGA and k, and bad requests refused.
# usage: test_drive.sh SHAKELAB   (env SHAKELAB_SOURCE)
SL=$(realpath "$1")
SRC=${SHAKELAB_SOURCE:?}
. "$(dirname "$0")/lib.sh"
DB=$T/d.db
q() { sqlite3 -batch -noheader "$DB" "$1"; }
# three SIMQKE motions of 10 s (they end with a drift, as SIMQKE's do) and
# the half-sine alone
$SL --db "$DB" motion generate --name sq --count 3 --duration 10 --seed 5 >/dev/null ||
    no "generate"
$SL --db "$DB" motion import --name hs "$SRC/fixtures/halfsine-0.5g-0.5s.at2" >/dev/null ||
    no "import hs"
$SL --db "$DB" plan create --name p --records sq --hpga 0.3,0.5,0.7 --k 0,1/3 --reps 1 \
    >/dev/null || no "plan create"
cat >table.ini <<'INI'
[table]
stroke_m = 1.0
velocity_m_s = 2.0
acceleration_g = 2.0
payload_kg = 2000
rate_hz = 1024
INI
# planned run 11: sq/simqke-0001 at 0.5 g, k 1/3 (the records in turn)
R=$(q "SELECT plan_run_id FROM plan_run WHERE hpga_g = 0.5 AND k > 0.3 AND record LIKE '%0001'")
check '[ "$R" = 11 ]'

# --- one run's drive file at the record's rate, read by python and sox
$SL --db "$DB" drive --plan p --run "$R" --out drv >paths.txt || no "drive --run"
check '[ "$(cat paths.txt)" = "$T/drv/p-run0011.csv
$T/drv/p-run0011.wav" ]'
check 'python3 - drv/p-run0011.csv <<"PY"
import csv, sys
lines = open(sys.argv[1]).read().splitlines()
head = [l for l in lines if l.startswith("#")]
assert any("SIMQKE least-squares quadratic baseline, cosine taper" in l for l in head), head
rows = list(csv.DictReader(l for l in lines if not l.startswith("#")))
assert list(rows[0]) == ["time_s", "acc_h_g", "acc_v_g", "vel_h_m_s", "disp_h_m", "vel_v_m_s", "disp_v_m"]
col = lambda k: [float(r[k]) for r in rows]
t, ah, av, vh, dh = col("time_s"), col("acc_h_g"), col("acc_v_g"), col("vel_h_m_s"), col("disp_h_m")
assert len(t) == 1001 and abs(t[1] - 0.01) < 1e-12
# the peak is the HPGA, the vertical k times the horizontal
assert abs(max(map(abs, ah)) - 0.5) < 1e-8, max(map(abs, ah))
assert all(abs(v - h / 3) < 2e-9 for h, v in zip(ah, av))
# at rest at both ends: acceleration, velocity, displacement
assert ah[0] == 0 and ah[-1] == 0 and vh[0] == 0 and dh[0] == 0
assert abs(vh[-1]) < 1e-8 and abs(dh[-1]) < 1e-8, (vh[-1], dh[-1])
# python integrates the acceleration itself: trapezoid velocity, and the
# displacement of an acceleration linear between samples
g, h = 9.80665, 0.01
v = d = 0.0
wv = wd = 0.0
for i in range(1, len(ah)):
    a0, a1 = ah[i - 1] * g, ah[i] * g
    d += v * h + (2 * a0 + a1) * h * h / 6
    v += 0.5 * (a0 + a1) * h
    wv, wd = max(wv, abs(v - vh[i])), max(wd, abs(d - dh[i]))
assert wv < 1e-7 and wd < 1e-7, (wv, wd)
# the correction did something: the header gives the drift it removed
drift = [l for l in head if l.startswith("# before it")][0]
assert "end velocity" in drift and "after" in drift
PY'
# sox reads the WAV: the same samples as the CSV, in its six channels
sox drv/p-run0011.wav -t dat - 2>/dev/null | grep -v '^;' >wav.dat || no "sox reads the drive WAV"
check 'python3 - wav.dat drv/p-run0011.csv <<"PY"
import csv, sys
w = [list(map(float, l.split())) for l in open(sys.argv[1]) if l.strip()]
rows = list(csv.reader(l for l in open(sys.argv[2]) if not l.startswith("#")))[1:]
assert len(w) == len(rows) and all(len(x) == 7 for x in w), (len(w), len(rows))
for x, r in zip(w, rows):
    assert abs(x[0] - float(r[0])) < 1e-6
    for a, b in zip(x[1:], r[1:]):
        assert abs(a - float(b)) <= 1e-8 * max(1.0, abs(a)), (a, b)
PY'
# its metadata, as python finds it in the RIFF chunks
check 'python3 - drv/p-run0011.wav <<"PY"
import struct, sys
b = open(sys.argv[1], "rb").read()
at, chunks = 12, {}
while at + 8 <= len(b):
    cid, n = b[at:at + 4], struct.unpack("<I", b[at + 4:at + 8])[0]
    chunks[cid] = b[at + 8:at + 8 + n]
    at += 8 + n + (n & 1)
ini = chunks[b"slrn"].decode()
kv = dict(l.split(" = ", 1) for l in ini.splitlines() if " = " in l)
assert ini.startswith("[drive]") and kv["plan"] == "p" and kv["plan_run_id"] == "11", kv
assert float(kv["hpga_g"]) == 0.5 and abs(float(kv["k"]) - 1 / 3) < 1e-15 and kv["rep"] == "1"
assert float(kv["rate_hz"]) == 100 and kv["channel3"] == "disp_h_m"
fmt = struct.unpack("<HHI", chunks[b"fmt "][:8])
assert fmt[1] == 6 and fmt[2] == 100, fmt
PY'
# noted in the store; the run's next attempt names it
check '[ "$(q "SELECT wav_path, rate_hz, samples FROM plan_drive WHERE plan_run_id = 11")" = "$T/drv/p-run0011.wav|100.0|1001" ]'

# --- at the table's controller rate (libsoxr): 1024 S/s, the same motion
$SL --db "$DB" drive --plan p --run "$R" --table table.ini --out drv1024 >/dev/null ||
    no "drive --table"
check 'python3 - drv1024/p-run0011.csv drv/p-run0011.csv <<"PY"
import csv, sys
read = lambda p: list(csv.DictReader(l for l in open(p) if not l.startswith("#")))
hi, lo = read(sys.argv[1]), read(sys.argv[2])
assert len(hi) == 10241 and abs(float(hi[1]["time_s"]) - 1 / 1024) < 1e-12, len(hi)
# the record samples peak at the HPGA; between them the motion may go higher
peak = max(abs(float(r["acc_h_g"])) for r in hi)
assert 0.5 - 1e-3 < peak < 0.56, peak
assert abs(float(hi[-1]["vel_h_m_s"])) < 1e-8 and abs(float(hi[-1]["disp_h_m"])) < 1e-8
# (SIMQKE has energy up to its Nyquist frequency, which no resampling can
# carry over: the same table displacement, not the same samples)
dpk = lambda rs: max(abs(float(r["disp_h_m"])) for r in rs)
assert abs(dpk(hi) / dpk(lo) - 1) < 0.01, (dpk(hi), dpk(lo))
PY'

# a smooth record (the half-sine): every 0.25 s both rates have a sample,
# and they agree to 0.2 % of the peak
$SL --db "$DB" plan create --name h --records hs --hpga 0.5 --k 1/2 --reps 1 >/dev/null ||
    no "plan h"
$SL --db "$DB" drive --plan h --out hs100 >/dev/null || no "drive h"
$SL --db "$DB" drive --plan h --table table.ini --out hs1024 >/dev/null || no "drive h 1024"
check 'python3 - hs1024/h-run0019.csv hs100/h-run0019.csv <<"PY"
import csv, sys
read = lambda p: list(csv.DictReader(l for l in open(p) if not l.startswith("#")))
hi, lo = read(sys.argv[1]), read(sys.argv[2])
m = (len(lo) - 1) // 25
worst = max(abs(float(hi[256 * j]["acc_h_g"]) - float(lo[25 * j]["acc_h_g"])) for j in range(m + 1))
assert m >= 4 and worst < 1e-3, (m, worst)
assert abs(max(abs(float(r["acc_h_g"])) for r in hi) - 0.5) < 2e-3
PY'

# --- the table's limits: a stroke too short refuses the run by name
sed 's/stroke_m = 1.0/stroke_m = 0.01/' table.ini >short.ini
expect 1 "planned run 11 (sq/simqke-0001, 0.5 g, k 1/3): displacement" \
    $SL --db "$DB" drive --plan p --run "$R" --table short.ini --out drvshort
check 'grep -q "exceeds the stroke +-0.01 m" err.txt && [ ! -e drvshort ]'
# a whole plan: every refusal named, nothing written
expect 1 "no file written" $SL --db "$DB" drive --plan p --table short.ini --out drvall
check '[ "$(grep -c "^planned run [0-9]* (" err.txt)" = 18 ] && [ ! -e drvall ]'
# plan check: the same verdicts without writing
$SL --db "$DB" plan check p --table table.ini >pc.txt || no "plan check within limits"
check 'grep -q "^plan p: 18 of 18 planned runs within the limits of table.ini" pc.txt'
$SL --db "$DB" plan check p --table short.ini >pcs.txt
check '[ $? -eq 1 ] && grep -q "^plan p: 0 of 18" pcs.txt && [ "$(grep -c "^planned run" pcs.txt)" = 18 ]'
sed 's/velocity_m_s = 2.0/velocity_m_s = 0.05/' table.ini >slow.ini
$SL --db "$DB" plan check p --table slow.ini >pcv.txt
check 'grep -q "velocity [0-9.]* m/s exceeds the table.s 0.05 m/s" pcv.txt'
$SL --db "$DB" plan check p --table table.ini --mass-kg 2500 >pcm.txt
check 'grep -q "the specimen.s 2500 kg exceeds the payload 2000 kg" pcm.txt'
# bad table files name the file and line
printf '[table]\nstroke_m = 0.15\nstroke_m = 0.2\n' >twice.ini
expect 2 "twice.ini:3: [table] stroke_m is given twice (first on line 2)" \
    $SL --db "$DB" plan check p --table twice.ini
printf '[table]\nstroke_m = -1\n' >neg.ini
expect 2 "neg.ini:2: [table] stroke_m = '-1' is not a number above 0" \
    $SL --db "$DB" plan check p --table neg.ini
printf '[table]\nstroke_m = 1\n' >part.ini
expect 2 "part.ini: [table] velocity_m_s is missing" $SL --db "$DB" plan check p --table part.ini
printf '[table]\nstroke = 1\n' >key.ini
expect 2 "key.ini:2: unknown key 'stroke' in [table]" $SL --db "$DB" plan check p --table key.ini

# --- bad requests (item 8)
expect 2 "plan p has no planned run 99 (its planned runs are 1-18" \
    $SL --db "$DB" drive --plan p --run 99 --out drv
expect 2 "no plan 'nope'" $SL --db "$DB" drive --plan nope --out drv
expect 2 "--plan P and --out DIR are required" $SL --db "$DB" drive --plan p
expect 2 "--mass-kg is checked against a table's payload" \
    $SL --db "$DB" drive --plan p --out drv --mass-kg 10

# --- the sim rig plays the drive file; reduced, it gives back the plan's
# HPGA and k (item 6), the drive file the spectrum check's input
MAP=$SRC/fixtures/rig.ini
play() { # WAV SEED NOISE PLANRUN
    $SL --db "$DB" record --out runs --channels "$MAP" --plan-run "$4" \
        --driver "sim:drive=$1,mu_s=0.3,mu_d=0.21,noise=$3,seed=$2" >/dev/null 2>rec.err ||
        { no "record sim:drive=$1"; cat rec.err >&2; }
}
col() { # the runs --csv column NAME of the last run
    $SL --db "$DB" runs --csv | python3 -c "import csv,sys; print(list(csv.DictReader(sys.stdin))[-1]['$1'])"
}
# noise-free, at the drive's own rate: exact
play "$T/drv/p-run0011.wav" 1 0 11
check 'python3 -c "import sys; h, k = float(sys.argv[1]), float(sys.argv[2]); assert abs(h / 0.5 - 1) < 1e-9 and abs(k * 3 - 1) < 3e-6, (h, k)" "$(col hpga_g)" "$(col k)"'
check '[ "$(col spectrum_ratio_min)" = 1 ] || python3 -c "import sys; assert abs(float(sys.argv[1]) - 1) < 1e-6" "$(col spectrum_ratio_min)"'
check '$SL --db "$DB" runs show "$(col run_id)" | grep -q "the driver.s drive file $T/drv/p-run0011.wav"'
# the 1024 S/s file played at 100 S/s: the resampled motion keeps its peak
# to 1 % (what SIMQKE puts near 50 Hz no resampling keeps)
play "$T/drv1024/p-run0011.wav" 1 0 11
check 'python3 -c "import sys; h, k = float(sys.argv[1]), float(sys.argv[2]); assert abs(h / 0.5 - 1) < 0.01 and abs(k * 3 - 1) < 3e-6, (h, k)" "$(col hpga_g)" "$(col k)"'
# at 0.002 g of noise, eight seeds a run at 0.3, 0.5 and 0.7 g: k within
# 0.5 % every time; the HPGA (the peak sample, which carries the noise of
# one sample: 0.002 g, 0.67 % of 0.3 g) within 0.5 % on the mean of the
# eight, and each within four sigma of the noise; no flag raised
for hp in 0.3 0.5 0.7; do
    RUN=$(q "SELECT plan_run_id FROM plan_run WHERE hpga_g = $hp AND k > 0.3 AND record LIKE '%0002'")
    $SL --db "$DB" drive --plan p --run "$RUN" --out drv >/dev/null || no "drive $RUN"
    for seed in 1 2 3 4 5 6 7 8; do
        play "$T/drv/p-run$(printf %04d "$RUN").wav" "$seed" 0.002 "$RUN"
    done
    check 'python3 - $hp <<PY
import csv, subprocess, sys
hp = float(sys.argv[1])
rows = list(csv.DictReader(subprocess.run(["$SL", "--db", "$DB", "runs", "--csv"], capture_output=True, text=True).stdout.splitlines()))[-8:]
h = [float(r["hpga_g"]) for r in rows]
assert abs(sum(h) / 8 / hp - 1) <= 0.005, h
assert all(abs(x - hp) <= 4 * 0.002 for x in h), h
assert all(abs(float(r["k"]) * 3 - 1) <= 0.005 for r in rows), [r["k"] for r in rows]
assert all(r["flags"] == "" for r in rows), [r["flags"] for r in rows]
PY'
done
# a run recorded for a planned run compares with the drive file written
# for it, whichever driver played it
$SL --db "$DB" plan next p >next.txt
check 'grep -q "^drive file: " next.txt || grep -q "^drive file: none yet" next.txt'
# a drive file the sim cannot play: a channel file, or k and motion given too
expect 1 "not a drive file" $SL --db "$DB" record --out runs --channels "$MAP" \
    --driver "sim:drive=$SRC/fixtures/halfsine-run.wav,mu_s=0.3,mu_d=0.21"
expect 1 "it takes no motion, hpga, k, unit or dt" $SL --db "$DB" record --out runs \
    --channels "$MAP" --driver "sim:drive=$T/drv/p-run0011.wav,k=0.5,mu_s=0.3,mu_d=0.21"
# drive play: the sim rig has no analogue output (the comedi VM test plays
# on comedi_test's); what it needs is said
expect 1 "the sim driver has no analogue output: a drive file plays on a board's (comedi:DEVICE)" \
    $SL drive play --driver "sim:motion=x,hpga=0.5,mu_d=0.2" --file "$T/drv/p-run0011.wav" \
    --volts-per-g 1
expect 2 "give --volts-per-g V or --volts-per-m V (one of them)" \
    $SL drive play --driver comedi:/dev/null --file "$T/drv/p-run0011.wav"
expect 2 "--ao: '0,0' is not H or H,V (two different channels)" \
    $SL drive play --driver comedi:/dev/null --file "$T/drv/p-run0011.wav" --volts-per-m 5 --ao 0,0
expect 2 "--driver comedi:DEVICE and --file DRIVE.wav are required" $SL drive play --volts-per-g 1
expect 1 "the sim driver has no analogue output" $SL --db "$DB" record --out runs \
    --channels "$MAP" --driver "sim:drive=$T/drv/p-run0011.wav,mu_s=0.3,mu_d=0.21" \
    --play "$T/drv/p-run0011.wav" --volts-per-g 1
expect 2 "--ao, --volts-per-g and --volts-per-m go with --play" $SL --db "$DB" record \
    --out runs --channels "$MAP" --driver "sim:drive=$T/drv/p-run0011.wav,mu_s=0.3,mu_d=0.21" \
    --volts-per-g 1
finish test_drive
