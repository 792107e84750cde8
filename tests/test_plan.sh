#!/usr/bin/env bash
# test_plan.sh — run plans (issue 15, item 1 and 8): made from a cross
# product or Table 3.1's counts, imported and exported as CSV (python's csv
# module reads what shakelab writes), and bad plans refused with their line,
# nothing stored.
# usage: test_plan.sh SHAKELAB   (env SHAKELAB_SOURCE, SHAKELAB_SHARED)
SL=$(realpath "$1")
SRC=${SHAKELAB_SOURCE:?}
. "$(dirname "$0")/lib.sh"
DB=$T/p.db
q() { sqlite3 -batch -noheader "$DB" "$1"; }
# the records: five generated motions in one set, and a half-sine alone
$SL --db "$DB" motion generate --name five --count 5 --duration 4 --seed 3 >/dev/null ||
    no "generate five"
$SL --db "$DB" motion import --name hs "$SRC/fixtures/halfsine-0.5g-0.5s.at2" >/dev/null ||
    no "import hs"
M1=$(q "SELECT name FROM motion WHERE idx = 0 AND set_id = 1")

# --- Table 3.1's plan: its counts over the five records in turn
$SL --db "$DB" plan create --name t31 --records five --counts "$SRC/fixtures/plan-table-3.1.csv" \
    >made.txt || no "plan create --counts"
check 'grep -qx "plan t31: 228 runs, 20 cells, 5 records" made.txt'
$SL --db "$DB" plan export t31 >t31.csv || no "plan export"
check 'python3 - t31.csv "$SRC/fixtures/plan-table-3.1.csv" <<"PY"
import csv, sys
from collections import Counter
from fractions import Fraction
rows = list(csv.DictReader(open(sys.argv[1], newline="")))
assert list(rows[0]) == ["record", "hpga_g", "k", "rep"], rows[0]
got = Counter((Fraction(r["hpga_g"]), Fraction(r["k"])) for r in rows)
want = {(Fraction(r["hpga_g"]), Fraction(r["k"])): int(r["runs"]) for r in csv.DictReader(open(sys.argv[2]))}
assert dict(got) == want, (got, want)
# the records in turn: each cell of 13 gives records 1-3 three reps, 4-5 two
reps = Counter((r["record"], r["hpga_g"], r["k"]) for r in rows)
assert sorted(Counter(v for (_, h, k), v in reps.items() if h == "0.5" and k == "0").elements()) == [2, 2, 3, 3, 3], reps
assert len(set(r["record"] for r in rows)) == 5 and all(r["record"].startswith("five/") for r in rows)
PY'
# the fixture is the report's Table 3.1, cell by cell
P=${SHAKELAB_SHARED:-/nonexistent}/paper/experimental_runs.csv
if [ -r "$P" ]; then
    check 'python3 - "$P" "$SRC/fixtures/plan-table-3.1.csv" <<"PY"
import csv, sys
paper = {(r["hpga"], r["k"]): r["n_runs"] for r in csv.DictReader(open(sys.argv[1])) if r["k"] != "TOTAL"}
fix = {(r["hpga_g"], r["k"]): r["runs"] for r in csv.DictReader(open(sys.argv[2]))}
assert paper == fix and sum(map(int, fix.values())) == 228, (paper, fix)
PY'
else
    echo "test_plan: no ../shared, the fixture is not checked against the report's table"
fi

# --- the cross product, exported and imported again to the same CSV, notes kept
$SL --db "$DB" plan create --name x --records "hs,five/$M1" --hpga 0.3,0.5 --k 0,1/3 --reps 2 \
    >x.txt || no "plan create"
check 'grep -qx "plan x: 16 runs, 4 cells, 2 records" x.txt'
$SL --db "$DB" plan export x >x.csv || no "export x"
# (each cell: the records in turn, each twice)
check '[ "$(sed -n 2p x.csv)" = "hs,0.3,0,1" ] && [ "$(sed -n 5p x.csv)" = "five/$M1,0.3,0,2" ] && [ "$(sed -n 7p x.csv)" = "five/$M1,0.3,1/3,1" ]'
python3 - x.csv >xn.csv <<'PY'
import csv, sys
rows = list(csv.reader(open(sys.argv[1], newline="")))
w = csv.writer(sys.stdout, lineterminator="\n")
w.writerow(["operator"] + rows[0] + ["note, with \"quotes\""])
for i, r in enumerate(rows[1:]):
    w.writerow(["ab" if i % 2 else "cd"] + r + ["line\ntwo" if i == 3 else ""])
PY
$SL --db "$DB" plan import --name xn xn.csv >/dev/null || no "import with notes"
$SL --db "$DB" plan export xn >xn2.csv || no "export xn"
check 'python3 - xn.csv xn2.csv <<"PY"
import csv, sys
a = list(csv.DictReader(open(sys.argv[1], newline="")))
b = list(csv.DictReader(open(sys.argv[2], newline="")))
assert a == b, (a[:2], b[:2])
assert b[3]["note, with \"quotes\""] == "line\ntwo"
PY'
check '$SL --db "$DB" plan list --csv | python3 -c "
import csv, sys
r = list(csv.DictReader(sys.stdin))
assert [(x[\"name\"], x[\"runs\"], x[\"cells\"], x[\"records\"]) for x in r] == [(\"t31\", \"228\", \"20\", \"5\"), (\"x\", \"16\", \"4\", \"2\"), (\"xn\", \"16\", \"4\", \"2\")], r
"'

# --- bad plans: each refused with its file and line, exit 2, nothing stored
n0=$(q "SELECT count(*) FROM plan_run")
bad() { # bad NAME MESSAGE ROW...: a plan of the rows below a header refused
    local name=$1 msg=$2; shift 2
    { echo "record,hpga_g,k,rep"; printf '%s\n' "$@"; } >"$name.csv"
    expect 2 "$msg" $SL --db "$DB" plan import --name "$name" "$name.csv"
}
bad b1 "b1.csv:3: record 'nowhere': no stored motion set 'nowhere'" "hs,0.3,0,1" "nowhere,0.3,0,1"
bad b2 "b2.csv:2: record 'five': set 'five' holds 5 motions: name one as five/MOTION" "five,0.3,0,1"
bad b3 "b3.csv:2: record 'five/none': set 'five' has no motion 'none'" "five/none,0.3,0,1"
bad b4 "b4.csv:3: the HPGA must be above 0 (got 0)" "hs,0.3,0,1" "hs,0,0,1"
bad b5 "b5.csv:2: k 12 is outside (-10, 10)" "hs,0.3,12,1"
# (the half-sine is upward only: a k of -2 at 0.7 g takes 1.4 g off the 1 g)
bad b6 "b6.csv:2: k -2 at HPGA 0.7 g lifts the block off the floor: the vertical reaches -1.4 g" "hs,0.7,-2,1"
bad b7 "b7.csv:2: rep must be a whole number from 1 (got 0)" "hs,0.3,0,0"
bad b8 "b8.csv:4: the planned run repeats line 2 (hs, 0.3 g, k 0.333333, rep 1)" \
    "hs,0.3,1/3,1" "hs,0.5,0,1" "hs,0.3,0.333333333333333333,1"
bad b9 "b9.csv:2: k 'x' is not a number" "hs,0.3,x,1"
bad b10 "b10.csv:2: 3 fields, the header has 4" "hs,0.3,0"
printf 'record,hpga_g,rep\nhs,0.3,1\n' >b11.csv
expect 2 "b11.csv:1: no column 'k'" $SL --db "$DB" plan import --name b11 b11.csv
printf 'record,hpga_g,k,rep\n"hs,0.3,0,1\n' >b12.csv
expect 2 "b12.csv:2: a quoted field is not closed" $SL --db "$DB" plan import --name b12 b12.csv
expect 2 "a plan 'x' exists already" $SL --db "$DB" plan import --name x x.csv
expect 2 "lifts the block off the floor" $SL --db "$DB" plan create --name c2 --records hs \
    --hpga 0.7 --k -2 --reps 1
expect 2 "--records: no stored motion set 'nope'" $SL --db "$DB" plan create --name c3 \
    --records nope --hpga 0.3 --k 0 --reps 1
expect 2 "give --hpga, --k and --reps, or --counts FILE.csv" $SL --db "$DB" plan create \
    --name c4 --records hs
expect 1 "no plan 'nothing'" $SL --db "$DB" plan export nothing
check '[ "$(q "SELECT count(*) FROM plan_run")" = "$n0" ] && [ "$(q "SELECT count(*) FROM plan")" = 3 ]'

# --- runs linked to their plan (item 2, 3): --next takes the next planned
# run without an accepted run, --plan-run a given one; the store links
# each attempt; status counts them per cell against python's own count
$SL --db "$DB" plan create --name p --records hs --hpga 0.5,0.6 --k 0,1/4 --reps 1 >/dev/null ||
    no "plan p"
MAP=$SRC/fixtures/rig.ini
HSIM="sim:motion=$SRC/fixtures/halfsine-0.5g-0.5s.at2,mu_d=0.2,noise=0.002"
for i in 1 2 3; do
    $SL --db "$DB" record --out runs --channels "$MAP" --driver "$HSIM" --plan p --next >rec$i.txt ||
        no "record --plan p --next ($i)"
done
check 'grep -q "^planned run [0-9]* of plan p: hs, 0.6 g, k 0, rep 1 (attempt 1)" rec3.txt'
check '[ "$(q "SELECT group_concat(r.record_name || \" \" || r.target_hpga_g || \" \" || r.target_k || \" \" || r.rep, \";\") FROM run r JOIN plan_run p USING (plan_run_id) WHERE p.plan_id = (SELECT plan_id FROM plan WHERE name = \"p\")")" = "hs 0.5 0.0 1;hs 0.5 0.25 1;hs 0.6 0.0 1" ]'
# runs shows the planned run each is an attempt at
L1=$(q "SELECT run_id || ',' || plan_run_id FROM run WHERE plan_run_id IS NOT NULL ORDER BY run_id LIMIT 1")
check '$SL --db "$DB" runs --csv | python3 -c "
import csv, sys
r = {x[\"run_id\"]: x for x in csv.DictReader(sys.stdin)}[\"${L1%%,*}\"]
assert r[\"plan\"] == \"p\" and r[\"plan_run_id\"] == \"${L1#*,}\", r
"'
check '$SL --db "$DB" runs show "${L1%%,*}" | grep -q "^  planned run   ${L1#*,} of plan p$"'
# the fourth planned run (0.6 g, k 1/4) attempted with the first run's file:
# 0.5 g achieved, off target, so not accepted: to repeat, and flagged
PR4=$(q "SELECT plan_run_id FROM plan_run WHERE plan_id = (SELECT plan_id FROM plan WHERE name = 'p') AND idx = 3")
F1=$(q "SELECT file_path FROM run WHERE plan_run_id IS NOT NULL ORDER BY run_id LIMIT 1")
$SL --db "$DB" record --quiet --out runs --driver "replay:$F1" --plan-run "$PR4" ||
    no "record --plan-run"
# a planned run of a multi-motion set (SET/MOTION) is an input the
# reduction's spectrum check finds: the stored motion the plan names
PRX=$(q "SELECT plan_run_id FROM plan_run WHERE plan_id = (SELECT plan_id FROM plan WHERE name = 'x') AND record LIKE 'five/%' ORDER BY idx LIMIT 1")
$SL --db "$DB" record --quiet --out runs --driver "replay:$F1" --plan-run "$PRX" ||
    no "record a five/ planned run"
check '[ "$(q "SELECT spectrum_input FROM reduction WHERE run_id = (SELECT max(run_id) FROM run)")" = "the stored motion '"'five/$M1'"'" ] && [ -n "$(q "SELECT spectrum_ratio_mean FROM reduction WHERE run_id = (SELECT max(run_id) FROM run)")" ]'
$SL --db "$DB" plan status p --csv >st.csv || no "plan status --csv"
$SL --db "$DB" runs --csv >runs.csv || no "runs --csv"
check 'python3 - st.csv runs.csv <<"PY"
import csv, sys
st = {(r["record"], float(r["hpga_g"]), float(r["k"])): r for r in csv.DictReader(open(sys.argv[1]))}
runs = [r for r in csv.DictReader(open(sys.argv[2])) if r["record_name"] == "hs"]
assert len(st) == 4 and len(runs) == 4, (st, runs)
for key, r in st.items():
    mine = [x for x in runs if float(x["target_hpga_g"]) == key[1] and float(x["target_k"]) == key[2]]
    ok = [x for x in mine if x["counts"] == "1"]
    assert int(r["planned"]) == 1 and int(r["recorded"]) == len(mine) and int(r["accepted"]) == len(ok), (r, mine)
    if ok:
        h = sum(float(x["hpga_g"]) for x in ok) / len(ok)
        assert abs(float(r["hpga_achieved_g"]) - h) < 1e-6 and abs(float(r["hpga_deviation"]) - (h / key[1] - 1)) < 1e-6, r
r = st[("hs", 0.6, 0.25)]
assert (r["recorded"], r["accepted"], r["flagged"], r["to_repeat"], r["hpga_achieved_g"]) == ("1", "0", "1", "1", ""), r
PY'
$SL --db "$DB" plan status p >st.txt || no "plan status"
check 'grep -q "^repeat planned run $PR4 (hs, 0.6 g, k 1/4, rep 1): run [0-9]* hpga off target, flags hpga_off_target" st.txt && grep -qx "0 of 4 planned runs not yet recorded" st.txt'
check '$SL --db "$DB" plan next p | grep -q "^planned run $PR4: hs, 0.6 g, k 1/4, rep 1 (attempt 2)"'
# the repeat, through the sim at the plan's targets: accepted, the plan complete
$SL --db "$DB" record --quiet --out runs --channels "$MAP" --driver "$HSIM" --plan p --next ||
    no "the repeat"
check '[ "$(q "SELECT count(*) FROM plan_run_status WHERE plan_id = (SELECT plan_id FROM plan WHERE name = \"p\") AND accepted_run_id IS NOT NULL")" = 4 ]'
expect 1 "plan p is complete: every planned run has an accepted run" $SL --db "$DB" plan next p
expect 1 "plan p is complete" $SL --db "$DB" record --out runs --channels "$MAP" --driver "$HSIM" \
    --plan p --next
expect 2 "--plan P goes with --next" $SL --db "$DB" record --channels "$MAP" --driver "$HSIM" --plan p
expect 2 "give none of them" $SL --db "$DB" record --channels "$MAP" --driver "$HSIM" \
    --plan-run "$PR4" --hpga 0.5
expect 2 "--plan-run 999999: no such planned run" $SL --db "$DB" record --channels "$MAP" \
    --driver "$HSIM" --plan-run 999999
expect 2 "--plan: no plan 'nope'" $SL --db "$DB" record --channels "$MAP" --driver "$HSIM" \
    --plan nope --next

finish test_plan
