#!/usr/bin/env bash
# test_export.sh — `shakelab export`, read back by tools that are not
# shakelab: Python's csv and json modules, Python's soundfile (libsndfile)
# for the samples of the run files themselves, the sqlite3 shell for the
# store, h5dump and h5py (Debian's hdf5-tools, python3-h5py) for HDF5.
# Then what a lab would do wrong: an export onto a folder that holds files,
# a format that does not exist, a run whose file is gone (the export fails
# naming it, and leaves nothing).
# usage: test_export.sh SHAKELAB   (env SHAKELAB_SOURCE)
SL=$(realpath "$1")
SRC=${SHAKELAB_SOURCE:?}
. "$(dirname "$0")/lib.sh"
DB=$T/e.db
q() { sqlite3 -batch -noheader "$DB" "$1"; }
PY=python3
$PY -c "import soundfile, h5py" 2>/dev/null || PY=/usr/bin/python3

# a store: friction tests, a small campaign, three runs (one stopped short
# of nothing: all complete), the third without its quick look
python3 - <<"P"
import math
with open("motion.txt", "w") as f:
    for i in range(1500):
        t = i * 0.01
        w = math.sin(math.pi * (t - 1) / 13) if 1 <= t <= 14 else 0.0
        f.write("%.9f\n" % (w * (math.sin(2 * math.pi * 1.3 * t) + 0.5 * math.sin(2 * math.pi * 3.1 * t))))
P
cp "$SRC/fixtures/rig.ini" map.ini
for f in 30.2 29.8 30.1; do $SL --db "$DB" friction add pull --force $f --normal 100 >/dev/null || no "friction"; done
$SL --db "$DB" motion generate --name m --count 6 --duration 4 --seed 7 >/dev/null || no "generate"
$SL --db "$DB" predict --motions m --mu-d friction --hpga 0.3:0.5:0.1 --k 0,1/3 >/dev/null || no "predict"
for r in 1 2 3; do
    h=$(awk -v r=$r 'BEGIN { print 0.3 + 0.1 * r }')
    extra=(); [ $r = 1 ] && extra=(--label "$(printf 'the "first" \\ run\ttabbed')"); [ $r = 3 ] && extra=(--no-quicklook)
    $SL --db "$DB" record --quiet "${extra[@]}" --record-name tones --hpga "$h" --k 1/3 \
        --rep 1 --channels map.ini --out runs \
        --driver "sim:motion=motion.txt,dt=0.01,hpga=$h,k=0.333333333,mu_s=0.3,mu_d=0.21,noise=0.002,seed=$r,adc_bits=16" 2>/dev/null ||
        no "record $r"
done
check '[ "$(q "SELECT count(*) FROM run WHERE status = '"'complete'"'")" = 3 ]'

# --- csv: the samples against soundfile's, the sidecars against the store
$SL --db "$DB" export --format csv out-csv >csv.txt || no "export csv"
check 'grep -q "^exported 3 runs (.*) as csv into out-csv: 7 files$" csv.txt && [ ! -e out-csv.part-* ]'
check '$PY - "$DB" out-csv <<'"'"'P'"'"'
import csv, json, math, os, sqlite3, sys
import soundfile
db, out = sys.argv[1], sys.argv[2]
c = sqlite3.connect(db)
idx = json.load(open(os.path.join(out, "export.json")))
assert idx["format"] == "shakelab export csv 1" and [r["run_id"] for r in idx["runs"]] == [1, 2, 3], idx
G, IN = 9.80665, 0.0254
for run, path, frames, rate, sha in c.execute("SELECT run_id, file_path, frames, rate_hz, sha256 FROM run ORDER BY run_id"):
    stem = "run-%06d" % run
    rows = list(csv.reader(open(os.path.join(out, stem + ".csv"))))
    chans = list(c.execute("SELECT idx, name, role, unit, scale, offset FROM channel WHERE run_id = ? ORDER BY idx", (run,)))
    want = ["time_s"] + ["%s_%s" % (n, "in" if role == "lvdt" else "g") for _, n, role, _, _, _ in chans]
    assert rows[0] == want and len(rows) == frames + 1, (rows[0], want, len(rows), frames)
    # the samples: libsndfile reads the counts, the map converts them
    f = soundfile.SoundFile(os.path.join(os.path.dirname(db), path))
    x = f.read(dtype="int16")
    for i in (0, 1, frames // 2, frames - 1):
        assert abs(float(rows[1 + i][0]) - i / rate) <= 1e-6, (run, i, rows[1 + i][0])
        for k, (ci, n, role, unit, scale, off) in enumerate(chans):
            v = off + scale * int(x[i][ci])  # in the map unit: g, or in for the LVDT
            got = float(rows[1 + i][1 + k])
            assert abs(got - v) <= 1e-8 * max(1, abs(v)), (run, i, n, got, v)
    s = json.load(open(os.path.join(out, stem + ".json")))
    r = c.execute("SELECT hpga_ms2, k, peak_disp_m, residual_disp_m, mu_d_identified, flags FROM reduction WHERE run_id = ?", (run,)).fetchone()
    red = s["reduction"]
    assert s["format"] == "shakelab run 1" and s["run"]["run_id"] == run and s["run"]["sha256"] == sha, s["run"]
    assert s["run"]["label"] == c.execute("SELECT coalesce(label, ?) FROM run WHERE run_id = ?", ("", run)).fetchone()[0], s["run"]
    assert abs(red["hpga_g"] - r[0] / G) <= 1e-12 * red["hpga_g"] and abs(red["k"] - r[1]) <= 1e-15, (red, r)
    assert abs(red["peak_disp_in"] - r[2] / IN) <= 1e-12 * red["peak_disp_in"], (red, r)
    assert abs(red["residual_disp_in"] - r[3] / IN) <= 1e-12 * max(1, abs(red["residual_disp_in"])), (red, r)
    assert red["mu_d_identified"] == r[4], (red, r)
    assert [f["flag"] for f in s["flags"]] == ([x for x in r[5].split(",")] if r[5] else []), (s["flags"], r[5])
    assert all(f["meaning"] and "does not know" not in f["meaning"] for f in s["flags"]), s["flags"]
    assert [(ch["name"], ch["role"], ch["unit"], ch["scale"], ch["offset"]) for ch in s["channels"]] == [(n, role, unit, scale, off) for _, n, role, unit, scale, off in chans]
    m = c.execute("SELECT peak_disp_m, mu_d FROM run_model WHERE run_id = ? AND mu_source = ?", (run, "identified")).fetchone()
    assert abs(s["model"]["identified"]["peak_disp_in"] - m[0] / IN) <= 1e-12 * m[0] / IN and s["model"]["identified"]["mu_d"] == m[1], s["model"]
    cnt = c.execute("SELECT hard_reason IS NULL AND flag_reason IS NULL FROM run_count WHERE run_id = ?", (run,)).fetchone()[0]
    assert s["counts"] == bool(cnt), (s["counts"], cnt)
P'

# --- hdf5: h5dump and h5py read it; the channels equal the CSV's, the
# reductions table the store's
$SL --db "$DB" export --format hdf5 out.h5 >h5.txt || no "export hdf5"
check 'grep -q "^exported 3 runs .* as hdf5 into out.h5: 1 files$" h5.txt && [ -s out.h5 ]'
if command -v h5dump >/dev/null; then
    h5dump -H out.h5 >h5dump.txt 2>&1 || no "h5dump -H"
    check 'grep -q "GROUP \"/\"" h5dump.txt && grep -q "GROUP \"runs\"" h5dump.txt && grep -q "GROUP \"run-000003\"" h5dump.txt && grep -q "DATASET \"reductions\"" h5dump.txt'
    check '[ "$(grep -c "DATASET \"table_h\"" h5dump.txt)" = 3 ]'
    h5dump -a /runs/run-000001/lvdt/unit out.h5 >unit.txt 2>&1
    check 'grep -q "\"in\"" unit.txt'
else
    no "h5dump is not installed (hdf5-tools)"
fi
check '$PY - "$DB" out.h5 out-csv <<'"'"'P'"'"'
import csv, os, sqlite3, sys
import h5py
c = sqlite3.connect(sys.argv[1])
f = h5py.File(sys.argv[2], "r")
assert f.attrs["format"] == "shakelab export hdf5 1"
assert sorted(f["runs"].keys()) == ["run-000001", "run-000002", "run-000003"], list(f["runs"].keys())
for run in (1, 2, 3):
    g = f["runs"]["run-%06d" % run]
    assert g.attrs["run_id"] == run and g.attrs["sha256"] == c.execute("SELECT sha256 FROM run WHERE run_id = ?", (run,)).fetchone()[0]
    rows = list(csv.reader(open(os.path.join(sys.argv[3], "run-%06d.csv" % run))))
    for k, col in enumerate(rows[0][1:]):
        name, unit = col.rsplit("_", 1)
        d = g[name]
        assert d.attrs["unit"] == unit and d.shape == (len(rows) - 1,), (name, d.attrs["unit"], d.shape)
        sc, off, role = c.execute("SELECT scale, offset, role FROM channel WHERE run_id = ? AND name = ?", (run, name)).fetchone()
        assert d.attrs["scale"] == sc and d.attrs["offset"] == off and d.attrs["role"] == role
        for i in (0, 7, len(rows) - 2):
            v = float(rows[1 + i][1 + k])
            assert abs(d[i] - v) <= 1e-8 * max(1, abs(v)), (run, name, i, d[i], v)
t = f["reductions"][:]
want = list(c.execute("SELECT run_id, hpga_ms2 / 9.80665, peak_disp_m / 0.0254, mu_d_identified FROM reduction ORDER BY run_id"))
assert len(t) == 3 and [int(x) for x in t["run_id"]] == [w[0] for w in want], t
for row, w in zip(t, want):
    assert abs(row["hpga_g"] - w[1]) <= 1e-12 * w[1] and abs(row["peak_disp_in"] - w[2]) <= 1e-12 * w[2] and row["mu_d_identified"] == w[3], (row, w)
    flags = row["flags"].decode() if isinstance(row["flags"], bytes) else row["flags"]
    assert flags == c.execute("SELECT flags FROM reduction WHERE run_id = ?", (int(row["run_id"]),)).fetchone()[0]
P'

# --- designsafe: the layout, the run files as recorded, every column of
# every CSV in the data dictionary, the report
$SL --db "$DB" export --format designsafe out-ds >ds.txt || no "export designsafe"
check '[ -d out-ds/experiment ] && [ -d out-ds/model_configuration ] && [ -d out-ds/sensor_information ] && [ -d out-ds/events ] && [ -d out-ds/analysis ]'
check '[ -s out-ds/analysis/report.html ] && [ -s out-ds/README.txt ]'
for r in 1 2 3; do
    s=run-00000$r
    check '[ "$(sha256sum <out-ds/events/$s/$s.wav | cut -d" " -f1)" = "$(q "SELECT sha256 FROM run WHERE run_id = $r")" ]'
    check 'cmp -s out-ds/events/$s/$s.csv out-csv/$s.csv'
done
check '[ -s out-ds/events/run-000001/run-000001.html ] && [ ! -e out-ds/events/run-000003/run-000003.html ]'
check '$PY - out-ds "$DB" <<'"'"'P'"'"'
import csv, glob, json, os, sqlite3, sys
out, db = sys.argv[1], sys.argv[2]
c = sqlite3.connect(db)
d = list(csv.DictReader(open(os.path.join(out, "data_dictionary.csv"))))
have = {(r["file"], r["column"]) for r in d}
assert all(r["description"] for r in d), [r for r in d if not r["description"]][:3]
n = 0
for path in glob.glob(os.path.join(out, "**", "*.csv"), recursive=True):
    rel = os.path.relpath(path, out)
    if rel == "data_dictionary.csv":
        continue
    head = next(csv.reader(open(path)))
    if rel.startswith("events/run-"):
        rel, head = "events/run-NNNNNN/run-NNNNNN.csv", ["time_s"] + ["NAME_" + h.rsplit("_", 1)[1] for h in head[1:]]
    for col in head:
        assert (rel, col) in have, (rel, col)
        n += 1
# the tables as the store holds them: as many rows, the same values
for rel, table in (("analysis/cell_compare.csv", "cell_compare"), ("events/run.csv", "run"), ("sensor_information/channel.csv", "channel"), ("model_configuration/friction_test.csv", "friction_test")):
    rows = list(csv.reader(open(os.path.join(out, rel))))
    assert len(rows) - 1 == c.execute("SELECT count(*) FROM " + table).fetchone()[0], (rel, len(rows))
rows = list(csv.DictReader(open(os.path.join(out, "events/reduction.csv"))))
for r in rows:
    h = c.execute("SELECT hpga_ms2 FROM reduction WHERE run_id = ?", (int(r["run_id"]),)).fetchone()[0]
    assert float(r["hpga_ms2"]) == h, (r["hpga_ms2"], h)  # 17 digits: the same double
idx = json.load(open(os.path.join(out, "export.json")))
assert idx["format"] == "shakelab export designsafe 1" and "report_not_written" not in idx, idx
print("test_export: designsafe: %d columns, every one in the data dictionary" % n)
P'

# --- what a lab would do wrong
expect 1 "out-csv: exists and is not an empty folder" $SL --db "$DB" export --format csv out-csv
check '[ "$(ls out-csv | wc -l)" = 7 ]'
mkdir empty && $SL --db "$DB" export --format csv empty >/dev/null || no "export into an empty folder"
check '[ "$(ls empty | wc -l)" = 7 ]'
expect 2 "--format xls: not csv, designsafe or hdf5" $SL --db "$DB" export --format xls x
expect 2 "--format csv|designsafe|hdf5 is required" $SL --db "$DB" export x
expect 2 "give the FILE to write" $SL --db "$DB" export --format hdf5
expect 1 "out-csv: is a folder" $SL --db "$DB" export --format hdf5 out-csv
f2=$(q "SELECT file_path FROM run WHERE run_id = 2")
mv "$f2" gone.wav
expect 1 "$f2" $SL --db "$DB" export --format csv lost
check '[ ! -e lost ] && [ -z "$(ls -d lost.part-* 2>/dev/null)" ]'
expect 1 "$f2" $SL --db "$DB" export --format hdf5 lost.h5
check '[ ! -e lost.h5 ] && [ -z "$(ls lost.h5.part-* 2>/dev/null)" ]'
mv gone.wav "$f2"
finish test_export
