#!/usr/bin/env bash
# test_cli.sh — the command line and the store end to end, checked with an
# independent tool: the sqlite3 shell recomputes what shakelab stored.
# usage: test_cli.sh SHAKELAB
SL=$(realpath "$1")
. "$(dirname "$0")/lib.sh"
q2() { sqlite3 -batch -noheader "$T/until.db" "$1"; }
q() { sqlite3 -batch -noheader "$DB" "$1"; }
# expect CODE SUBSTRING CMD...: exit code and a message on stderr
counts() { q "SELECT (SELECT count(*) FROM motion_set), (SELECT count(*) FROM motion),
                     (SELECT count(*) FROM campaign), (SELECT count(*) FROM prediction)"; }
DB=$T/a.db
# the schema version a store is brought to: one per migration
SCHEMA=$(ls "${SHAKELAB_SOURCE:?}"/schema/[0-9][0-9][0-9]_*.sql | wc -l)

# --- the basics
check '$SL --version | grep -q "^shakelab [0-9]"'
check '$SL --help | grep -q "usage: shakelab"'
expect 2 "unknown command" $SL frobnicate
expect 2 "unknown option" $SL --nope motion list
for c in motion slide predict demo; do check "$SL $c --help | grep -q usage"; done

# --- the store is made as promised
$SL --db "$DB" motion generate --name s6 --count 6 --seed 42 >/dev/null || no "generate"
check '[ "$(q "PRAGMA user_version")" = "$SCHEMA" ]'
check '[ "$(q "PRAGMA journal_mode")" = wal ]'
check '[ "$(q "SELECT count(*) FROM pragma_table_list WHERE schema = '\''main'\'' AND type = '\''table'\'' AND name NOT LIKE '\''sqlite_%'\'' AND strict = 0")" = 0 ]'
check '[ "$(q "SELECT count(*) FROM motion WHERE set_id = (SELECT set_id FROM motion_set WHERE name = '\''s6'\'')")" = 6 ]'
check '[ "$(q "SELECT seed FROM motion_set WHERE name = '\''s6'\''")" = 42 ]'
check '[ "$(q "SELECT json_extract(params, '\''$.cycles'\'') FROM motion_set WHERE name = '\''s6'\''")" = 6 ]'
# reproducible: the same seed gives byte-identical motions, with another thread count too
$SL --db "$DB" motion generate --name s6b --count 6 --seed 42 --threads 1 >/dev/null
check '[ "$(q "SELECT count(*) FROM motion a JOIN motion b USING (idx) WHERE a.set_id = 1 AND b.set_id = 2 AND a.acc_ms2 = b.acc_ms2")" = 6 ]'
# every stored motion peaks at 1 g exactly
check '[ "$(q "SELECT count(*) FROM motion WHERE peak_acc_ms2 = 9.80665")" = 12 ]'
check '$SL --db "$DB" motion list --csv | head -1 | grep -qx "set_id,name,kind,motions,dt_s,duration_s,seed,created_at"'
check '$SL --db "$DB" motion list --csv | grep -q "^1,s6,simqke,6,0.01,10,42,"'
# SHAKELAB_DB is honoured
check 'SHAKELAB_DB="$DB" $SL motion list --csv | grep -q "^2,s6b,"'

# --- predict: CSV contract, and the store's aggregates against sqlite3's own
$SL --db "$DB" predict --motions s6 --mu-d 0.2,0.3 --hpga 0.3:0.5:0.1 --k 0,1/3 --threads 2 \
    --name two --csv >p2.csv || no "predict"
check '[ "$(head -1 p2.csv)" = "hpga_g,k,mu_d,n_motions,mean_peak_disp_in,mean_acc_at_peak_g,threshold_in,p_exceed,se_mean_peak_disp_in,se_p,p05_peak_disp_in,p95_peak_disp_in" ]'
# the Monte-Carlo errors (issue 16, item 3) against python's statistics module
# on the stored solutions: the mean's standard error and the binomial one
sqlite3 -csv "$DB" "SELECT mu_d, hpga_g, k, peak_disp_m FROM prediction_full WHERE campaign_id = 1" >sol.csv
check 'python3 - sol.csv p2.csv <<"PY"
import csv, math, statistics, sys
from collections import defaultdict
peaks = defaultdict(list)
for mu, h, k, x in csv.reader(open(sys.argv[1])):
    peaks[(round(float(mu), 9), round(float(h), 9), round(float(k), 6))].append(float(x) / 0.0254)
rows = list(csv.DictReader(open(sys.argv[2])))
for r in rows:
    x = peaks[(round(float(r["mu_d"]), 9), round(float(r["hpga_g"]), 9), round(float(r["k"]), 6))]
    n = len(x)
    assert n == int(r["n_motions"]) == 6
    se = statistics.stdev(x) / math.sqrt(n)
    p = sum(v > float(r["threshold_in"]) for v in x) / n
    assert abs(float(r["se_mean_peak_disp_in"]) - se) <= 1e-6 + 1e-6 * se, (r, se)
    assert abs(float(r["se_p"]) - math.sqrt(p * (1 - p) / n)) <= 1e-6, (r, p)
assert any(float(r["se_p"]) > 0 for r in rows) and any(float(r["se_mean_peak_disp_in"]) > 0 for r in rows)
PY'
# a store from before schema 015 gets the standard deviations from its
# solutions: the column and view taken back to 014's, then migrated again
cp "$DB" old15.db
sqlite3 old15.db "SELECT cell_id, sd_peak_disp_m FROM prediction_cell ORDER BY cell_id" >sd_new.txt
sqlite3 old15.db "DROP VIEW cell_prediction;
  CREATE VIEW cell_prediction AS SELECT c.campaign_id, c.mu_d, c.hpga_g, c.k, e.threshold_in, c.n,
    c.mean_peak_disp_m / 0.0254 AS mean_peak_disp_in, c.mean_acc_at_peak_ms2 / 9.80665 AS mean_acc_at_peak_g,
    CAST(e.n_exceed AS REAL) / c.n AS p_exceed FROM prediction_cell c JOIN prediction_exceed e USING (cell_id)
    WHERE c.campaign_id IN (SELECT campaign_id FROM campaign WHERE status = 'complete');
  ALTER TABLE prediction_cell DROP COLUMN sd_peak_disp_m; DROP VIEW run_compare; DROP TABLE run_model;
  DROP TABLE campaign_mu_d; ALTER TABLE prediction_cell DROP COLUMN p05_peak_disp_m;
  ALTER TABLE prediction_cell DROP COLUMN p95_peak_disp_m; ALTER TABLE campaign DROP COLUMN mu_d_dist;
  PRAGMA user_version = 14;" || no "downgrade"
$SL --db old15.db campaigns >/dev/null || no "migrate 14 -> 15"
check 'python3 - sd_new.txt <<PY
import sqlite3, sys
new = dict(tuple(map(float, l.split("|"))) for l in open(sys.argv[1]))
got = dict(sqlite3.connect("old15.db").execute("SELECT cell_id, sd_peak_disp_m FROM prediction_cell"))
assert len(got) == len(new) > 0 and all(abs(got[c] - new[c]) <= 1e-12 * (1 + new[c]) for c in new), (got, new)
PY'
check '[ "$(tail -n +2 p2.csv | wc -l)" = 96 ]'
check 'grep -q "^0.4,0.333333,0.2,6," p2.csv'
check '[ "$(q "SELECT count(*) FROM prediction_full WHERE campaign_id = 1")" = 72 ]'
# (1e-15 m: 6 peaks of at most a few cm summed in another order, 6 roundings
# of 1.1e-16 x 0.05 m = 3e-17 m; shakelab's own sum is exact to that too)
check '[ "$(q "SELECT count(*) FROM prediction_cell c WHERE abs(c.mean_peak_disp_m - (SELECT avg(peak_disp_m) FROM prediction_full p WHERE p.campaign_id = c.campaign_id AND p.mu_d = c.mu_d AND p.hpga_g = c.hpga_g AND p.k = c.k)) > 1e-15")" = 0 ]'
check '[ "$(q "SELECT count(*) FROM prediction_exceed e JOIN prediction_cell c USING (cell_id) WHERE e.n_exceed != (SELECT count(*) FROM prediction_full p WHERE p.campaign_id = c.campaign_id AND p.mu_d = c.mu_d AND p.hpga_g = c.hpga_g AND p.k = c.k AND p.peak_disp_m > e.threshold_in * 0.0254)")" = 0 ]'
# the CSV is the view: recompute one row's mean in inches with sqlite3
want=$(q "SELECT printf('%.6f', avg(peak_disp_m) / 0.0254) FROM prediction_full WHERE campaign_id = 1 AND mu_d = 0.2 AND hpga_g = 0.5 AND k = 0")
check 'grep -q "^0.5,0.000000,0.2,6,$want," p2.csv'
check '[ "$(q "SELECT mu_d_grid, seed, software_version = '\''$($SL --version | cut -d" " -f2)'\'' FROM campaign WHERE campaign_id = 1")" = "[0.20000000000000001,0.29999999999999999]|42|1" ]'
# the same campaign on one thread: identical solutions
$SL --db "$DB" predict --motions s6 --mu-d 0.2,0.3 --hpga 0.3:0.5:0.1 --k 0,1/3 --threads 1 \
    --name one --csv >/dev/null || no "predict 1 thread"
check '[ "$(q "SELECT count(*) FROM prediction_full a JOIN prediction_full b USING (mu_d, hpga_g, k, motion_id) WHERE a.campaign_id = 1 AND b.campaign_id = 2 AND a.peak_disp_m = b.peak_disp_m AND a.acc_at_peak_ms2 = b.acc_at_peak_ms2 AND a.residual_disp_m = b.residual_disp_m AND a.slide_time_s = b.slide_time_s")" = 72 ]'
# nothing slides where HPGA <= mu_d at k = 0
check '[ "$(q "SELECT max(peak_disp_m) FROM prediction_full WHERE campaign_id = 1 AND k = 0 AND hpga_g <= mu_d")" = 0.0 ]'
# mean_acc_at_peak recomputed by the sqlite3 shell from the stored solutions:
# 1e-13 m/s² because the shell and shakelab sum the same 6 terms of at most
# 10 m/s² in their own order (6 roundings of 2.2e-16 x 10 = 1.3e-14)
check '[ "$(q "SELECT count(*) FROM prediction_cell c WHERE NOT abs(c.mean_acc_at_peak_ms2 - (SELECT avg(acc_at_peak_ms2) FROM prediction_full p WHERE p.campaign_id = c.campaign_id AND p.mu_d = c.mu_d AND p.hpga_g = c.hpga_g AND p.k = c.k)) < 1e-13")" = 0 ]'
want=$(q "SELECT printf('%.6f', avg(acc_at_peak_ms2) / 9.80665) FROM prediction_full WHERE campaign_id = 1 AND mu_d = 0.3 AND hpga_g = 0.4 AND k = 1/3.0")
check 'grep -q "^0.4,0.333333,0.3,6,[0-9.]*,$want," p2.csv'
# and each stored solution at k = 0 in closed form: the block that slid is at
# mu_d g when it stops at its peak, the one that did not moves with the floor,
# whose peak is HPGA (1e-12 m/s²: the scaling's few roundings of 1e-16 x 10)
check '[ "$(q "SELECT count(*) FROM prediction_full WHERE campaign_id = 1 AND k = 0 AND NOT abs(acc_at_peak_ms2 - (CASE WHEN slide_time_s > 0 THEN mu_d ELSE hpga_g END) * 9.80665) < 1e-12")" = 0 ]'
check '[ "$(q "SELECT count(DISTINCT slide_time_s > 0) FROM prediction_full WHERE campaign_id = 1 AND k = 0")" = 2 ]'
# mu_s > HPGA at k = 0: nothing slides, and every motion (scaled so that its
# peak is HPGA exactly) is at its peak when its displacement peaks (0); mu_s
# just 1e-4 g above or below HPGA: a margin of 0.01 %, smaller than any error
# in the scaling that matters (g = 9.81 is 0.034 % off)
$SL --db "$DB" predict --motions s6 --mu-d 0.2 --mu-s 0.50005 --hpga 0.3,0.5 --k 0 --name still \
    --csv >still.csv || no "predict mu_s > HPGA"
sid=$(q "SELECT campaign_id FROM campaign WHERE name = 'still'")
check '[ "$(q "SELECT count(*), max(peak_disp_m), max(slide_time_s) FROM prediction_full WHERE campaign_id = $sid")" = "12|0.0|0.0" ]'
check '[ "$(q "SELECT count(*) FROM prediction_full WHERE campaign_id = $sid AND NOT abs(acc_at_peak_ms2 - hpga_g * 9.80665) < 1e-12")" = 0 ]'
check '[ "$(q "SELECT mu_s FROM campaign WHERE campaign_id = $sid")" = 0.50005 ]'
check 'grep -q "^0.5,0.000000,0.2,6,0.000000,0.500000,0.1,0.000000,0.000000,0.000000,0.000000,0.000000$" still.csv'
$SL --db "$DB" predict --motions s6 --mu-d 0.2 --mu-s 0.49995 --hpga 0.5 --k 0 --name moves \
    >/dev/null || no "predict mu_s < HPGA"
check '[ "$(q "SELECT count(*) FROM prediction_full p JOIN campaign c USING (campaign_id) WHERE c.name = '\''moves'\'' AND p.peak_disp_m > 0")" = 6 ]'
# mu_s = mu_d given is mu_s not given: the same solutions
$SL --db "$DB" predict --motions s6 --mu-d 0.2,0.3 --mu-s 0.3 --hpga 0.3:0.5:0.1 --k 0,1/3 \
    --name eq >/dev/null || no "predict mu_s = mu_d"
check '[ "$(q "SELECT count(*) FROM prediction_full a JOIN prediction_full b USING (mu_d, hpga_g, k, motion_id) WHERE a.campaign_id = 1 AND b.campaign_id = (SELECT campaign_id FROM campaign WHERE name = '\''eq'\'') AND a.mu_d = 0.3 AND a.peak_disp_m = b.peak_disp_m AND a.acc_at_peak_ms2 = b.acc_at_peak_ms2")" = 36 ]'
# predict's default grid is the report's: HPGA 0.3 ... 0.7 (given here), k 0, 1/4, 1/3, 1/2
$SL --db "$DB" predict --motions s6 --mu-d 0.2 --hpga 0.5 --csv >dk.csv || no "predict default k"
check '[ "$(tail -n +2 dk.csv | cut -d, -f2 | sort -u | paste -sd" ")" = "0.000000 0.250000 0.333333 0.500000" ]'
# terminal tables
$SL --db "$DB" predict --motions s6 --mu-d 0.21 --hpga 0.4,0.7 --k 0,1/2 >tab.txt || no "predict table"
check 'grep -q "mean peak displacement, in" tab.txt && grep -q "^1/2 " tab.txt && grep -q "P(peak > threshold)" tab.txt'

# --- friction (§3.2): mu_s = F / N, mu_s = tan(angle), the mean of the method
# means, mu_d = scale x mu_s; each against its formula computed by awk
F=$T/f.db
check '$SL --db "$F" friction add pull --force 14.2 --normal 100 | grep -qx "pull test on '\''default'\'': mu_s = 0.142000"'
$SL --db "$F" friction add pull --force 15.5 --normal 100 --note b >/dev/null || no "friction add"
$SL --db "$F" friction add tilt --angle 20 >/dev/null || no "friction add tilt"
# pull, tilt, mu_s, 0.7 x each, 0.5 x mu_s (awk: tan = sin / cos)
read -r pull tilt mus pull7 tilt7 mus7 mus5 < <(awk 'BEGIN { a = 20 * atan2(0, -1) / 180
    p = (0.142 + 0.155) / 2; t = sin(a) / cos(a); m = (p + t) / 2
    printf "%.6f %.6f %.6f %.6f %.6f %.6f %.6f\n", p, t, m, 0.7 * p, 0.7 * t, 0.7 * m, 0.5 * m }')
# the stored mu_s exactly: F / N divided by the shell; tan to 1e-14 relative
# (awk's sin / cos and a differently rounded argument: a few ulps)
check '[ "$(sqlite3 "$F" "SELECT count(*) FROM friction_test WHERE method = '\''pull'\'' AND mu_s = force_n / normal_n")" = 2 ]'
check 'awk -v m="$(sqlite3 "$F" "SELECT printf('\''%.17g'\'', mu_s) FROM friction_test WHERE method = '\''tilt'\''")" "BEGIN { a = 20 * atan2(0, -1) / 180; r = m / (sin(a) / cos(a)) - 1; exit !(r < 1e-14 && r > -1e-14) }"'
$SL --db "$F" friction summary --csv >fs.csv || no "friction summary"
check '[ "$(sed -n 2p fs.csv)" = "pull,2,$pull,0.7,$pull7" ]'
check '[ "$(sed -n 3p fs.csv)" = "tilt,1,$tilt,0.7,$tilt7" ]'
check '[ "$(sed -n 4p fs.csv)" = "all,3,$mus,0.7,$mus7" ]'
check '[ "$($SL --db "$F" friction summary --csv --scale 0.5 | tail -1)" = "all,3,$mus,0.5,$mus5" ]'
# one method only: its mean is mu_s
$SL --db "$F" friction add pull --force 30 --normal 120 --surface steel >/dev/null
check '[ "$($SL --db "$F" friction summary --surface steel --csv | tail -1)" = "all,1,0.250000,0.7,0.175000" ]'
expect 2 "a tilting test takes --angle DEG" $SL --db "$F" friction add tilt --force 1 --normal 2
expect 2 "outside" $SL --db "$F" friction add tilt --angle 90
# predict --mu-d friction: the campaign at mu_d = 0.7 mu_s, the estimate kept
# with it (its JSON read back by the shell)
$SL --db "$F" motion generate --name m --count 2 --seed 1 >/dev/null
$SL --db "$F" predict --motions m --mu-d friction --hpga 0.5 --k 0 --name fr >/dev/null || no "predict friction"
check '[ "$(sqlite3 "$F" "SELECT printf('\''%.6f|%.6f|%s|%s'\'', json_extract(friction_estimate, '\''$.mu_s'\''), json_extract(mu_d_grid, '\''\$[0]'\''), json_extract(friction_estimate, '\''$.pull.n'\''), mu_d_source) FROM campaign WHERE name = '\''fr'\''")" = "$mus|$mus7|2|friction" ]'

# --- export and import round trip
$SL --db "$DB" motion export s6 exp >/dev/null || no "export"
check '[ "$(ls exp | wc -l)" = 6 ]'
$SL --db "$DB" motion import --name back exp/*.txt >/dev/null || no "import"
check '[ "$(q "SELECT count(*) FROM motion a JOIN motion b USING (idx) WHERE a.set_id = 1 AND b.set_id = (SELECT set_id FROM motion_set WHERE name = '\''back'\'') AND abs(a.peak_acc_ms2 - b.peak_acc_ms2) < 1e-12 AND a.n_samples = b.n_samples AND a.dt_s = b.dt_s")" = 6 ]'

# --- the bundled AT2 fixture
FX=${SHAKELAB_SOURCE:-}/fixtures/halfsine-0.5g-0.5s.at2
if [ -r "$FX" ]; then
    check '$SL --db "$DB" motion import --name fx "$FX" | grep -q "at2, 201 samples at dt 0.01 s"'
    check '[ "$(q "SELECT n_samples, dt_s, printf('\''%.7f'\'', peak_acc_ms2 / 9.80665) FROM motion WHERE name = '\''halfsine-0.5g-0.5s.at2'\''")" = "201|0.01|0.5000000" ]'
else
    no "fixture $FX missing"
fi

# --- slide
printf 'T\nE\nACCELERATION TIME SERIES IN UNITS OF G\nNPTS=    6, DT=   .0100 SEC\n0 0.3 0.5 0.4 0.1\n0\n' >p.at2
check '[ "$($SL slide p.at2 --mu-d 0.2 --csv | head -1)" = "peak_disp_in,acc_at_peak_g,residual_disp_in,slide_time_s" ]'
check '[ "$($SL slide p.at2 --mu-d 0.2 --csv | wc -l)" = 2 ]'
check '[ "$($SL slide p.at2 --mu-d 0.6 --csv | tail -1)" = "0.000000,0.500000,0.000000,0.0000" ]'
check '[ "$($SL slide p.at2 --mu-d 0.6 --hpga 0.25 --csv | tail -1)" = "0.000000,0.250000,0.000000,0.0000" ]'
check '$SL slide p.at2 --mu-d 0.2 --b-over-h 0.3 --csv 2>&1 >/dev/null | grep -q "rocking can start"'
$SL slide p.at2 --mu-d 0.1 --history h.csv >/dev/null
check '[ "$(wc -l <h.csv)" = 7 ] && head -1 h.csv | grep -q "^time_s,floor_acc_g,block_abs_acc_g,rel_disp_in,rel_vel_in_s$"'
# --vertical: the same record at a third of it is --k 1/3 (solver.h: to
# rounding, so the CSV's six decimals are the same); at 17 digits a number
# of the full precision
printf 'T\nE\nACCELERATION TIME SERIES IN UNITS OF G\nNPTS=    6, DT=   .0100 SEC\n0 0.1 0.16666666666666666 0.13333333333333333 0.033333333333333333\n0\n' >pv.at2
check '[ "$($SL slide p.at2 --mu-d 0.15 --mu-s 0.2 --vertical pv.at2 --csv | tail -1)" = "$($SL slide p.at2 --mu-d 0.15 --mu-s 0.2 --k 1/3 --csv | tail -1)" ]'
check '$SL slide p.at2 --mu-d 0.15 --mu-s 0.2 --vertical pv.at2 --csv | tail -1 | grep -q "^0\.0[0-9]*,0\.1[0-9]*,"'
check '[ "$($SL slide p.at2 --mu-d 0.15 --vertical pv.at2 --csv --digits 17 | tail -1 | cut -d, -f1 | tr -d -c 0-9 | wc -c)" -ge 15 ]'
check '[ "$($SL slide p.at2 --mu-d 0.15 --vertical pv.at2 --csv | tail -1)" != "$($SL slide p.at2 --mu-d 0.15 --csv | tail -1)" ]'
expect 2 "give one or the other" $SL slide p.at2 --mu-d 0.2 --vertical pv.at2 --k 0.5
expect 2 "--digits N is for --csv" $SL slide p.at2 --mu-d 0.2 --digits 9
printf 'T\nE\nACCELERATION TIME SERIES IN UNITS OF G\nNPTS=    3, DT=   .0100 SEC\n0 0.1 0\n' >p3.at2
expect 1 "p3.at2: 3 samples at dt 0.01 s, but p.at2 has 6 at dt 0.01 s: the vertical goes with the horizontal" $SL slide p.at2 --mu-d 0.2 --vertical p3.at2
R=${SHAKELAB_SHARED:-}/records/Cape_Mendocino_1992__PET-000.txt
if [ -r "$R" ]; then
    cm=$($SL slide "$R" --dt 0.02 --mu-d 0.1 --csv | tail -1 | cut -d, -f1)
    # the records' README: peak 14.78-14.79 cm (an independent fine-step
    # integration, to its two decimals); the CSV's 6 decimals in inches add 1e-6 cm
    check 'awk -v x="$cm" "BEGIN { exit !(x * 2.54 > 14.78 && x * 2.54 < 14.795) }"'
fi

# --- bad input: a clear message, a non-zero exit, nothing written
before=$(counts)
hdr='T\nE\nACCELERATION TIME SERIES IN UNITS OF G\n'
printf "${hdr}NPTS=  abc, DT= .01 SEC\n1 2\n" >badnpts.at2
printf "${hdr}NPTS=  9, DT= .01 SEC\n1 2 3\n" >trunc.at2
printf "${hdr}NPTS=  3, DT= .01 SEC\n1 x 3\n" >word.at2
: >empty.txt
expect 1 "badnpts.at2:4: AT2 header: NPTS" $SL --db "$DB" motion import --name x badnpts.at2
expect 1 "trunc.at2" $SL --db "$DB" motion import --name x p.at2 trunc.at2
expect 1 "word.at2:5: 'x' is not a number" $SL --db "$DB" motion import --name x word.at2
expect 1 "empty.txt: no samples" $SL --db "$DB" motion import --name x --dt 0.01 empty.txt
expect 2 "--dt must be > 0" $SL --db "$DB" motion import --name x --dt 0 p.at2
expect 2 "--dt must be > 0" $SL slide p.at2 --mu-d 0.2 --dt -0.01
expect 2 "--mu-d: -0.1 is outside [0, 5]" $SL slide p.at2 --mu-d -0.1
expect 2 "mu_s must be >= mu_d" $SL slide p.at2 --mu-d 0.2 --mu-s 0.1
expect 2 "--hpga: 0 is outside [0.001, 10] g" $SL slide p.at2 --mu-d 0.2 --hpga 0
expect 2 "--k: 11 is outside [-10, 10]" $SL slide p.at2 --mu-d 0.2 --k 11
expect 2 "--mu-d: -0.1 is outside [0, 5]" $SL --db "$DB" predict --motions s6 --mu-d -0.1
expect 2 "mu_s must be in [mu_d, 5] (got mu_s 0.1, mu_d 0.2)" $SL --db "$DB" predict --motions s6 --mu-d 0.2 --mu-s 0.1
expect 2 "--hpga: 0 is outside [0.001, 10] g" $SL --db "$DB" predict --motions s6 --mu-d 0.2 --hpga 0,0.3
# k is any value for which g + k a stays positive (Table 1.1): the instant
# it would vanish is named, and nothing is stored
expect 1 "k = 1 makes the normal force g + k a vanish at t = " $SL --db "$DB" predict --motions s6 --mu-d 0.2 --k 0,1
expect 2 "--k: -11 is outside [-10, 10]" $SL --db "$DB" predict --motions s6 --mu-d 0.2 --k -11
expect 2 "is not a number" $SL --db "$DB" predict --motions s6 --mu-d 0.2x
expect 2 "--hpga: 0.3 is given twice" $SL --db "$DB" predict --motions s6 --mu-d 0.2 --hpga 0.3,0.3
expect 1 "no motion set named 'nope'" $SL --db "$DB" predict --motions nope --mu-d 0.2
expect 1 "already exists" $SL --db "$DB" motion generate --name s6 --count 2 --seed 1
expect 1 "already exists" $SL --db "$DB" predict --motions s6 --mu-d 0.2 --name two
expect 2 "site class F needs a site-specific" $SL --db "$DB" motion generate --name f --site F
expect 2 "--count" $SL --db "$DB" motion generate --name c0 --count 0
check '[ "$(counts)" = "$before" ]'

# --- a store made by the first schema is brought up to date, its data kept
{ cat "${SHAKELAB_SOURCE:-/nonexistent}/schema/001_init.sql" &&
    echo "PRAGMA user_version = 1; INSERT INTO surface (name) VALUES ('kept');"; } 2>/dev/null |
    sqlite3 old.db
if [ "$(sqlite3 old.db "PRAGMA user_version")" = 1 ]; then
    $SL --db old.db motion list >/dev/null || no "migrate from 1"
    check '[ "$(sqlite3 old.db "PRAGMA user_version")" = "$SCHEMA" ] && [ "$(sqlite3 old.db "SELECT name FROM surface")" = kept ]'
    check 'sqlite3 old.db "SELECT hpga_deviation, k_deviation, mu_d_samples, pre_event_s FROM reduction" >/dev/null'
fi

# --- a store from a newer shakelab is refused and left untouched
cp "$DB" new.db
sqlite3 new.db "PRAGMA wal_checkpoint(TRUNCATE); PRAGMA journal_mode = DELETE; PRAGMA user_version = 99" >/dev/null
sum=$(sha256sum new.db)
expect 1 "written by a newer shakelab (schema 99" $SL --db new.db motion list
check '[ "$(sha256sum new.db)" = "$sum" ] && [ ! -e new.db-wal ]'
echo "not a database" >junk.db
expect 1 "junk.db" $SL --db junk.db motion list

# --- predict --until-se (issue 16, item 3): a 30-motion set given more
# motions in seeded batches of 30 until every cell's mean is resolved to
# 5 %; the motions added are those a fresh 90-motion set of the same seed
# holds, byte for byte, and every cell of the CSV is then resolved
U=$T/until.db
$SL --db "$U" motion generate --name u --count 30 --seed 5 --duration 8 >/dev/null || no "generate u"
$SL --db "$U" motion generate --name fresh --count 90 --seed 5 --duration 8 >/dev/null || no "generate fresh"
$SL --db "$U" predict --motions u --mu-d 0.21 --hpga 0.5,0.7 --k 0,1/2 --until-se 0.05 \
    --max-motions 300 --csv >u.csv 2>u.err || no "predict --until-se"
N=$(sed -n 's/.*--until-se 0.05: \([0-9]*\) motions (\([0-9]*\) added to u); 0 cells not resolved$/\1 \2/p' u.err)
check '[ -n "$N" ] && [ "${N#* }" = $(( ${N% *} - 30 )) ] && [ $(( ${N% *} % 30 )) = 0 ]'
check '[ "$(q2 "SELECT count(*) FROM motion a JOIN motion b USING (idx) WHERE a.set_id = 1 AND b.set_id = 2 AND a.acc_ms2 = b.acc_ms2 AND a.name = b.name")" = "${N% *}" ]'
check 'python3 - u.csv <<"PY"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert rows and all(float(r["mean_peak_disp_in"]) == 0 or float(r["se_mean_peak_disp_in"]) / float(r["mean_peak_disp_in"]) < 0.05 for r in rows)
PY'
# a target not reached by the maximum: said, cell by cell, with its error
$SL --db "$U" predict --motions fresh --mu-d 0.21 --hpga 0.5,0.7 --k 0,1/2 --until-se 0.01 \
    --max-motions 120 --csv >u2.csv 2>u2.err || no "predict --until-se 0.01"
check 'grep -q "until-se 0.01: 120 motions (30 added to fresh); 4 cells not resolved" u2.err'
check 'python3 - u2.csv u2.err <<"PY"
import csv, re, sys
rows = list(csv.DictReader(open(sys.argv[1])))
said = dict(re.findall(r"^0.21/([0-9.]+/[0-9.]+): ([0-9.]+)$", open(sys.argv[2]).read(), re.M))
assert len(said) == 4, said
for r in rows:
    key = "%g/%.4g" % (float(r["hpga_g"]), float(r["k"]))
    rel = float(r["se_mean_peak_disp_in"]) / float(r["mean_peak_disp_in"])
    assert int(r["n_motions"]) == 120 and abs(float(said[key]) - rel) < 1e-3, (key, said, rel)
PY'
$SL --db "$U" motion import --name hs "$SHAKELAB_SOURCE/fixtures/halfsine-0.5g-0.5s.at2" >/dev/null
expect 1 "motion set 'hs' was imported; only a generated (SIMQKE) set can be given more motions" \
    $SL --db "$U" predict --motions hs --mu-d 0.2 --hpga 0.5 --k 0 --until-se 0.05
expect 2 "--until-se must be a relative error in (0, 1) (got 2)" \
    $SL --db "$U" predict --motions u --mu-d 0.2 --until-se 2
finish test_cli
