#!/usr/bin/env bash
# test_mudist.sh — mu_d as a distribution (predict --mu-d-spread, --mu-d
# identified) against answers shakelab did not make: a spread of 0 is the
# fixed campaign to the bit; the draws are seeded, truncated at 0 and pass
# Kolmogorov-Smirnov against the normal they claim (Python's
# statistics.NormalDist); a motion's stored solution is `slide` at its draw;
# each cell's band is Python's type-7 quantiles of its peaks; the friction
# tests' scatter and the runs' median and MAD are Python's.
# usage: test_mudist.sh SHAKELAB   (env SHAKELAB_SOURCE)
SL=$(realpath "$1")
SRC=${SHAKELAB_SOURCE:?}
. "$(dirname "$0")/lib.sh"
DB=$T/d.db
q() { sqlite3 -batch -noheader "$DB" "$1"; }

$SL --db "$DB" motion generate --name m --count 200 --duration 4 --seed 7 >/dev/null || no "generate"
G="--motions m --hpga 0.3,0.5 --k 0,1/2 --thresholds 0.1,0.5"
$SL --db "$DB" predict $G --mu-d 0.2 --campaign fixed --csv >fixed.csv || no "predict fixed"
$SL --db "$DB" predict $G --mu-d 0.2 --mu-d-spread 0 --campaign zero --csv >zero.csv || no "predict spread 0"
# --- 1. a spread of 0 is the fixed campaign: every solution and cell the same
check '[ "$(q "SELECT count(*) FROM prediction_full a JOIN prediction_full b USING (mu_d, hpga_g, k, motion_id) WHERE a.campaign_id = 1 AND b.campaign_id = 2 AND a.peak_disp_m = b.peak_disp_m AND a.acc_at_peak_ms2 = b.acc_at_peak_ms2 AND a.residual_disp_m = b.residual_disp_m AND a.slide_time_s = b.slide_time_s")" = 800 ]'
check 'cmp -s fixed.csv zero.csv'
check '[ "$(q "SELECT count(*), min(mu_d), max(mu_d) FROM campaign_mu_d WHERE campaign_id = 2")" = "200|0.2|0.2" ]'

# --- 2. a spread: seeded, the same twice, another seed other draws
$SL --db "$DB" predict $G --mu-d 0.2 --mu-d-spread 0.05 --seed 3 --campaign s1 --csv >s1.csv || no "predict spread"
$SL --db "$DB" predict $G --mu-d 0.2 --mu-d-spread 0.05 --seed 3 --campaign s2 --csv >s2.csv || no "predict spread again"
$SL --db "$DB" predict $G --mu-d 0.2 --mu-d-spread 0.05 --seed 4 --campaign s3 --csv >s3.csv || no "predict spread, seed 4"
check 'cmp -s s1.csv s2.csv && ! cmp -s s1.csv s3.csv && ! cmp -s s1.csv fixed.csv'
check '[ "$(q "SELECT count(*) FROM campaign_mu_d a JOIN campaign_mu_d b USING (motion_id) WHERE a.campaign_id = 3 AND b.campaign_id = 4 AND a.mu_d = b.mu_d")" = 200 ]'
check '[ "$(q "SELECT json_extract(mu_d_dist, '"'"'$.draw'"'"') || json_extract(mu_d_dist, '"'"'$.sd'"'"') || json_extract(mu_d_dist, '"'"'$.seed'"'"') FROM campaign WHERE name = '"'"'s1'"'"'")" = "normal0.053" ]'
# the draws against the normal they claim (mean 0.2, sd 0.05, truncated at 0:
# 3.9 sd away, 5e-5 of the mass, so the plain normal): KS at the 1 % level,
# the mean within 4 standard errors
check 'python3 - "$DB" <<PY
import math, sqlite3, statistics, sys
x = sorted(r[0] for r in sqlite3.connect(sys.argv[1]).execute("SELECT mu_d FROM campaign_mu_d WHERE campaign_id = 3"))
n, nd = len(x), statistics.NormalDist(0.2, 0.05)
d = max(max((i + 1) / n - nd.cdf(v), nd.cdf(v) - i / n) for i, v in enumerate(x))
assert n == 200 and min(x) >= 0 and d < 1.63 / math.sqrt(n), (n, min(x), d)
assert abs(statistics.mean(x) - 0.2) < 4 * 0.05 / math.sqrt(n), statistics.mean(x)
PY'
# truncated at 0: a wide spread draws no negative mu_d
$SL --db "$DB" predict $G --mu-d 0.05 --mu-d-spread 0.1 --campaign wide --csv >/dev/null || no "predict a wide spread"
check '[ "$(q "SELECT min(mu_d) >= 0, count(*) FROM campaign_mu_d WHERE campaign_id = (SELECT campaign_id FROM campaign WHERE name = '"'"'wide'"'"')")" = "1|200" ]'

# --- 3. one motion's stored solution is slide's at its own draw
mkdir -p exp && $SL --db "$DB" motion export m exp >/dev/null || no "motion export"
f=$(ls exp | head -1)
mid=$(q "SELECT motion_id FROM motion WHERE set_id = 1 ORDER BY idx LIMIT 1")
mu=$(q "SELECT printf('%.17g', mu_d) FROM campaign_mu_d WHERE campaign_id = 3 AND motion_id = $mid")
want=$($SL slide "exp/$f" --hpga 0.5 --k 1/2 --mu-d "$mu" --mu-s "$mu" --csv --digits 17 | tail -1 | cut -d, -f1)
got=$(q "SELECT printf('%.17g', peak_disp_m / 0.0254) FROM prediction_full WHERE campaign_id = 3 AND motion_id = $mid AND hpga_g = 0.5 AND k = 0.5")
echo "test_mudist: motion $mid at its draw mu_d $mu: stored $got in, slide $want in"
check 'awk -v a="$got" -v b="$want" "BEGIN { exit !(b > 0 && (a - b) / b < 1e-6 && (b - a) / b < 1e-6) }"'

# --- 4. every cell's band: type-7 quantiles (statistics.quantiles, inclusive)
check 'python3 - "$DB" <<PY
import sqlite3, statistics, sys
c = sqlite3.connect(sys.argv[1])
n = 0
for cid, mu, h, k, lo, hi in c.execute("SELECT campaign_id, mu_d, hpga_g, k, p05_peak_disp_m, p95_peak_disp_m FROM prediction_cell WHERE campaign_id IN (1, 3)"):
    x = [r[0] for r in c.execute("SELECT peak_disp_m FROM prediction_full WHERE campaign_id = ? AND mu_d = ? AND hpga_g = ? AND k = ?", (cid, mu, h, k))]
    q = statistics.quantiles(x, n=20, method="inclusive")
    assert abs(q[0] - lo) <= 1e-12 * (1 + abs(q[0])) and abs(q[18] - hi) <= 1e-12 * (1 + abs(q[18])), (cid, h, k, q[0], lo, q[18], hi)
    n += 1
assert n == 8, n
PY'
check 'head -1 s1.csv | grep -q ",p05_peak_disp_in,p95_peak_disp_in$"'
# the band widens with the spread at 0.5 g, k 1/2 (wider friction, wider peaks)
check '[ "$(q "SELECT (SELECT p95_peak_disp_m - p05_peak_disp_m FROM prediction_cell WHERE campaign_id = 3 AND hpga_g = 0.5 AND k = 0.5) > (SELECT p95_peak_disp_m - p05_peak_disp_m FROM prediction_cell WHERE campaign_id = 1 AND hpga_g = 0.5 AND k = 0.5)")" = 1 ]'

# --- 5. the friction tests' scatter: 0.7 x the pooled sd about each method's mean
for f in 30.2 29.8 30.1 30.5; do $SL --db "$DB" friction add pull --force $f --normal 100 >/dev/null; done
for a in 16.5 16.9; do $SL --db "$DB" friction add tilt --angle $a >/dev/null; done
$SL --db "$DB" predict $G --mu-d friction --mu-d-spread tests --campaign tests >tests.txt || no "predict --mu-d-spread tests"
want=$(python3 -c "
import math
p = [30.2 / 100, 29.8 / 100, 30.1 / 100, 30.5 / 100]; t = [math.tan(math.radians(a)) for a in (16.5, 16.9)]
ss = sum((v - sum(p) / 4) ** 2 for v in p) + sum((v - sum(t) / 2) ** 2 for v in t)
print(0.7 * math.sqrt(ss / (6 - 2)))")
got=$(q "SELECT json_extract(mu_d_dist, '\$.sd') FROM campaign WHERE name = 'tests'")
check 'awk -v a="$got" -v b="$want" "BEGIN { exit !((a - b) / b < 1e-12 && (b - a) / b < 1e-12) }"'
check 'grep -q "the methods. means differ by" tests.txt && grep -q "pooled standard deviation" tests.txt'

# --- 6. --mu-d identified: the median and 1.4826 MAD of the runs that count
cp "$SRC/fixtures/rig.ini" map.ini
python3 -c "
import math
with open('motion.txt', 'w') as f:
    for i in range(1500):
        t = i * 0.01
        f.write('%.9f\n' % (math.sin(math.pi * t / 15) * math.sin(2 * math.pi * 1.3 * t)))"
for s in 1 2 3; do
    $SL --db "$DB" record --quiet --record-name tone --hpga 0.5 --k 0 --rep $s --channels map.ini \
        --driver "sim:motion=motion.txt,dt=0.01,hpga=0.5,k=0,mu_s=0.3,mu_d=0.21,noise=0.002,seed=$s,adc_bits=16" || no "record $s"
done
$SL --db "$DB" predict $G --mu-d identified --campaign ident >ident.txt || no "predict --mu-d identified"
$SL --db "$DB" predict $G --mu-d identified --mu-d-draw empirical --campaign emp --csv >/dev/null || no "predict empirical"
check 'python3 - "$DB" <<PY
import json, sqlite3, statistics, sys
c = sqlite3.connect(sys.argv[1])
v = [r[0] for r in c.execute("SELECT mu_d_identified FROM run_result")]
med = statistics.median(v); mad = 1.4826 * statistics.median([abs(x - med) for x in v])
d = json.loads(c.execute("SELECT mu_d_dist FROM campaign WHERE name = \"ident\"").fetchone()[0])
assert len(v) == 3 and d["source"] == "identified" and d["draw"] == "normal", (v, d)
assert abs(d["centre"] - med) < 1e-15 and abs(d["sd"] - mad) < 1e-12 * (1 + mad), (d, med, mad)
e = json.loads(c.execute("SELECT mu_d_dist FROM campaign WHERE name = \"emp\"").fetchone()[0])
draws = [r[0] for r in c.execute("SELECT mu_d FROM campaign_mu_d JOIN campaign USING (campaign_id) WHERE name = \"emp\"")]
assert e["draw"] == "empirical" and sorted(e["values"]) == sorted(v), e
assert len(draws) == 200 and all(min(abs(x - y) for y in v) < 1e-15 for x in draws) and len(set(draws)) == 3, draws[:5]
PY'

# --- 7. refused, with the option named
expect 2 "--mu-d-spread is about one mu_d" $SL --db "$DB" predict $G --mu-d 0.1,0.2 --mu-d-spread 0.01
expect 2 "--mu-d-spread: 'x' is not a standard deviation" $SL --db "$DB" predict $G --mu-d 0.2 --mu-d-spread x
expect 2 "--mu-d-spread tests is the friction tests' scatter" $SL --db "$DB" predict $G --mu-d 0.2 --mu-d-spread tests
expect 2 "--mu-d-draw empirical draws the runs' identified mu_d" $SL --db "$DB" predict $G --mu-d 0.2 --mu-d-draw empirical
expect 2 "--mu-d-draw is normal or empirical" $SL --db "$DB" predict $G --mu-d identified --mu-d-draw uniform

finish test_mudist
