#!/usr/bin/env bash
# test_quicklook.sh — a run's quick look (lab/quicklook.h), read as a lab
# reads it: `record` writes it beside the run file, `runs show N --html`
# writes the same page, --no-quicklook none. The page is parsed by Python's
# html.parser, and its numbers are held against what shakelab did not
# compute for the page: the store (read by the sqlite3 shell) for the
# reduction and the model, the reducer's own noise floors for the noise
# the page computes, the channel map for the channels, report/text.h's
# sentences for the flags. Its figure passes the SVG check (svgcheck.py),
# and headless Chromium shows it at 1280 px without a horizontal scroll or a
# console message. Bad input: a clear message and nothing written.
# usage: test_quicklook.sh SHAKELAB   (env SHAKELAB_SOURCE)
SL=$(realpath "$1")
SRC=${SHAKELAB_SOURCE:?}
. "$(dirname "$0")/lib.sh"
DB=$T/q.db
q() { sqlite3 -batch -noheader "$DB" "$1"; }

python3 - <<"P"
import math
with open("motion.txt", "w") as f:
    for i in range(2000):
        t = i * 0.01
        w = math.sin(math.pi * (t - 1) / 18) if 1 <= t <= 19 else 0.0
        f.write("%.9f\n" % (w * (math.sin(2 * math.pi * 1.1 * t) + 0.6 * math.sin(2 * math.pi * 2.3 * t + 1))))
P
cp "$SRC/fixtures/rig.ini" map.ini
for f in 30.2 29.8 30.1; do $SL --db "$DB" friction add pull --force $f --normal 100 >/dev/null || no "friction add"; done
SIM="sim:motion=motion.txt,dt=0.01,hpga=0.5,k=0.333333333,mu_s=0.3,mu_d=0.21,noise=0.002,seed=7,adc_bits=16"

# --- 1. record writes it beside the file and says where and how long
$SL --db "$DB" record --record-name tones --hpga 0.5 --k 1/3 --rep 1 --channels map.ini --out runs \
    --driver "$SIM" >rec.txt 2>rec.err || no "record"
f=$(q "SELECT file_path FROM run WHERE run_id = 1")
ql=${f%.wav}.html
check '[ -s "$f" ] && [ -s "$ql" ] && ! grep -q "quick look" rec.err'
check 'grep -qE "^  quick look $ql \([0-9]+ ms\)$" rec.txt || { cat rec.txt >&2; false; }'
sed -n "s/^  quick look .*(\(.*\))$/test_quicklook: record wrote the quick look in \1/p" rec.txt
# runs show --html writes the same page, byte for byte
$SL --db "$DB" runs show 1 --html again.html >show.txt || no "runs show --html"
check 'cmp -s "$ql" again.html && grep -qF "the quick look of run 1: again.html" show.txt'
# --no-quicklook: none
$SL --db "$DB" record --quiet --no-quicklook --record-name tones --hpga 0.5 --k 1/3 --rep 2 --channels map.ini \
    --out runs --driver "$SIM,seed=8" || no "record --no-quicklook"
f2=$(q "SELECT file_path FROM run WHERE run_id = 2")
check '[ -s "$f2" ] && [ ! -e "${f2%.wav}.html" ] && [ "$(ls runs/*.html | wc -l)" = 1 ]'

# --- 2. what the page says, against the store and the map
q "SELECT hpga_ms2 / 9.80665, k, peak_disp_m / 0.0254, residual_disp_m / 0.0254, mu_d_identified,
     noise_rms_table_h / 9.80665, noise_rms_table_v / 9.80665, noise_rms_block_h / 9.80665,
     noise_rms_lvdt / 0.0254, noise_peak_table_h / 9.80665, noise_peak_lvdt / 0.0254
   FROM reduction WHERE run_id = 1" >red.txt
q "SELECT peak_disp_m / 0.0254, mu_d FROM run_model WHERE run_id = 1 AND mu_source = 'identified'" >model.txt
check 'python3 - "$ql" red.txt model.txt map.ini <<'"'"'P'"'"'
import configparser, re, sys
from html.parser import HTMLParser
class P(HTMLParser):
    def __init__(self):
        super().__init__(); self.tables = {}; self.cur = None; self.cell = None; self.flags = []; self.li = None; self.texts = []; self.t = None
    def handle_starttag(self, tag, a):
        a = dict(a)
        if tag == "table": self.cur = self.tables.setdefault(a.get("class"), [])
        elif tag == "tr" and self.cur is not None: self.cur.append([])
        elif tag in ("td", "th") and self.cur is not None: self.cell = ""
        elif tag == "li": self.li = ""
        elif tag == "text": self.t = ""
    def handle_data(self, d):
        if self.cell is not None: self.cell += d
        if self.li is not None: self.li += d
        if self.t is not None: self.t += d
    def handle_endtag(self, tag):
        if tag in ("td", "th") and self.cell is not None: self.cur[-1].append(self.cell.strip()); self.cell = None
        elif tag == "table": self.cur = None
        elif tag == "li": self.flags.append(self.li.strip()); self.li = None
        elif tag == "text": self.texts.append(self.t.strip()); self.t = None
p = P(); p.feed(open(sys.argv[1]).read())
red = [float(x) for x in open(sys.argv[2]).read().strip().split("|")]
mod = [float(x) for x in open(sys.argv[3]).read().strip().split("|")]
rows = {r[0]: r[1] for r in p.tables["reduction"][1:]}
for key, want, fmt in (("HPGA", red[0], "%.3f"), ("k", red[1], "%.3f"), ("peak sliding", red[2], "%.3f"),
                       ("residual", red[3], "%.3f"), ("mu_d identified", red[4], "%.4f"),
                       ("model: peak sliding", mod[0], "%.3f"), ("model: mu_d", mod[1], "%.4f"),
                       ("target HPGA", 0.5, "%.3f"), ("target k", 1 / 3, "%.3f")):
    assert rows[key] == fmt % want, (key, rows[key], want)
# every channel of the map, in its order and unit
m = configparser.ConfigParser(inline_comment_prefixes=(";",)); m.read(sys.argv[4])
chans = [(s.split()[1], m[s]["role"], m[s]["unit"]) for s in m.sections() if s.startswith("channel ")]
got = p.tables["channels"][1:]
assert [tuple(r[:3]) for r in got] == chans, (got, chans)
# the page computes the noise itself, over the reduction window: the
# floors the reducer found (rms, and the largest excursion) to the 3 digits shown
by = {r[0]: r for r in got}
for name, want in (("table_h", red[5]), ("table_v", red[6]), ("block_h", red[7]), ("lvdt", red[8])):
    assert abs(float(by[name][5]) - want) <= 5e-3 * max(want, 1e-12) + 1e-15, (name, by[name], want)
assert abs(float(by["table_h"][6]) - red[9]) <= 5e-3 * red[9], (by["table_h"], red[9])
# the figure: every channel labelled with its unit, and the LVDT and the
# model over it with their peaks: those of the reduction and of the stored
# model (the page solves the model again on the file: it must give the stored one)
for name, role, unit in chans:
    assert "%s, %s" % (name, unit) in p.texts, (name, p.texts)
lab = [t for t in p.texts if t.startswith("red: LVDT")]
mm = re.fullmatch(r"red: LVDT, peak ([0-9.]+) in; blue, dashed: model, mu_d ([0-9.]+) \(identified\), peak ([0-9.]+) in", lab[0])
assert mm, lab
assert abs(float(mm.group(1)) - red[2]) <= 0.005 + 1e-9 and abs(float(mm.group(3)) - mod[0]) <= 0.005 + 1e-9, (mm.groups(), red, mod)
assert abs(float(mm.group(2)) - mod[1]) <= 5e-4, (mm.group(2), mod)
assert any(re.match(r"run 1: tones, HPGA 0\.[45][0-9] g, k 0\.3[0-9]$", t) for t in p.texts), p.texts
assert p.flags == [], p.flags
P'
python3 "$SRC/tests/svgcheck.py" "$ql" >svg.txt 2>svg.err
check '[ ! -s svg.err ] && grep -q "figure 1: .* 0 faults" svg.txt'
cat svg.txt

# --- 3. flags, each with its sentence, and a page that follows its run: the
# target corrected to 0.4 g after the run (runs set reduces it again), the
# page beside the file says the run is now 20 % off its target
$SL --db "$DB" record --quiet --record-name tones --hpga 0.5 --k 1/3 --rep 3 --channels map.ini --out runs \
    --driver "$SIM,seed=9" || no "record"
fl=$(q "SELECT file_path FROM run WHERE run_id = 3"); fl=${fl%.wav}.html
check 'grep -qF "<p class=\"noflags\">" "$fl"'
$SL --db "$DB" runs set 3 --hpga 0.4 --why "the target was 0.4 g" >/dev/null || no "runs set"
# (off its target, the table's spectrum is off its input scaled to it too)
check '[ "$(q "SELECT flags FROM reduction WHERE run_id = 3")" = hpga_off_target,spectrum_off_target ]'
check 'grep -qF "<li><code>hpga_off_target</code>: the achieved HPGA is more than 10 % from the target" "$fl"'
check 'grep -qF "<li><code>spectrum_off_target</code>: the achieved table motion" "$fl"'
check 'grep -qF "<tr><th>target HPGA</th><td>0.400</td>" "$fl" && ! grep -qF "noflags" "$fl"'
# reduce --all rewrites every page there is, and makes none where there was none
$SL --db "$DB" reduce --all >/dev/null 2>reduce.err || no "reduce --all"
check '[ "$(ls runs/*.html | wc -l)" = 2 ] && [ ! -e "${f2%.wav}.html" ] && [ ! -s reduce.err ]'
check 'cmp -s "$ql" again.html'
# every flag shakelab can raise has its sentence (report/text.c's table):
# the names raised in the source, against the names the table describes
raised=$(grep -rhoE "sl_reduction_flag\((res|red), (\"[a-z_]+\"|k->role == SL_ROLE_LVDT \? \"[a-z_]+\" : \"[a-z_]+\")" "$SRC/src" |
    grep -oE "\"[a-z_]+\"" | tr -d '"' | sort -u)
described=$(sed -n '/^const char \*sl_flag_meaning/,/^}/p' "$SRC/src/report/text.c" | grep -oE '^ *\{"[a-z_]+"' | tr -dc 'a-z_\n' | sort -u)
echo "test_quicklook: $(echo "$raised" | wc -l) flags raised, $(echo "$described" | wc -l) described"
check '[ "$(echo "$raised" | wc -l)" -ge 20 ] && [ -z "$(comm -23 <(echo "$raised") <(echo "$described"))" ]'

# --- 4. in Chromium at a reader's 1280 px: no horizontal scroll, nothing on
# the console, and the figure's labels as rendered
CHROME=$(command -v chromium || command -v chromium-browser || true)
if [ -n "$CHROME" ]; then
    flags="--headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking --disable-component-update --disable-sync --user-data-dir=$T/chrome"
    python3 -c "import sys; s = open(sys.argv[1]).read(); open(sys.argv[2], 'w').write(s.replace('</body>', '<script>document.body.setAttribute(\"data-scroll-width\", document.documentElement.scrollWidth); document.body.setAttribute(\"data-inner-width\", window.innerWidth);</script></body>'))" "$ql" probe.html
    timeout 120 "$CHROME" $flags --window-size=1280,900 --enable-logging=stderr --v=0 --dump-dom "file://$T/probe.html" >probe-dom.html 2>probe.err
    widths=$(grep -o "data-scroll-width=\"[0-9]*\" data-inner-width=\"[0-9]*\"" probe-dom.html | tr -dc "0-9 ")
    echo "test_quicklook: the quick look at 1280 px: scroll width, window width: $widths"
    check 'echo "$widths" | awk "NF == 2 && \$1 <= \$2 && \$2 == 1280 { ok = 1 } END { exit !ok }"'
    check '! grep -q "CONSOLE" probe.err'
    check 'grep -q "relative displacement, in" probe-dom.html && grep -q "time, s" probe-dom.html'
else
    echo "test_quicklook: chromium is not installed, the rendering check is skipped"
fi

# --- 5. bad input: a clear message, a non-zero exit, nothing written
expect 1 "no run 99" $SL --db "$DB" runs show 99 --html x.html
check '[ ! -e x.html ]'
expect 1 "nowhere/x.html: cannot write" $SL --db "$DB" runs show 1 --html nowhere/x.html
check '[ ! -e nowhere ]'
expect 2 "--csv and --html" $SL --db "$DB" runs show 1 --csv --html y.html
check '[ ! -e y.html ]'
# PLplot without its svg device (a lab machine without libplplot's drivers):
# it would ask on the terminal for another device, and then exit; the run is
# recorded whole, the quick look is said to be missing and why, nothing is
# left half-written, and the report fails saying the same
PLPLOT_DRV_DIR=$T/nowhere $SL --db "$DB" record --quiet --record-name tones --hpga 0.5 --k 1/3 --rep 4 \
    --channels map.ini --out runs --driver "$SIM,seed=10" </dev/null >nodev.txt 2>nodev.err
rc=$?
check '[ $rc = 0 ] && grep -q "run 4: no quick look: PLplot has no svg device" nodev.err'
f4=$(q "SELECT file_path FROM run WHERE run_id = 4")
check '[ -s "$f4" ] && [ ! -e "${f4%.wav}.html" ] && [ -z "$(ls runs | grep -v "\.html$" | grep -v "\.wav$")" ]'
check '[ "$(q "SELECT status FROM run WHERE run_id = 4")" = complete ] && [ -n "$(q "SELECT hpga_ms2 FROM reduction WHERE run_id = 4")" ]'
PLPLOT_DRV_DIR=$T/nowhere expect 1 "PLplot has no svg device" $SL --db "$DB" runs show 4 --html nodev.html
check '[ -z "$(ls | grep "^nodev.html")" ]'
# a run whose file is gone: named, no page
mv "$f" gone.wav
expect 1 "$f" $SL --db "$DB" runs show 1 --html z.html
check '[ ! -e z.html ] && [ -z "$(ls -A | grep "^z.html")" ]'
mv gone.wav "$f"
finish test_quicklook
