#!/usr/bin/env bash
# test_runs.sh — the command line a lab lives in (issue 12): which runs count
# (a recovered stub and a run stopped by a signal change no number of
# compare), targets matched to the grid, runs on a surface, runs corrected
# with their history, the demo kept out of a lab's store, campaigns read back
# without solving, one vocabulary, plausible HPGA, the record summary, runs
# show, and outputs that fit a terminal. sqlite3 and python3's csv read what
# shakelab writes.
# usage: test_runs.sh SHAKELAB   (env SHAKELAB_SOURCE)
SL=$(realpath "$1")
SRC=${SHAKELAB_SOURCE:?}
. "$(dirname "$0")/lib.sh"
DB=$T/r.db
q() { sqlite3 -batch -noheader "$DB" "$1"; }
S() { $SL --db "$DB" "$@"; }
MAP=$SRC/fixtures/rig.ini
MOT=$SRC/fixtures/halfsine-0.5g-0.5s.at2
SIM="sim:motion=$MOT,mu_s=0.3,mu_d=0.21,noise=0.002,adc_bits=16"
# compare's CSV, its first eight columns (the numbers), without the header
nums() { tail -n +2 "$1" | cut -d, -f1-8; }

# --- a campaign on the half-sine at HPGA 0.5, k 0 and 1/3; three runs that
# count at 0.5, k typed 0.333
S motion import --name hs "$MOT" >/dev/null || no "import"
S predict --motions hs --mu-d 0.21 --hpga 0.5 --k 0,1/3 --csv >p.csv || no "predict"
for s in 1 2 3; do
    S record --driver "$SIM,seed=$s" --channels "$MAP" --record-name hs --hpga 0.5 --k 0.333 \
        --rep $s >rec$s.txt 2>rec$s.err || no "record $s"
done
check 'grep -q "taken as the grid value 1/3" rec1.err'
check '[ "$(q "SELECT count(*) FROM run WHERE target_k = 1.0 / 3")" = 3 ]'
# the record summary: achieved against targets, the sliding, mu_d, counts
check 'grep -q "^  achieved   hpga_g 0\.[45][0-9]* (target 0.5, " rec1.txt'
check 'grep -q "^  sliding    peak_disp_in [0-9.]*   residual_disp_in " rec1.txt'
check 'grep -q "^  friction   mu_d_identified 0\.2" rec1.txt'
check 'grep -q "^  counts     yes, in the cell HPGA 0.5 g, k 1/3" rec1.txt'
S compare --campaign 1 --csv >before.csv || no "compare"

# --- a recorder killed, then recovered (aborted), and a run SIGINT stopped
# before its planned end (stopped): both are kept, and neither counts (the
# binary itself in the background, so that the signals reach it)
$SL --db "$DB" record --driver "$SIM,seed=4,post=30" --channels "$MAP" --record-name hs --hpga 0.5 \
    --k 1/3 --speed realtime --quiet & pid=$!
sleep 1; kill -KILL $pid; wait $pid 2>/dev/null
S recover 4 >/dev/null || no "recover"
check '[ "$(q "SELECT status FROM run WHERE run_id = 4")" = aborted ]'
$SL --db "$DB" record --driver "$SIM,seed=5,post=30" --channels "$MAP" --record-name hs --hpga 0.5 \
    --k 1/3 --speed realtime --quiet & pid=$!
sleep 1; kill -INT $pid; wait $pid; check '[ $? = 0 ]'
check '[ "$(q "SELECT status FROM run WHERE run_id = 5")" = stopped ]'
check 'q "SELECT message FROM run WHERE run_id = 5" | grep -Eq "^stopped by a signal after [0-9]+ of 3301 frames$"'
S compare --campaign 1 --csv >after.csv || no "compare after"
check '[ -s before.csv ] && [ "$(nums before.csv)" = "$(nums after.csv)" ]'
check 'tail -n +2 after.csv | grep -q "^0.5,0.333333,3,.*,2,\"aborted 1, stopped 1\","'
check 'S compare --campaign 1 | grep -q "aborted 1, stopped 1"'
# compare against the sqlite3 shell's cell_compare view, and against python
# reading the runs' CSV: the runs that count, binned by target
view=$(sqlite3 -csv "$DB" "SELECT printf('%g', hpga_g), printf('%.6f', k), n_runs,
    printf('%.6f', exp_mean_peak_disp_in), printf('%.6f', model_mean_peak_disp_in),
    printf('%g', threshold_in), printf('%.6f', exp_p), printf('%.6f', model_p)
    FROM cell_compare WHERE campaign_id = 1 ORDER BY k, hpga_g, threshold_in")
check '[ -n "$view" ] && [ "$view" = "$(nums after.csv)" ]'
S runs --csv >runs.csv
check 'python3 - runs.csv after.csv <<"PY"
import csv, sys
runs = [r for r in csv.DictReader(open(sys.argv[1])) if r["counts"] == "1"]
assert len(runs) == 3, len(runs)
pk = [float(r["peak_disp_in"]) for r in runs]
for c in csv.DictReader(open(sys.argv[2])):
    if c["k"] != "0.333333":
        continue
    t = float(c["threshold_in"])
    assert int(c["n_runs"]) == 3
    assert abs(float(c["exp_mean_peak_disp_in"]) - sum(pk) / 3) <= 5e-7, c
    assert abs(float(c["exp_p"]) - sum(p > t for p in pk) / 3) <= 5e-7, c
    assert c["campaign_id"] == "1" and float(c["mu_d"]) == 0.21, c
PY'
check '[ "$(q "SELECT group_concat(reason || \":\" || n_runs) FROM (SELECT * FROM cell_excluded ORDER BY reason)")" = "aborted:1,stopped:1" ]'

# --- targets corrected with history: a run moved to HPGA 0.4 is reduced
# again and flagged off target; --include-flagged brings it back
S runs set 3 --hpga 0.4 --why "typed wrong" >/dev/null || no "runs set"
check 'q "SELECT flags FROM reduction WHERE run_id = 3" | grep -q hpga_off_target'
check '[ "$(q "SELECT field, old_value, new_value, why FROM run_edit WHERE run_id = 3")" = "target_hpga_g|0.5|0.40000000000000002|typed wrong" ]'
S compare --campaign 1 --csv >set.csv
check 'grep -q "^0.4,0.333333,0,,,0.1,,,1,hpga off target 1," set.csv'
check 'grep -q "^0.5,0.333333,2," set.csv'
S compare --campaign 1 --csv --include-flagged >flagged.csv
check 'grep -q "^0.4,0.333333,1,[0-9.]*,,0.1," flagged.csv'
check 'S compare --campaign 1 | grep -q "1 cell of runs is not on the campaign"'
S runs set 3 --hpga 0.5 >/dev/null
check '[ "$(nums after.csv)" = "$(S compare --campaign 1 --csv | tail -n +2 | cut -d, -f1-8)" ]'
# exclude, include, and the history runs show gives
S runs exclude 2 --why "block touched the rail" >/dev/null || no "exclude"
check 'S compare --campaign 1 --csv | grep -q "^0.5,0.333333,2,.*,3,\"excluded 1, aborted 1, stopped 1\","'
S runs include 2 >/dev/null || no "include"
check '[ "$(nums after.csv)" = "$(S compare --campaign 1 --csv | tail -n +2 | cut -d, -f1-8)" ]'
S runs show 2 >show2.txt || no "runs show"
check 'grep -q "excluded_why: (none) -> block touched the rail" show2.txt'
check 'grep -q "excluded_why: block touched the rail -> (none)" show2.txt'
check 'grep -q "^channel map, as recorded:" show2.txt && grep -q "^\[channel lvdt\]" show2.txt'
check 'grep -q "processing {\"version\":3," show2.txt'
# markers: stored in inches, compared with the LVDT's residual
S runs set 1 --marker-left-in 99 --marker-right-in 99 >/dev/null || no "markers"
check 'q "SELECT flags FROM reduction WHERE run_id = 1" | grep -q markers_disagree'
check 'S runs show 1 | grep -q "compared with the LVDT.s residual, [0-9.]* in: they disagree"'
S runs set 1 --clear-markers >/dev/null || no "clear markers"
check '[ "$(q "SELECT marker_left_m IS NULL AND marker_right_m IS NULL FROM run WHERE run_id = 1")" = 1 ]'
check '! q "SELECT flags FROM reduction WHERE run_id = 1" | grep -q markers_disagree'
expect 2 "--clear-markers with a marker's reading" S runs set 1 --clear-markers --marker-left-in 1
expect 1 "no run 99" S runs set 99 --label x
expect 2 "--why TEXT is required" S runs exclude 1
# delete: only a failed or aborted run, its file only with --files
expect 1 "only a failed or aborted run can be deleted" S runs delete 1
f4=$(q "SELECT file_path FROM run WHERE run_id = 4")
S runs delete 4 >/dev/null || no "delete"
check '[ "$(q "SELECT count(*) FROM run WHERE run_id = 4")" = 0 ] && [ -e "$f4" ]'
check '[ "$(q "SELECT field, old_value FROM run_edit WHERE run_id = 4")" = "deleted|aborted" ]'
check '[ -z "$(q "PRAGMA foreign_key_check")" ]'

# a change reduces the run again with the processing it had (a low-pass kept)
S reduce 1 --lowpass 20 >/dev/null || no "reduce --lowpass"
S runs set 1 --marker-left-in 7 >/dev/null || no "marker after a low-pass"
check '[ "$(q "SELECT json_extract(processing, '"'"'$.lowpass.cutoff_hz'"'"') FROM reduction WHERE run_id = 1")" = 20 ]'
S runs set 1 --clear-markers >/dev/null && S reduce 1 >/dev/null

# --- a table peak no table gives: the first run's counts read through a map
# ten times too large (sox keeps the samples, not shakelab's chunks)
sox "$(q "SELECT file_path FROM run WHERE run_id = 1")" plain.wav
sed 's/^scale = 0.0001$/scale = 0.001/' "$MAP" >big.ini
S record --driver replay:plain.wav --channels big.ini --hpga 0.5 --k 1/3 >big.txt || no "big record"
big=$(q "SELECT max(run_id) FROM run")
check 'grep -q "flag       hpga_implausible: the table.s peak is above 2.5 g" big.txt'
check 'grep -q "^  counts     no: hpga implausible" big.txt'
S runs exclude "$big" --why "the map was wrong" >/dev/null

# --- runs belong to a surface
S record --driver "$SIM,seed=6" --channels "$MAP" --record-name hs --hpga 0.5 --k 1/3 \
    --surface steel --quiet || no "record on steel"
check '[ "$(q "SELECT s.name FROM run r JOIN surface s USING (surface_id) WHERE run_id = (SELECT max(run_id) FROM run)")" = steel ]'
S compare --campaign 1 --csv >all.csv 2>all.err
check 'grep -q "^0.5,0.333333,4," all.csv && grep -q "the runs of 2 surfaces are counted together" all.err'
check 'S compare --campaign 1 --surface steel --csv | grep -q "^0.5,0.333333,1,"'
check 'S compare --campaign 1 --surface default --csv | grep -q "^0.5,0.333333,3,"'

# --- the demo never mixes into a lab's store
expect 1 "Give it a store of its own: shakelab --db demo.db demo" S demo
check '[ "$(q "SELECT count(*) FROM run")" = 6 ]'

# --- campaigns read back, never solved again
S campaigns >camps.txt || no "campaigns"
check '[ "$(awk '"'"'$1 == 1 && $3 == "hs" && $4 == 1'"'"' camps.txt | wc -l)" = 1 ]'
check '[ "$(S campaigns show 1 --csv)" = "$(cat p.csv)" ]'
check '[ "$(q "SELECT count(*) FROM campaign")" = 1 ]'
expect 1 "no campaign 'nope'" S campaigns show nope
check 'S campaigns --csv | head -1 | grep -qx "campaign_id,name,motion_set,n_motions,mu_d_source,mu_d,hpga_g,k,n_cells,created_at"'

# --- one vocabulary
check 'head -1 runs.csv | grep -q "^run_id,label,record_name,target_hpga_g,target_k,rep,status,frames,file,hpga_g,vpga_g,k,peak_disp_in,"'
check 'S runs | head -1 | grep -q "target_hpga_g target_k rep status  *hpga_g  *k peak_in counts"'
check '! S runs | grep -q k_got'
check 'head -1 p.csv | grep -qx "hpga_g,k,mu_d,n_motions,mean_peak_disp_in,mean_acc_at_peak_g,threshold_in,p_exceed,se_mean_peak_disp_in,se_p,p05_peak_disp_in,p95_peak_disp_in"'
check 'head -1 after.csv | grep -q ",n_excluded,excluded,exp_mean_acc_at_peak_g,model_mean_acc_at_peak_g,n_motions,campaign_id,mu_d,se_mean_peak_disp_in,se_p,model_p05_peak_disp_in,model_p95_peak_disp_in$"'
# the sim address reads numbers as the command line does, and --hpga/--k
# fill in what it leaves out; a disagreement is a usage error
S record --driver "$SIM,seed=7,hpga=0.5,k=1/3" --channels "$MAP" --record-name hs --quiet ||
    no "sim k=1/3"
check '[ "$(q "SELECT target_hpga_g, target_k = 1.0 / 3 FROM run ORDER BY run_id DESC LIMIT 1")" = "0.5|1" ]'
expect 2 "the sim address gives hpga=0.6 but --hpga is 0.5" \
    S record --driver "$SIM,hpga=0.6" --channels "$MAP" --hpga 0.5
expect 2 "the sim address's k= is not a number" S record --driver "$SIM,k=1/0" --channels "$MAP" --hpga 0.5
printf '0\n0.1\n0\n' >vals.txt
expect 1 "dt=S in a sim address" S record --driver "sim:motion=vals.txt,mu_d=0.2" \
    --channels "$MAP" --hpga 0.5

# --- an HPGA no shaking table gives (m/s² typed as g)
expect 2 "3.92 g is above 2.5 g" S record --driver "$SIM" --channels "$MAP" --hpga 3.92
expect 2 "(0.4 g)?" S predict --motions hs --mu-d 0.2 --hpga 3.92
expect 2 "was it m/s²" $SL slide "$MOT" --mu-d 0.2 --hpga 3.92
check '$SL slide "$MOT" --mu-d 0.2 --hpga 3.92 --high-g --csv >/dev/null'
awk 'NR > 4 { for (i = 1; i <= NF; i++) print $i * 9.80665 }' "$MOT" >ms2.txt
expect 2 "the record's peak: 4.9" $SL slide ms2.txt --dt 0.01 --mu-d 0.2

# --- runs show --csv: the time series in g and in; the reduction's HPGA is
# the table channel's peak about its pre-event mean
S runs show 1 --csv >ts.csv || no "runs show --csv"
check 'head -1 ts.csv | grep -qx "time_s,table_h_g,table_v_g,block_h_g,lvdt_in"'
pre=$(q "SELECT pre_event_s FROM reduction WHERE run_id = 1")
hg=$(q "SELECT printf('%.9f', hpga_ms2 / 9.80665) FROM reduction WHERE run_id = 1")
check 'python3 - ts.csv "$pre" "$hg" <<"PY"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
n = round(float(sys.argv[2]) * 100)
x = [float(r["table_h_g"]) for r in rows]
off = sum(x[:n]) / n
peak = max(abs(v - off) for v in x)
assert abs(peak - float(sys.argv[3])) <= 1e-7, (peak, sys.argv[3])
assert rows[100]["time_s"] == "1.000000"
PY'

# --- what a terminal shows fits 100 columns, and never says nan
# (runs show is not a table: a path or an address is as long as it is)
for out in "runs" "compare --campaign 1" "campaigns" "compare --campaign 1 --fits"; do
    S $out >w.txt 2>/dev/null
    wid=$(awk '{ if (length($0) > m) m = length($0) } END { print m + 0 }' w.txt)
    echo "test_runs: shakelab $out: $wid columns"
    check '[ "$wid" -le 100 ] && [ "$wid" -gt 20 ]'
    check '! grep -qi "nan" w.txt'
done
S compare --campaign 1 --fits --csv >fits.csv
check '! grep -qi nan fits.csv && grep -q ",all_exceed,,,,,,,,$" fits.csv'   # all slide beyond 3 in at 0.5 g
check 'S compare --campaign 1 --fits | grep -q "none beyond the threshold: theta above 0.5 g\|all beyond the threshold: theta below 0.5 g"'

# mu_d identified against the surface's friction tests (issue 13, item 8):
# their ratio, as python recomputes it from a tilt test of 16.7 degrees
S friction add tilt --angle 16.7 >/dev/null || no "friction add"
S runs --csv >mr.csv
check 'python3 - mr.csv <<"PY"
import csv, math, sys
want = 0.7 * math.tan(math.radians(16.7))
rows = [r for r in csv.DictReader(open(sys.argv[1])) if r["surface"] == "default" and r["mu_d_identified"]]
assert rows
for r in rows:
    assert abs(float(r["mu_d_vs_friction"]) - float(r["mu_d_identified"]) / want) <= 1e-5, r
assert all(r["mu_d_vs_friction"] == "" for r in csv.DictReader(open(sys.argv[1])) if r["surface"] == "steel")
PY'

# --campaign names a campaign where one is made, and chooses it where one is
S predict --motions hs --mu-d 0.3 --hpga 0.5 --k 1/3 --campaign named >/dev/null || no "predict --campaign"
check 'S campaigns --csv | grep -q "^2,named,hs,1,value,"'
check 'S compare --campaign named --csv | tail -1 | grep -q ",2,0.3,[0-9.]*,[0-9.]*,[0-9.]*,[0-9.]*$"'

finish test_runs
