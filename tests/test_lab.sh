#!/usr/bin/env bash
# test_lab.sh — what the lab's commands print at their edges, against
# oracles outside shakelab: a closed form in python3, the input record
# itself, python's csv module.
# usage: test_lab.sh SHAKELAB
SL=$(realpath "$1")
. "$(dirname "$0")/lib.sh"

# --- slide: a half-sine pulse A sin(pi t / t0), t0 = 0.5 s, A = 0.5 g, on a
# level floor at mu = 0.2 (mu_s = mu_d): the block breaks away at
# A sin = mu g, slides one way and stops. Closed form (tests/oracles.h,
# written again here): its peak, and the residual equal to minus the peak
# (the block slides against the floor's push, never back).
python3 - <<'PY'
import math
A, t0, dt = 0.5, 0.5, 0.001
with open('hs.txt', 'w') as f:
    for i in range(1001):
        t = i * dt
        f.write('%.17g\n' % (A * math.sin(math.pi * t / t0) if t <= t0 else 0.0))
g, mu = 9.80665, 0.2
Am, w, fr = A * g, math.pi / t0, mu * g
t1 = math.asin(fr / Am) / w
v = lambda t: -(Am / w * (math.cos(w * t1) - math.cos(w * t)) - fr * (t - t1))
x = lambda t: -(Am / w * math.cos(w * t1) * (t - t1) - Am / w**2 * (math.sin(w * t) - math.sin(w * t1))
                - 0.5 * fr * (t - t1)**2)
if v(t0) < 0:
    ts = -v(t0) / fr
    peak = abs(x(t0) + v(t0) * ts + 0.5 * fr * ts * ts)
else:
    lo, hi = t0 - t1, t0
    for _ in range(200):
        m = 0.5 * (lo + hi)
        lo, hi = (m, hi) if v(m) < 0 else (lo, m)
    peak = abs(x(lo))
open('hs.peak', 'w').write('%.9f\n' % (peak / 0.0254))
PY
$SL slide hs.txt --dt 0.001 --mu-d 0.2 --csv >hs.csv || no "slide the half-sine"
# the solver is exact for the sampled (piecewise-linear) pulse; sampling a
# sine at dt = 1 ms moves the peak by O((w dt)^2) ~ 1e-5 of it: 1e-4 holds
# with a margin and fails at any error a user would see
check 'python3 -c "
import csv
r = next(csv.DictReader(open(\"hs.csv\")))
want = float(open(\"hs.peak\").read())
pk, res, acc = float(r[\"peak_disp_in\"]), float(r[\"residual_disp_in\"]), float(r[\"acc_at_peak_g\"])
assert abs(pk - want) <= 1e-4 * want, (pk, want)
assert res == -pk, (res, pk)   # one way: the residual is the peak, printed the same
assert acc == 0.2, acc         # stopped on a level floor: mu g
"'
# scaled to --hpga 0.4 g: the record's peak as printed, and the history's
# floor column (g, as every output) is the record scaled by 0.4 / 0.5, at t = i dt
$SL slide hs.txt --dt 0.001 --mu-d 0.2 --hpga 0.4 --history hist.csv >hs.txt.out ||
    no "slide --history"
check 'grep -q "(1001 samples, dt 0.001 s, peak 0.4000 g)" hs.txt.out'
check 'python3 -c "
import csv
rec = [float(l) for l in open(\"hs.txt\")]
rows = list(csv.DictReader(open(\"hist.csv\")))
assert len(rows) == len(rec)
for i, (r, a) in enumerate(zip(rows, rec)):
    assert r[\"time_s\"] == \"%.6f\" % (i * 0.001), (i, r[\"time_s\"])
    want = a * 0.4 / 0.5                    # g, printed to 9 significant digits
    assert abs(float(r[\"floor_acc_g\"]) - want) <= 1e-8 * abs(want) + 1e-12, (i, r, want)
"'
# the negative peak counts as much as the positive: the pulse turned over
# is scaled the same, and slides the same the other way
sed 's/^\([0-9]\)/-\1/' hs.txt >neg.txt
$SL slide neg.txt --dt 0.001 --mu-d 0.2 --hpga 0.4 --csv >neg.csv || no "slide the pulse turned over"
$SL slide hs.txt --dt 0.001 --mu-d 0.2 --hpga 0.4 --csv >pos.csv || no "slide"
check '[ "$(tail -1 neg.csv | cut -d, -f1)" = "$(tail -1 pos.csv | cut -d, -f1)" ]'
check '[ "$(tail -1 neg.csv | cut -d, -f3)" = "$(tail -1 pos.csv | cut -d, -f3 | tr -d -)" ]'

# --- the breakaway rule as written, stuck while |a| <= mu_s g: scaled to
# HPGA = mu_s g nothing slides, a millionth above it does (the fixture, and
# the report's records when ../shared is there)
for rd in hs.txt:0.001 ${SHAKELAB_SHARED:+$SHAKELAB_SHARED/records/Cape_Mendocino_1992__PET-000.txt:0.02}; do
    r=${rd%:*} dt=${rd##*:}
    [ -r "$r" ] || continue
    check '[ "$($SL slide "$r" --dt $dt --mu-s 0.3 --mu-d 0.21 --hpga 0.3 --csv | tail -1 | cut -d, -f1)" = 0.000000 ]'
    check '[ "$($SL slide "$r" --dt $dt --mu-s 0.3 --mu-d 0.21 --hpga 0.300001 --csv | tail -1 | cut -d, -f4)" != 0.0000 ]'
done

# --- motion export: a motion's name becomes part of a file name, and a '/'
# in it must not make (or write into) a folder
mkdir rec
printf '# shakelab record\n# name: up/../down\n# source: hand\n0,0.1\n0.01,-0.2\n0.02,0.05\n' >rec/one.txt
$SL --db m.db motion import --name hand rec/one.txt >/dev/null || no "import a record named up/../down"
$SL --db m.db motion export hand ex >/dev/null || no "export it"
check '[ "$(ls ex)" = "000_up_.._down.txt" ]'
check '[ ! -e up ] && [ ! -e ex/000_up ]'
check 'grep -qx "# name: up/../down" ex/000_up_.._down.txt'

# --- the tables compare and the report print, on a store worked by hand:
# runs at k = 1/3 with peaks that give a fit that is not a clean step
# (beyond 0.1 in: 1 of 2 at 0.3 g, 1 of 2 at 0.5 g, 2 of 2 at 0.7 g)
DB=$T/c.db
q() { sqlite3 -batch -noheader "$DB" "$1"; }
$SL --db "$DB" reduce --all >/dev/null # a writing command makes the store
q "INSERT INTO run (run_id, label, target_hpga_g, target_k, driver_uri, rate_hz, started_at, status)
   VALUES (1, 'one' || char(10) || 'two', 0.3, 1.0 / 3, 'x', 100, 't', 'complete'),
          (2, 'say \"hi\"', 0.3, 1.0 / 3, 'x', 100, 't', 'complete'),
          (3, 'cr' || char(13) || 'lf', 0.5, 1.0 / 3, 'x', 100, 't', 'complete'),
          (4, NULL, 0.5, 1.0 / 3, 'x', 100, 't', 'complete'),
          (5, NULL, 0.7, 1.0 / 3, 'x', 100, 't', 'complete'),
          (6, NULL, 0.7, 1.0 / 3, 'x', 100, 't', 'complete');
   INSERT INTO reduction (run_id, processing_version, processing, hpga_ms2, k, peak_disp_m,
          acc_at_peak_ms2, flags)
   SELECT run_id, 1, '{}', target_hpga_g * 9.80665, target_k,
          CASE run_id WHEN 1 THEN 0.0 WHEN 2 THEN 0.2 WHEN 3 THEN 0.05 WHEN 4 THEN 0.6
                      WHEN 5 THEN 0.15 ELSE 2.4 END * 0.0254, 0.2 * 9.80665, '' FROM run;"
# labels with only a newline, only quotes, only a carriage return: each field
# quoted so that python's csv module reads every label back as stored
$SL --db "$DB" runs --csv >runs.csv || no "runs --csv"
check 'python3 -c "
import csv
rows = list(csv.DictReader(open(\"runs.csv\", newline=\"\")))
assert [r[\"label\"] for r in rows] == [\"one\ntwo\", \"say \\\"hi\\\"\", \"cr\rlf\", \"\", \"\", \"\"], rows
assert [r[\"peak_disp_in\"] for r in rows] == [\"0.000000\", \"0.200000\", \"0.050000\", \"0.600000\", \"0.150000\", \"2.400000\"]
assert [r[\"acc_at_peak_g\"] for r in rows] == [\"0.200000\"] * 6, rows   # as stored
assert [r[\"residual_disp_in\"] for r in rows] == [\"\"] * 6, rows          # none stored
assert [r[\"hpga_g\"] for r in rows] == [\"0.300000\"] * 2 + [\"0.500000\"] * 2 + [\"0.700000\"] * 2
"'
$SL --db "$DB" motion generate --name m --count 4 --duration 4 --seed 5 >/dev/null || no "generate"
$SL --db "$DB" predict --motions m --mu-d 0.2 --hpga 0.3,0.5,0.7 --k 1/3 --name third >pred.txt ||
    no "predict at k = 1/3"
# k = 1/3 is named as the report names it, in the model's tables and compare's
check 'grep -q "^1/3 " pred.txt && ! grep -q "0\.3333" pred.txt'
$SL --db "$DB" compare --campaign third >cmp.txt || no "compare"
$SL --db "$DB" compare --campaign third --csv >cmp.csv || no "compare --csv"
check 'grep -qx "k = 1/3" cmp.txt'
# the text table says what the CSV says: per HPGA, the runs, those not
# counted, the means (peak, then acceleration at the peak), and in a second
# table exp/model P for each threshold in the CSV's order
check 'python3 -c "
import csv, re
rows = list(csv.DictReader(open(\"cmp.csv\")))
means, ps = {}, {}
for line in open(\"cmp.txt\"):
    f = line.split()
    if f and re.fullmatch(r\"0\.[357]\", f[0]):
        (ps if f[0] in means else means)[f[0]] = f
assert sorted(means) == sorted(ps) == [\"0.3\", \"0.5\", \"0.7\"], (means, ps)
for h, f in means.items():
    cell = [r for r in rows if r[\"hpga_g\"] == h]
    c = cell[0]
    assert f[1] == c[\"n_runs\"] and f[2] == c[\"n_excluded\"], (f, c)
    for j, col in ((3, \"exp_mean_peak_disp_in\"), (4, \"model_mean_peak_disp_in\")):
        assert abs(float(f[j]) - float(c[col])) <= 5e-5, (f, c)   # 4 decimals
    lo, hi = f[5].split(\"-\")   # the band of the model, to 2 decimals
    assert abs(float(lo) - float(c[\"model_p05_peak_disp_in\"])) <= 5e-3 and abs(float(hi) - float(c[\"model_p95_peak_disp_in\"])) <= 5e-3, (f, c)
    for j, col in ((6, \"exp_mean_acc_at_peak_g\"), (7, \"model_mean_acc_at_peak_g\")):
        assert abs(float(f[j]) - float(c[col])) <= 5e-4, (f, c)   # 3 decimals
    pairs = ps[h][1:]
    assert len(pairs) == len(cell), (pairs, len(cell))
    for p, r in zip(pairs, cell):   # printed to 2 decimals
        e, m = p.split(\"/\")
        assert abs(float(e) - float(r[\"exp_p\"])) <= 5e-3, (h, p, r)
        assert abs(float(m) - float(r[\"model_p\"])) <= 5e-3, (h, p, r)
"'
# a fit's 90 % band holds its estimate: theta_lo <= theta <= theta_hi, and
# so for beta (the bootstrap's 5 % and 95 % quantiles, the fit in between)
$SL --db "$DB" compare --campaign third --fits --boot 200 --thresholds 0.1 --csv >fits.csv ||
    no "compare --fits"
check 'python3 -c "
import csv
rows = [r for r in csv.DictReader(open(\"fits.csv\")) if r[\"source\"] == \"experiment\"]
assert len(rows) == 1 and rows[0][\"status\"] == \"ok\", rows
r = {k: float(v) for k, v in rows[0].items() if k not in (\"source\", \"status\", \"p_shared\")}
assert r[\"theta_lo_g\"] <= r[\"theta_g\"] <= r[\"theta_hi_g\"], r
assert r[\"beta_lo\"] <= r[\"beta\"] <= r[\"beta_hi\"], r
assert r[\"theta_lo_g\"] < r[\"theta_hi_g\"], r
"'

# --- Newmark's one-way rigid block against USGS SLAMMER's own published
# result (its unit test: Cape Mendocino PET-000, ky 0.1 g, 35.40371 cm),
# by pySLAMMER's acceptance rule: within 2 % or 1 cm. SLAMMER integrates
# with the record-step trapezoid, this solver exactly: they differ by 1.2 %
PET=${SHAKELAB_SHARED:-/nonexistent}/records/Cape_Mendocino_1992__PET-000.txt
if [ -r "$PET" ]; then
    cm=$($SL slide "$PET" --dt 0.02 --one-way --ky 0.1 --csv | tail -1 | awk -F, '{ print $1 * 2.54 }')
    echo "test_lab: SLAMMER PET-000 ky 0.1 g: $cm cm (SLAMMER 35.40371 cm)"
    check 'awk -v c="$cm" "BEGIN { d = c - 35.40371; d = d < 0 ? -d : d; exit !(d <= 1 || d <= 0.02 * 35.40371) }"'
else
    echo "test_lab: no ../shared records, SLAMMER's PET-000 case skipped"
fi
# ... and the 90 rigid-block cases of SLAMMER 1.1 that pySLAMMER's
# verification data collects (fixtures/slammer, with their source): each
# record scaled to its PGA, downslope (normal) and upslope (inverse), by
# pySLAMMER's rule: within 2 % or 1 cm, or 0.05 cm below 0.5 cm. Its rule
# asks 95 % of the cases; this exact solver passes every one
mkdir slammer && tar -xJf "$SHAKELAB_SOURCE/fixtures/slammer/motions.tar.xz" -C slammer ||
    no "unpack the SLAMMER motions"
check 'SL="$SL" python3 - "$SHAKELAB_SOURCE/fixtures/slammer/rigid.csv" <<"PY"
import csv, os, subprocess, sys
cases = list(csv.DictReader(open(sys.argv[1])))
assert len(cases) == 90, len(cases)
n = good = 0
worst = 0.0
for c in cases:
    for inverse, key in ((False, "normal_displacement_cm"), (True, "inverse_displacement_cm")):
        cmd = [os.environ["SL"], "slide", "slammer/" + c["ground_motion_file"], "--one-way",
               "--ky", c["ky_g"], "--hpga", c["target_pga_g"], "--csv"] + (["--inverse"] if inverse else [])
        out = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout
        row = next(csv.DictReader(out.splitlines()))
        cm, ref = float(row["peak_disp_in"]) * 2.54, float(c[key])
        d = abs(cm - ref)
        ok = d <= 0.05 if ref < 0.5 else (d <= 1.0 or d <= 0.02 * ref)
        if ref >= 0.5:
            worst = max(worst, d / ref)
        if not ok:
            print("SLAMMER case off:", c["ground_motion_file"], c["target_pga_g"], c["ky_g"],
                  "inverse" if inverse else "normal", cm, "cm, SLAMMER", ref, file=sys.stderr)
        n += 1
        good += ok
print("test_lab: SLAMMER rigid cases: %d/%d by pySLAMMER rule; above 0.5 cm the largest"
      " difference is %.2f %%" % (good, n, 100 * worst))
sys.exit(good != n)
PY'
expect 2 "--ky is the yield acceleration of --one-way" $SL slide hs.txt --dt 0.001 --ky 0.1
expect 2 "--ky sets mu_s and mu_d" $SL slide hs.txt --dt 0.001 --one-way --ky 0.1 --mu-d 0.2

# a sloped floor: the half-sine pushes the block up the slope, where it
# yields at (mu_s cos A + sin A) g, its acceleration at the peak as it stops;
# past the friction angle the block would slide at rest, refused
check '[ "$($SL slide hs.txt --dt 0.001 --mu-d 0.3 --slope-deg 10 --csv | tail -1 | cut -d, -f2)" = "$(awk "BEGIN { printf \"%.6f\", 0.3 * cos(10 * atan2(0, -1) / 180) + sin(10 * atan2(0, -1) / 180) }")" ]'
expect 2 "steeper than the friction angle" $SL slide hs.txt --dt 0.001 --mu-d 0.3 --slope-deg 20
# predict on the slope: the campaign keeps it, and its one motion's peak is
# slide's on the same record
SD=$T/slope.db
$SL --db "$SD" motion import --name one --dt 0.001 hs.txt >/dev/null || no "import hs"
$SL --db "$SD" predict --motions one --mu-d 0.3 --hpga 0.5 --k 0 --slope-deg 10 --csv >sl.csv ||
    no "predict --slope-deg"
check '[ "$(sqlite3 "$SD" "SELECT slope_deg FROM campaign")" = 10.0 ]'
check '[ "$(sed -n 2p sl.csv | cut -d, -f5)" = "$($SL slide hs.txt --dt 0.001 --mu-d 0.3 --hpga 0.5 --slope-deg 10 --csv | tail -1 | cut -d, -f1)" ]'
expect 2 "steeper than the friction angle" $SL --db "$SD" predict --motions one --mu-d 0.3 --slope-deg 20

# --- shakelab spectrum (issue 13, item 9): closed forms through the CLI. A
# step of 0.3 g from rest: PSA = 0.6 g undamped, 0.3 (1 + exp(-pi 0.05 /
# sqrt(1 - 0.05^2))) = 0.5562 g at 5 %, at every period, to 0.1 %; psv and
# sd are w sd and sd of the same peak; NEHRP's target at the report's site
# (D, Ss 3 g, S1 1 g: SDS 2 g, SD1 1 g) is 2 g on its plateau and 1 g at 1 s
awk 'BEGIN { for (i = 0; i < 600; i++) print 0.3 }' >step.txt
$SL spectrum step.txt --dt 0.01 --damping 0 --periods 0.1,0.5,1 --target nehrp97 --csv >sp0.csv ||
    no "spectrum of a step"
$SL spectrum step.txt --dt 0.01 --periods 0.05:2:7 --csv >sp5.csv || no "spectrum, damped"
check '[ "$(head -1 sp0.csv)" = "period_s,psa_g,psv_m_s,sd_m,target_psa_g" ]'
check 'python3 - sp0.csv sp5.csv <<"PY"
import csv, math, sys
for path, want in ((sys.argv[1], 0.6), (sys.argv[2], 0.3 * (1 + math.exp(-math.pi * 0.05 / math.sqrt(1 - 0.05 ** 2))))):
    rows = list(csv.DictReader(open(path)))
    assert len(rows) == (3 if path == sys.argv[1] else 7), rows
    for r in rows:
        T = float(r["period_s"]); w = 2 * math.pi / T
        assert abs(float(r["psa_g"]) / want - 1) <= 1e-3, (r, want)
        assert abs(float(r["psv_m_s"]) / (w * float(r["sd_m"])) - 1) <= 1e-5, r
        assert abs(float(r["psa_g"]) * 9.80665 / (w * w * float(r["sd_m"])) - 1) <= 1e-5, r
rows = list(csv.DictReader(open(sys.argv[1])))
assert [r["target_psa_g"] for r in rows] == ["2", "2", "1"], rows
t = [float(r["period_s"]) for r in csv.DictReader(open(sys.argv[2]))]
assert abs(t[0] - 0.05) < 1e-12 and abs(t[-1] - 2) < 1e-12 and abs(t[1] / t[0] - t[2] / t[1]) < 1e-5, t   # printed to 6 digits
PY'
# a set: every motion, and their mean and standard deviation, which python
# recomputes from the motions' rows
$SL --db "$DB" spectrum --set m --periods 0.2,1 --csv >spm.csv || no "spectrum --set"
$SL --db "$DB" spectrum --set m --mean --periods 0.2,1 --csv >spmean.csv || no "spectrum --mean"
check 'python3 - spm.csv spmean.csv <<"PY"
import csv, statistics, sys
rows = list(csv.DictReader(open(sys.argv[1])))
mean = list(csv.DictReader(open(sys.argv[2])))
assert len({r["motion"] for r in rows}) == 4 and len(mean) == 2, (rows, mean)
for m in mean:
    v = [float(r["psa_g"]) for r in rows if r["period_s"] == m["period_s"]]
    assert abs(float(m["psa_g"]) - statistics.mean(v)) <= 1e-5 * statistics.mean(v), (m, v)
    assert abs(float(m["psa_sd_g"]) - statistics.stdev(v)) <= 1e-5 * statistics.mean(v), (m, v)
PY'
name=$(head -2 spm.csv | tail -1 | cut -d, -f1)
check '[ "$($SL --db "$DB" spectrum "$name" --periods 0.2,1 --csv | tail -n +2)" = "$(grep "^$name," spm.csv | cut -d, -f2-)" ]'
expect 2 "--mean is the mean of a --set's motions" $SL --db "$DB" spectrum "$name" --mean
expect 2 "--periods: A:B:N" $SL spectrum step.txt --dt 0.01 --periods 1:0.5:3
expect 1 "no motion 'nope'" $SL --db "$DB" spectrum nope

finish test_lab
