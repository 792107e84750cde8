#!/usr/bin/env bash
# test_compare.sh — the views and compare against values worked out by hand
# on a small store, and the whole demo against the report's Table 3.1.
# usage: test_compare.sh SHAKELAB   (env SHAKELAB_SOURCE, SHAKELAB_SHARED)
SL=$(realpath "$1")
SRC=${SHAKELAB_SOURCE:?}
. "$(dirname "$0")/lib.sh"
DB=$T/s.db
q() { sqlite3 -batch -noheader "$DB" "$1"; }
# compare's CSV against the cell_compare view, read by the sqlite3 shell
view_csv() {
    sqlite3 -csv "$1" "SELECT printf('%g', hpga_g), printf('%.6f', k), n_runs,
      printf('%.6f', exp_mean_peak_disp_in), printf('%.6f', model_mean_peak_disp_in),
      printf('%g', threshold_in), printf('%.6f', exp_p), printf('%.6f', model_p)
      FROM cell_compare WHERE campaign_id = $2 ORDER BY k, hpga_g, threshold_in"
}

# --- a small store worked by hand: four runs at HPGA 0.5, k 0 with peaks 0.05,
# 0.15, 0.6 and 2.4 in, the 0.6 one aborted (a recorder that died: it does not
# count), so three count (mean 0.866667; beyond 0.1: 2/3, beyond 0.5: 1/3, beyond
# 2: 1/3), one at HPGA 0.3 (peak 0), one failed run that must not count
$SL --db "$DB" reduce --all >/dev/null   # a writing command makes the store
q "INSERT INTO run (run_id, target_hpga_g, target_k, driver_uri, rate_hz, started_at, status)
   VALUES (1, 0.5, 0, 'x', 100, 't', 'complete'), (2, 0.5, 0, 'x', 100, 't', 'complete'),
          (3, 0.5, 0, 'x', 100, 't', 'aborted'), (4, 0.5, 0, 'x', 100, 't', 'complete'),
          (5, 0.3, 0, 'x', 100, 't', 'complete'), (6, 0.5, 0, 'x', 100, 't', 'failed');
   INSERT INTO reduction (run_id, processing_version, processing, hpga_ms2, k, peak_disp_m,
          acc_at_peak_ms2, flags) VALUES
     (1, 1, '{}', 0.49 * 9.80665, 0.0, 0.05 * 0.0254, 0.2 * 9.80665, ''),
     (2, 1, '{}', 0.51 * 9.80665, 0.0, 0.15 * 0.0254, 0.2 * 9.80665, 'spike:th'),
     (3, 1, '{}', 0.50 * 9.80665, 0.0, 0.60 * 0.0254, 0.2 * 9.80665, ''),
     (4, 1, '{}', 0.50 * 9.80665, 0.0, 2.40 * 0.0254, 0.2 * 9.80665, ''),
     (5, 1, '{}', 0.30 * 9.80665, 0.0, 0.0, 0.3 * 9.80665, ''),
     (6, 1, '{}', 0.50 * 9.80665, 0.0, 9.0 * 0.0254, 0.2 * 9.80665, '');"
row=$(q "SELECT n_runs, printf('%.6f', mean_peak_disp_in), p_exceed, n_exceed, printf('%.4f', mean_hpga_achieved_g), n_flagged FROM cell_experiment WHERE hpga_g = 0.5 AND k = 0 AND threshold_in = 0.1")
check '[ "$row" = "3|0.866667|0.666666666666667|2|0.5000|1" ]'
check '[ "$(q "SELECT n_exceed FROM cell_experiment WHERE hpga_g = 0.5 AND k = 0 AND threshold_in = 0.5")" = 1 ]'
check '[ "$(q "SELECT n_exceed FROM cell_experiment WHERE hpga_g = 0.5 AND k = 0 AND threshold_in = 2.0")" = 1 ]'
check '[ "$(q "SELECT reason, n_runs FROM cell_excluded WHERE hpga_g = 0.5")" = "aborted|1
failed|1" ]'
check '[ "$(q "SELECT n_runs, p_exceed FROM cell_experiment WHERE hpga_g = 0.3 AND threshold_in = 0.1")" = "1|0.0" ]'
check '[ "$(q "SELECT count(DISTINCT threshold_in) FROM cell_experiment")" = 8 ]'
# the model for the same cells, and the two side by side
$SL --db "$DB" motion generate --name m --count 6 --seed 5 >/dev/null
$SL --db "$DB" predict --motions m --mu-d 0.2 --hpga 0.3,0.5 --k 0 --name small --csv >/dev/null
check '[ "$(q "SELECT count(*) FROM cell_compare WHERE campaign_id = 1")" = 16 ]'
mp=$(q "SELECT printf('%.6f', avg(peak_disp_m) / 0.0254) FROM prediction_full WHERE campaign_id = 1 AND hpga_g = 0.5")
check '[ "$(q "SELECT printf('"'"'%.6f'"'"', model_mean_peak_disp_in) FROM cell_compare WHERE hpga_g = 0.5 AND threshold_in = 1.0")" = "$mp" ]'
$SL --db "$DB" compare --campaign small --csv >c.csv || no "compare"
check '[ "$(head -1 c.csv)" = "hpga_g,k,n_runs,exp_mean_peak_disp_in,model_mean_peak_disp_in,threshold_in,exp_p,model_p,n_excluded,excluded,exp_mean_acc_at_peak_g,model_mean_acc_at_peak_g,n_motions,campaign_id,mu_d,se_mean_peak_disp_in,se_p,model_p05_peak_disp_in,model_p95_peak_disp_in" ]'
check 'grep -q "^0.5,0.000000,3,0.866667,$mp,0.1,0.666667,[0-9.]*,2,\"aborted 1, failed 1\",0.200000," c.csv'
check '[ "$(tail -n +2 c.csv | wc -l)" = 16 ]'
# the model's Monte-Carlo errors beside it: predict's for the same cell
$SL --db "$DB" campaigns show small --csv >cs.csv 2>/dev/null || $SL --db "$DB" campaigns show 1 --csv >cs.csv
check 'python3 - c.csv cs.csv <<"PY"
import csv, sys
c = list(csv.DictReader(open(sys.argv[1])))
m = {(r["hpga_g"], r["k"], r["threshold_in"]): r for r in csv.DictReader(open(sys.argv[2]))}
for r in c:
    p = m[(r["hpga_g"], r["k"], r["threshold_in"])]
    assert r["se_mean_peak_disp_in"] == p["se_mean_peak_disp_in"] and r["se_p"] == p["se_p"], (r, p)
assert any(float(r["se_p"]) > 0 for r in c)
PY'
check '[ "$(tail -n +2 c.csv | cut -d, -f1-8)" = "$(view_csv "$DB" 1)" ]'
$SL --db "$DB" compare --campaign 1 --thresholds 0.5 --csv >c5.csv
check '[ "$(tail -n +2 c5.csv | wc -l)" = 2 ] && grep -q ",0.5,0.333333," c5.csv'
$SL --db "$DB" compare --campaign small --fits --boot 50 --csv >f.csv || no "fits"
check '[ "$(head -1 f.csv)" = "source,k,threshold_in,status,theta_g,beta,theta_lo_g,theta_hi_g,beta_lo,beta_hi,nll,p_shared" ]'
check 'grep -q "^experiment,0.000000,0.1,separated," f.csv'   # 0 of 1 at 0.3, then 2 of 3
expect 1 "no campaign 'nope'" $SL --db "$DB" compare --campaign nope
expect 1 "no friction tests for surface 'default'" $SL --db "$DB" compare
$SL --db "$DB" friction add pull --force 20 --normal 100 >/dev/null
expect 1 "no campaign at the current friction estimate" $SL --db "$DB" compare
$SL --db "$DB" predict --motions m --mu-d 0.2,0.3 --hpga 0.5 --k 0 --name two >/dev/null
expect 1 "has 2 values of mu_d: choose one with --mu-d" $SL --db "$DB" compare --campaign two
check '$SL --db "$DB" compare --campaign two --mu-d 0.3 --csv | grep -q "^0.5,0.000000,3,"'
# the default campaign is the latest whose mu_d came from the friction estimate
$SL --db "$DB" predict --motions m --mu-d friction --hpga 0.3,0.5 --k 0 --name fa >/dev/null
$SL --db "$DB" predict --motions m --mu-d friction --hpga 0.5 --k 0 --name fb >/dev/null
fb=$(q "SELECT campaign_id FROM campaign WHERE name = 'fb'")
check '$SL --db "$DB" compare | grep -q "^campaign $fb, mu_d = 0.14:"'
# the fits against the stripes read by the sqlite3 shell: per source and
# threshold, python3 classifies the stripes (none / all exceed, separated)
# as fragility.h defines it, and at an OK fit's theta and beta recomputes
# -ln L (1e-5 relative: the CSV's 6 significant digits; at the maximum the
# rounded theta and beta move -ln L only to second order) and checks that
# theta and beta 0.1 % either side are no more likely (by 1e-6: the CSV's
# rounding of -ln L again). The model's stripes are the campaign's at k = 0
# (it has k = 1/2 too), the experiment's the runs at HPGA 0.3 and 0.5.
$SL --db "$DB" predict --motions m --mu-d 0.2 --hpga 0.1:0.8:0.1 --k 0,1/2 --name wide >/dev/null
wid=$(q "SELECT campaign_id FROM campaign WHERE name = 'wide'")
$SL --db "$DB" compare --campaign wide --fits --boot 0 --csv >wf.csv || no "fits, wide"
sqlite3 -csv "$DB" "SELECT 'model', threshold_in, hpga_g, n, CAST(round(p_exceed * n) AS INT) FROM cell_prediction WHERE campaign_id = $wid AND k = 0
    UNION ALL SELECT 'experiment', threshold_in, hpga_g, n_runs, exp_n_exceed FROM cell_compare WHERE campaign_id = $wid AND k = 0" >ws.csv
check 'python3 - wf.csv ws.csv <<'"'"'P'"'"'
import csv, math, sys
def nll(d, th, be):
    s = 0
    for x, n, z in d:
        t = math.log(x / th) / be
        p, q = 0.5 * math.erfc(-t / 2 ** 0.5), 0.5 * math.erfc(t / 2 ** 0.5)
        s -= math.lgamma(n + 1) - math.lgamma(z + 1) - math.lgamma(n - z + 1)
        s -= (z * math.log(p) if z else 0) + ((n - z) * math.log(q) if n - z else 0)
    return s
data = {}
for src, t, x, n, z in csv.reader(open(sys.argv[2])):
    data.setdefault((src, float(t)), []).append((float(x), int(n), int(z)))
allrows = list(csv.DictReader(open(sys.argv[1])))
rows = [r for r in allrows if r["source"] != "shared"]
ok = len(rows) == 16 and {r["source"] for r in rows} == {"model", "experiment"}
nok = set()
for r in rows:
    d = data[(r["source"], float(r["threshold_in"]))]
    zs = sum(z for _, _, z in d); ns = sum(n for _, n, _ in d)
    max0 = max((x for x, n, z in d if z < n), default=-1); min1 = min((x for x, n, z in d if z > 0), default=9)
    want = "no_exceedance" if zs == 0 else "all_exceed" if zs == ns else "separated" if max0 <= min1 else "ok"
    if r["status"] != want:
        print("status", r, want); ok = False
    if want != "ok":
        continue
    th, be, v = float(r["theta_g"]), float(r["beta"]), float(r["nll"])
    nok.add(round(v, 4))
    if abs(nll(d, th, be) / v - 1) > 1e-5:
        print("nll", r, nll(d, th, be)); ok = False
    for a, b in ((th * 1.001, be), (th / 1.001, be), (th, be * 1.001), (th, be / 1.001)):
        if nll(d, a, b) < v - 1e-6:
            print("not the maximum", r, a, b); ok = False
# one curve for both (issue 16, item 4): per threshold the pooled fit is the
# maximum for the stripes of both, and p_shared is exp(-LR/2) from the -ln L
# of the three fits; where experiment or model has no finite maximum, untested
fit = {(r["source"], float(r["threshold_in"])): r for r in rows}
shared = [r for r in allrows if r["source"] == "shared"]
ok = ok and len(shared) == 8
tested = 0
for r in shared:
    t = float(r["threshold_in"])
    e, m = fit[("experiment", t)], fit[("model", t)]
    if "ok" not in (e["status"], m["status"]) or e["status"] != "ok" or m["status"] != "ok":
        if r["status"] != "untested" or r["p_shared"] != "":
            print("untested", r); ok = False
        continue
    tested += 1
    d = data[("experiment", t)] + data[("model", t)]
    th, be, v = float(r["theta_g"]), float(r["beta"]), float(r["nll"])
    lr = max(0.0, 2 * (v - float(e["nll"]) - float(m["nll"])))
    if abs(nll(d, th, be) / v - 1) > 1e-5 or abs(float(r["p_shared"]) - math.exp(-lr / 2)) > 1e-4 + 1e-3 * math.exp(-lr / 2):
        print("shared", r, nll(d, th, be), math.exp(-lr / 2)); ok = False
    for a, b in ((th * 1.001, be), (th / 1.001, be), (th, be * 1.001), (th, be / 1.001)):
        if nll(d, a, b) < v - 1e-6:
            print("shared: not the maximum", r, a, b); ok = False
print("shared fits tested:", tested, file=sys.stderr)
sys.exit(0 if ok and len(nok) >= 5 else 1)
P'

# --- the whole demo: Table 3.1's runs, reduced, compared
if [ -n "${SHAKELAB_SHARED:-}" ] && [ -r "$SHAKELAB_SHARED/paper/experimental_runs.csv" ]; then
    D=$T/demo.db
    (cd "$T" && $SL --db "$D" demo --out demo-runs >demo.txt 2>demo.err) || no "demo"
    check 'grep -q "experiments: 228 runs (Table 3.1, plan .table-3.1.)" demo.txt && grep -q "experiment (exp) beside model" demo.txt'
    check 'grep -q "pull 0.143, tilt 0.455 -> mu_s 0.299 -> mu_d = 0.7 mu_s = 0.2093" demo.txt'
    # the runs per cell are the report's (experimental_runs.csv: table,k,hpga,n_runs)
    tail -n +2 "$SHAKELAB_SHARED/paper/experimental_runs.csv" | tr -d '\r' | while IFS=, read -r tab k h n; do
        if [ "$k" = TOTAL ]; then
            kv=TOTAL
            got=$(sqlite3 "$D" "SELECT sum(n_runs) FROM cell_experiment WHERE abs(hpga_g - $h) < 1e-9 AND threshold_in = 1.0")
        else
            kv=$(awk -v k="$k" 'BEGIN { split(k, a, "/"); printf "%.6f", (a[2] ? a[1] / a[2] : a[1]) }')
            got=$(sqlite3 "$D" "SELECT n_runs FROM cell_experiment WHERE abs(hpga_g - $h) < 1e-9 AND abs(k - $kv) < 1e-6 AND threshold_in = 1.0")
        fi
        [ "$got" = "$n" ] || echo "cell $h $k ($kv): $got runs, the report has $n"
    done >cells.txt
    cat cells.txt >&2
    check '[ ! -s cells.txt ]'
    # the demo ran Table 3.1 as a plan: every planned run recorded and
    # accepted, and its per-cell plan equals the report's table
    $SL --db "$D" plan status table-3.1 --csv >plan.csv || no "plan status of the demo"
    check 'python3 - plan.csv "$SHAKELAB_SHARED/paper/experimental_runs.csv" <<"PY"
import csv, sys
from collections import Counter
from fractions import Fraction
rows = list(csv.DictReader(open(sys.argv[1])))
cells = Counter()
for r in rows:
    assert r["planned"] == r["recorded"] == r["accepted"] and r["to_repeat"] == "0" and r["flagged"] == "0", r
    cells[(Fraction(r["hpga_g"]), Fraction(r["k"]).limit_denominator(12))] += int(r["planned"])
paper = {(Fraction(r["hpga"]), Fraction(r["k"])): int(r["n_runs"]) for r in csv.DictReader(open(sys.argv[2])) if r["k"] != "TOTAL"}
assert dict(cells) == paper and sum(cells.values()) == 228, (cells, paper)
PY'
    check '[ "$(sqlite3 "$D" "SELECT count(*) FROM run WHERE plan_run_id IS NOT NULL")" = 228 ]'
    # the report's plan-progress table: Table 3.1's 20 cells, all 228 done
    check 'python3 - "$T/demo-runs/report.html" <<"PY"
import sys
from html.parser import HTMLParser
class P(HTMLParser):
    def __init__(s):
        super().__init__(); s.on = False; s.rows = []; s.cur = None
    def handle_starttag(s, t, a):
        if t == "table" and ("class", "plan") in a: s.on = True
        if s.on and t == "tr": s.cur = []
    def handle_endtag(s, t):
        if t == "table": s.on = False
        if s.on and t == "tr" and s.cur is not None: s.rows.append(s.cur); s.cur = None
    def handle_data(s, d):
        if s.on and s.cur is not None and d.strip(): s.cur.append(d.strip())
p = P(); p.feed(open(sys.argv[1]).read())
assert len(p.rows) == 22 and p.rows[-1] == ["all", "228", "228", "228", "0", "0"], p.rows
assert sum(int(r[2]) for r in p.rows[1:-1]) == 228
PY'
    check '[ "$(sqlite3 "$D" "SELECT count(*) FROM run WHERE label LIKE '"'"'demo%'"'"' AND status = '"'"'complete'"'"'")" = 228 ]'
    # no flag on a run that slid; a run that did not slide has a still LVDT and no mu_d
    # (a slide too short to have 10 samples inside it cannot give mu_d: flagged)
    check '[ "$(sqlite3 "$D" "SELECT count(*) FROM reduction WHERE peak_disp_m > 0 AND flags != '"'"''"'"' AND NOT (flags = '"'"'mu_d_unidentified'"'"' AND peak_disp_m < 0.25 * 0.0254)")" = 0 ]'
    # (a block that did not slide is an observation, never a flag)
    check '[ "$(sqlite3 "$D" "SELECT count(*) FROM reduction WHERE peak_disp_m = 0 AND flags != '"'"''"'"'")" = 0 ]'
    # the rig's true mu_d (the sim's 0.21), identified from the runs: the mean
    # of 190 runs is 0.20999 with a scatter of 3.6e-4 a run, so a standard error
    # of 2.6e-5; 1e-3 (0.5 %) is 38 of those, left for changes in the reduction's
    # windows (was 5e-3, 14 times the scatter of a single run)
    check 'awk -v m="$(sqlite3 "$D" "SELECT avg(mu_d_identified) FROM reduction")" "BEGIN { exit !(m > 0.209 && m < 0.211) }"'
    check '[ "$(sqlite3 "$D" "SELECT mu_d_source FROM campaign ORDER BY campaign_id DESC LIMIT 1")" = friction ]'
    # the experiments slide further than SIMQKE's model at 0.7 g, as the report found
    check '[ "$(sqlite3 "$D" "SELECT exp_mean_peak_disp_in > model_mean_peak_disp_in FROM cell_compare WHERE hpga_g = 0.7 AND k = 0 AND threshold_in = 1.0 ORDER BY campaign_id DESC LIMIT 1")" = 1 ]'
    (cd "$T" && $SL --db "$D" compare --surface demo-raised-floor --csv >dc.csv) || no "compare after demo"
    check '[ "$(tail -n +2 dc.csv | wc -l)" = 160 ]'      # 5 HPGA x 4 k x 8 thresholds
    # no --surface: the demo's is the one surface with friction tests
    (cd "$T" && $SL --db "$D" compare --csv >dn.csv) || no "compare after demo, no --surface"
    check 'cmp -s dc.csv dn.csv'
    # a second surface with tests and none on 'default': which one must be said
    $SL --db "$D" friction add tilt --angle 20 --surface steel >/dev/null
    expect 1 "no friction tests for surface 'default'" $SL --db "$D" compare
    last=$(sqlite3 "$D" "SELECT max(campaign_id) FROM campaign")
    check '[ "$(tail -n +2 dc.csv | cut -d, -f1-8)" = "$(view_csv "$D" "$last")" ]'
    # experiment and model one curve? On the demo every shared fit whose two
    # fits have a maximum is tested, its p exp(-LR/2) from the three -ln L
    $SL --db "$D" compare --campaign "$last" --fits --boot 0 --csv >dfits.csv || no "demo fits"
    check 'python3 - dfits.csv <<"PY"
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
fit = {(r["source"], r["k"], r["threshold_in"]): r for r in rows}
tested = 0
for r in rows:
    if r["source"] != "shared":
        continue
    e, m = fit[("experiment", r["k"], r["threshold_in"])], fit[("model", r["k"], r["threshold_in"])]
    if e["status"] == m["status"] == "ok":
        lr = max(0.0, 2 * (float(r["nll"]) - float(e["nll"]) - float(m["nll"])))
        assert abs(float(r["p_shared"]) - math.exp(-lr / 2)) <= 1e-4 + 1e-3 * math.exp(-lr / 2), r
        tested += 1
    else:
        assert r["status"] == "untested" and r["p_shared"] == "", r
assert tested >= 8, tested
print("test_compare: the demo, %d shared fits tested, %d with p < 0.05" % (tested, sum(1 for r in rows if r["source"] == "shared" and r["p_shared"] and float(r["p_shared"]) < 0.05)))
PY'
    # why experiment and model differ (compare --explain): each number again
    # from the views by the sqlite3 module (run_compare, cell_prediction), the
    # shares summing to one; and the report's section 4.2 question on the
    # demo: the sim's true mu_d is 0.21, the friction estimate 0.2093, so the
    # model at the runs' own input and identified mu_d is the measured peak
    # to the sim's noise (0.002 g on every accelerometer sample, which lifts
    # the model's peaks by 0.2-0.5 %; measured: within 1.8 % per cell where
    # the block slides 0.1 in or more, 0.3 % over the whole table)
    $SL --db "$D" compare --explain --campaign "$last" --csv >dx.csv || no "compare --explain"
    $SL --db "$D" compare --explain --campaign "$last" >dx.txt || no "compare --explain, text"
    expect 2 "--explain is a table of its own" $SL --db "$D" compare --explain --fits
    expect 2 "--explain is a table of its own" $SL --db "$D" compare --explain --per-run
    check 'grep -q "why experiment and model differ" dx.txt && [ "$(grep -c "^ *0\.[3-7] " dx.txt)" = 20 ]'
    check 'python3 - "$D" "$last" <<PY
import csv, sqlite3, sys
c = sqlite3.connect(sys.argv[1]); cid = int(sys.argv[2])
rows = list(csv.DictReader(open("dx.csv")))
assert len(rows) == 20, len(rows)
tot_e = tot_m = 0.0
for r in rows:
    h, k = float(r["hpga_g"]), float(r["k"])
    runs = c.execute("SELECT peak_disp_in, model_peak_disp_in_friction, model_peak_disp_in_identified FROM run_compare WHERE hard_reason IS NULL AND flag_reason IS NULL AND abs(target_hpga_g - ?) < 1e-9 AND abs(target_k - ?) < 1e-5", (h, k)).fetchall()
    camp = c.execute("SELECT DISTINCT mean_peak_disp_in FROM cell_prediction WHERE campaign_id = ? AND abs(hpga_g - ?) < 1e-9 AND abs(k - ?) < 1e-5", (cid, h, k)).fetchall()
    n = len(runs)
    e = sum(x[0] for x in runs) / n
    mf = sum(x[1] for x in runs) / n
    mi = sum(x[2] if x[2] is not None else x[1] for x in runs) / n
    own = sum(1 for x in runs if x[2] is not None)
    assert int(r["n_runs"]) == n and int(r["n_runs_own_mu_d"]) == own and len(camp) == 1, (r, n, own, camp)
    for col, want in (("exp_mean_peak_disp_in", e), ("model_campaign_mean_peak_disp_in", camp[0][0]), ("model_input_friction_mean_peak_disp_in", mf), ("model_input_identified_mean_peak_disp_in", mi)):
        assert abs(float(r[col]) - want) <= 1e-6 * (1 + abs(want)), (r, col, want)
    d = e - camp[0][0]
    if abs(d) >= 0.01:
        si, sf, sl = float(r["share_input"]), float(r["share_friction"]), float(r["share_left"])
        assert abs(si - (mf - camp[0][0]) / d) <= 1e-3 and abs(sf - (mi - mf) / d) <= 1e-3, r
        assert abs(si + sf + sl - 1) <= 2e-4, r
    else:
        assert r["share_input"] == r["share_left"] == "", r
    if e >= 0.1:
        assert abs(mi - e) <= 0.03 * e, ("the model at the runs own input and mu_d", r)
        tot_e += e; tot_m += mi
assert abs(tot_m - tot_e) <= 0.01 * tot_e, (tot_m, tot_e)
print("test_compare: the demo explained: model at own input and identified mu_d / measured, over the cells sliding 0.1 in or more: %.4f" % (tot_m / tot_e))
PY'
    # the report, rendered by headless Chromium: the page, its table and plots
    R=$T/demo-runs/report.html
    check 'grep -q "the report: demo-runs/report.html" demo.txt && [ -s "$R" ]'
    # every figure as a reader reads it (svgcheck.py): labels, ticks, no overlaps
    python3 "$SRC/tests/svgcheck.py" "$R" >svg.txt 2>svg.err
    check '[ ! -s svg.err ] && [ "$(grep -c " 0 faults" svg.txt)" = 8 ]'
    cat svg.txt
    # every run listed, each linked to its quick look beside its file
    check 'python3 - "$R" "$D" <<'"'"'P'"'"'
import os, sqlite3, sys
from html.parser import HTMLParser
class L(HTMLParser):
    def __init__(self):
        super().__init__(); self.rows = {}; self.run = None
    def handle_starttag(self, tag, a):
        a = dict(a)
        if tag == "tr" and "data-run" in a: self.run = int(a["data-run"]); self.rows[self.run] = None
        elif tag == "a" and self.run is not None: self.rows[self.run] = a["href"]
    def handle_endtag(self, tag):
        if tag == "tr": self.run = None
l = L(); l.feed(open(sys.argv[1]).read())
c = sqlite3.connect(sys.argv[2])
want = {r: os.path.realpath(os.path.join(os.path.dirname(sys.argv[2]), p[:-4] + ".html")) for r, p in c.execute("SELECT run_id, file_path FROM run")}
assert sorted(l.rows) == sorted(want) and len(want) >= 200, (len(l.rows), len(want))
for r, href in l.rows.items():
    got = os.path.realpath(os.path.join(os.path.dirname(sys.argv[1]), href))
    assert got == want[r] and os.path.getsize(got) > 0, (r, href, want[r])
P'
    CHROME=$(command -v chromium || command -v chromium-browser || true)
    if [ -n "$CHROME" ]; then
        flags="--headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking --disable-component-update --disable-sync --user-data-dir=$T/chrome"
        timeout 120 "$CHROME" $flags --dump-dom "file://$R" >dom.html 2>/dev/null
        check '[ "$(grep -o "<svg" dom.html | wc -l)" -eq 8 ]'      # 2 fragility, 5 runs, 1 spectrum
        # the model fit's band shaded in each of the 8 panels, and its legend's box twice
        check '[ "$(grep -oi "fill=\"#C8D6F0\"" dom.html | wc -l)" -eq 10 ]'
        # the comparison's tables, read back from the rendered page, against the
        # cell_compare view read by the sqlite3 shell: a table per k, a row per
        # HPGA (runs, those not counted, mean peaks, then exp and model P for
        # each threshold)
        sqlite3 -csv "$D" "SELECT k, printf('%g', hpga_g), n_runs, printf('%.3f', exp_mean_peak_disp_in),
            printf('%.3f', model_mean_peak_disp_in), printf('%.3f', exp_p), printf('%.3f', model_p)
            FROM cell_compare WHERE campaign_id = $last ORDER BY k, hpga_g, threshold_in" >want.csv
        sqlite3 -csv "$D" "SELECT DISTINCT c.k, printf('%g', c.hpga_g), printf('%.3f', p.p05_peak_disp_in),
            printf('%.3f', p.p95_peak_disp_in) FROM cell_compare c JOIN cell_prediction p ON
            p.campaign_id = c.campaign_id AND round(p.hpga_g, 9) = round(c.hpga_g, 9) AND round(p.k, 9) = round(c.k, 9)
            AND round(p.mu_d, 9) = round(c.mu_d, 9) WHERE c.campaign_id = $last" >want_band.csv
        sqlite3 -csv "$D" "SELECT printf('%.3f', model_se) FROM (
            SELECT DISTINCT c.hpga_g, c.k, 'm' AS w, p.se_mean_peak_disp_in AS model_se FROM cell_compare c
              JOIN cell_prediction p ON p.campaign_id = c.campaign_id AND round(p.hpga_g, 9) = round(c.hpga_g, 9)
               AND round(p.k, 9) = round(c.k, 9) AND round(p.mu_d, 9) = round(c.mu_d, 9)
             WHERE c.campaign_id = $last
            UNION ALL
            SELECT c.hpga_g, c.k, c.threshold_in, p.se_p FROM cell_compare c
              JOIN cell_prediction p ON p.campaign_id = c.campaign_id AND round(p.hpga_g, 9) = round(c.hpga_g, 9)
               AND round(p.k, 9) = round(c.k, 9) AND round(p.mu_d, 9) = round(c.mu_d, 9) AND p.threshold_in = c.threshold_in
             WHERE c.campaign_id = $last)" >want_se.csv
        check 'python3 - dom.html want.csv want_se.csv want_band.csv <<'"'"'P'"'"'
import csv, sys
from html.parser import HTMLParser
class T(HTMLParser):
    def __init__(self):
        super().__init__(); self.tables = []; self.cell = None; self.on = False; self.se = None; self.ses = []
    def handle_starttag(self, tag, a):
        a = dict(a)
        if tag == "table" and a.get("class") == "compare":
            self.tables.append((float(a["data-k"]), [])); self.on = True
        elif tag == "tr" and self.on: self.tables[-1][1].append([])
        elif tag == "td" and self.on: self.cell = ""; self.se = None
        elif tag == "span" and a.get("class") == "se" and self.cell is not None: self.se = ""
    def handle_data(self, d):
        if self.se is not None: self.se += d
        elif self.cell is not None: self.cell += d
    def handle_endtag(self, tag):
        if tag == "span" and self.se is not None: self.ses.append(self.se.strip()); self.se = None
        if tag == "td" and self.cell is not None: self.tables[-1][1][-1].append(self.cell); self.cell = None
        if tag == "table": self.on = False
t = T(); t.feed(open(sys.argv[1]).read())
want = {}
for k, h, n, em, mm, ep, mp in csv.reader(open(sys.argv[2])):
    want.setdefault((float(k), h), [h, n, em, mm]).extend([ep, mp])
# (the third cell says which runs do not count, and why: not in the view;
# the sixth is the band of the model, p05-p95, checked below)
got = {(k, r[0]): r[:2] + r[3:5] + r[6:] for k, rows in t.tables for r in rows if r}
band = {(k, r[0]): r[5] for k, rows in t.tables for r in rows if r}
wb = {(float(k), h): (lo, hi) for k, h, lo, hi in csv.reader(open(sys.argv[4]))}
assert len(band) == len(wb) == 20, (band, wb)
for (k, h), (lo, hi) in wb.items():
    g = [v for (gk, gh), v in band.items() if abs(gk - k) < 1e-12 and gh == h]
    assert len(g) == 1 and g[0] == lo + "\u2013" + hi, (k, h, g, lo, hi)
rows = sum(1 for k, rs in t.tables for r in rs if r)
ok = len(t.tables) == 4 and rows == len(want) == 20 and all(
    any(abs(k - gk) < 1e-12 and h == gh and r == g for (gk, gh), g in got.items())
    for (k, h), r in want.items())
# the model standard errors, each "+- x.xxx" beside its value: one for the
# mean peak and one per threshold in every row, as the cell_prediction view has them
ses = [float(x.replace("\u00b1", "").strip()) for x in t.ses]
assert len(ses) == 20 * (1 + 8) and all(x >= 0 for x in ses) and any(x > 0 for x in ses), t.ses[:5]
want_se = sorted(float(x) for x in open(sys.argv[3]).read().split())
sys.exit(0 if ok and len(next(iter(want.values()))) == 4 + 2 * 8 and sorted(ses) == want_se else 1)
P'
        check 'grep -q "probability of exceeding" dom.html && grep -q "relative displacement, in" dom.html'
        # no id twice in the page, and every reference (url(#...), href="#...")
        # to an id it holds: PLplot names its clip paths alike in every SVG, and
        # a page that repeats them clips every figure's labels to the first's
        check 'python3 - dom.html <<'"'"'P'"'"'
import collections, re, sys
t = open(sys.argv[1]).read()
ids = re.findall(r"\bid=\"([^\"]+)\"", t)
dup = [i for i, n in collections.Counter(ids).items() if n > 1]
refs = set(re.findall(r"url\(#([^)]+)\)", t)) | set(re.findall(r"href=\"#([^\"]+)\"", t))
assert ids and not dup, dup[:5]
assert refs and refs <= set(ids), sorted(refs - set(ids))[:5]
P'
        # at a reader's 1280 px: no horizontal scroll and nothing on the console
        # (a copy of the page with a probe at its end, its layout whole by then
        # (the SVGs are inline), that writes the widths into the DOM)
        python3 -c "import sys; s = open(sys.argv[1]).read(); open(sys.argv[2], 'w').write(s.replace('</body>', '<script>document.body.setAttribute(\"data-scroll-width\", document.documentElement.scrollWidth); document.body.setAttribute(\"data-inner-width\", window.innerWidth);</script></body>'))" "$R" "$T/probe.html"
        timeout 120 "$CHROME" $flags --window-size=1280,900 --enable-logging=stderr --v=0 --dump-dom "file://$T/probe.html" >probe-dom.html 2>probe.err
        widths=$(grep -o "data-scroll-width=\"[0-9]*\" data-inner-width=\"[0-9]*\"" probe-dom.html | tr -dc "0-9 ")
        echo "test_compare: the report at 1280 px: scroll width, window width: $widths"
        check 'echo "$widths" | awk "NF == 2 && \$1 <= \$2 && \$2 == 1280 { ok = 1 } END { exit !ok }"'
        check '! grep -q "CONSOLE" probe.err'
        # each run figure as rendered: its title names run, record, HPGA and k;
        # each panel its quantity and unit; the friction level and the peak
        # are written; and the numbers on its axes are at least three a panel
        # and three on the time axis
        check 'python3 - dom.html <<'"'"'P'"'"'
import re, sys
from html.parser import HTMLParser
class F(HTMLParser):
    def __init__(self):
        super().__init__(); self.figs = []; self.svg = 0; self.txt = None
    def handle_starttag(self, tag, a):
        if tag == "svg": self.svg += 1; self.figs.append([])
        elif tag == "text" and self.svg: self.txt = ""
    def handle_data(self, d):
        if self.txt is not None: self.txt += d
    def handle_endtag(self, tag):
        if tag == "text" and self.txt is not None: self.figs[-1].append(self.txt.strip()); self.txt = None
        if tag == "svg": self.svg -= 1
f = F(); f.feed(open(sys.argv[1]).read())
runs = [t for t in f.figs if any(re.match(r"run \d+: .*, HPGA [0-9.]+ g, k [0-9.]+$", x) for x in t)]
assert len(runs) == 5, [t[:3] for t in f.figs]
for t in runs:
    for lab in ("table acc., g", "block acc., g", "relative displacement, in", "time, s"):
        assert lab in t, (lab, t)
    # the strongest runs slid: the friction level is their own identified mu_d
    assert any(re.match(r"dashed: friction \+/- mu_d g, mu_d 0\.2[01][0-9] \(identified\)$", x) for x in t), t
    assert any(re.match(r"peak [0-9.]+ in at [0-9.]+ s$", x) for x in t), t
    nums = [x for x in t if re.fullmatch(r"-?[0-9.]+", x)]
    assert len(nums) >= 3 * 3 + 3, (len(nums), nums)
# the fragility figures as small multiples: one per threshold (1 and 2 in),
# a panel per k of the report grid side by side, the y axis labelled once,
# the x axis once across them, and one legend naming all five marks
frag = [t for t in f.figs if any(re.match(r"sliding beyond [12] in, mu_d = 0\.[0-9]{4}$", x) for x in t)]
assert len(frag) == 2, [t[:3] for t in f.figs]
for t in frag:
    assert [x for x in t if x.startswith("k = ")] == ["k = 0", "k = 1/4", "k = 1/3", "k = 1/2"], t
    assert t.count("probability of exceeding") == 1 and t.count("horizontal peak ground acceleration, g") == 1, t
    for lab in ("runs, 90 % interval", "runs: lognormal fit", "model: motions", "model: lognormal fit", "model fit, 90 % band"):
        assert t.count(lab) == 1, (lab, t)
    nums = [x for x in t if re.fullmatch(r"[0-9.]+", x)]
    assert len(nums) >= 4 * 5 + 6, (len(nums), nums)
P'
        # the explanation table as Chromium rendered it: compare --explain --csv to 3 decimals
        check 'python3 - dom.html dx.csv <<'"'"'P'"'"'
import csv, sys
from html.parser import HTMLParser
class T(HTMLParser):
    def __init__(self):
        super().__init__(); self.rows = []; self.on = False; self.cell = None
    def handle_starttag(self, tag, a):
        a = dict(a)
        if tag == "table" and a.get("class") == "explain": self.on = True
        elif tag == "tr" and self.on and "data-k" in a: self.rows.append([float(a["data-k"])])
        elif tag == "td" and self.on and self.rows: self.cell = ""
    def handle_data(self, d):
        if self.cell is not None: self.cell += d
    def handle_endtag(self, tag):
        if tag == "td" and self.cell is not None: self.rows[-1].append(self.cell.strip()); self.cell = None
        if tag == "table": self.on = False
t = T(); t.feed(open(sys.argv[1]).read())
want = list(csv.DictReader(open(sys.argv[2])))
assert len(t.rows) == len(want) == 20, (len(t.rows), len(want))
cols = ["exp_mean_peak_disp_in", "model_campaign_mean_peak_disp_in", "model_input_friction_mean_peak_disp_in", "model_input_identified_mean_peak_disp_in", "n_runs_own_mu_d", "share_input", "share_friction", "share_left"]
for g, w in zip(t.rows, want):
    assert abs(g[0] - float(w["k"])) < 1e-6 and g[1] == "%g" % float(w["hpga_g"]) and g[3] == w["n_runs"], (g, w)
    for cell, col in zip(g[4:], cols):
        if w[col] == "":
            assert cell == "\u2013", (g, w, col)
        else:
            assert abs(float(cell) - float(w[col])) <= 5e-4 + 1e-9, (g, w, col)
P'
        timeout 120 "$CHROME" $flags --window-size=1000,3000 --screenshot="$T/shot.png" "file://$R" >/dev/null 2>&1
        # the rendered page is not blank: count the pixels that are not white
        check 'python3 - "$T/shot.png" <<'"'"'P'"'"'
import struct, sys, zlib
d = open(sys.argv[1], "rb").read()
assert d[:8] == b"\x89PNG\r\n\x1a\n"
i, idat, w, h = 8, b"", 0, 0
while i < len(d):
    n, t = struct.unpack(">I4s", d[i:i + 8]); c = d[i + 8:i + 8 + n]
    if t == b"IHDR": w, h, bd, ct = struct.unpack(">IIBB", c[:10])
    if t == b"IDAT": idat += c
    i += 12 + n
raw = zlib.decompress(idat); bpp = 4 if ct == 6 else 3
ink = sum(1 for y in range(0, h, 7) for x in range(0, w, 7)
          if raw[y * (w * bpp + 1) + 1 + x * bpp] < 200)
sys.exit(0 if w == 1000 and ink > 500 else 1)
P'
    else
        echo "test_compare: chromium is not installed, the rendering check is skipped"
    fi
else
    echo "test_compare: ../shared absent, the demo check is skipped"
fi

finish test_compare
