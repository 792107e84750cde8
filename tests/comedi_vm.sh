#!/usr/bin/env bash
# comedi_vm.sh — the real comedi stack without hardware: Debian 12's kernel
# (the package linux-image-amd64 depends on, fetched with apt-get download)
# booted under qemu (TCG) with a busybox initramfs that carries the real
# shakelab binary. Inside: insmod comedi.ko (a 4 KiB buffer) and comedi_test.ko
# (a sawtooth on channel 0, a square wave on 1), then
#   1. shakelab record --driver comedi:/dev/comedi0, 2 channels, 100 S/s, 4 s;
#   2. an overrun provoked by pausing the recorder at 1,000 S/s x 8 channels;
#   3. a rate the board cannot do;
#   4. a soft calibration given as cal=FILE (comedilib's calibration format):
#      its polynomials in the file, a map it does not cover and a file that is
#      not one refused.
# Outside: the files come back over a second serial port; sox decodes them;
# the sawtooth's amplitude and period and the scan rate must be within 1 %.
# Exits 77 only when qemu, busybox or the kernel package cannot be had, or
# shakelab was built without comedi.
# usage: comedi_vm.sh SHAKELAB [CACHE_DIR]
set -u
SL=$(realpath "$1")
CACHE=${2:-${TMPDIR:-/tmp}/shakelab-vm-cache}
HERE=$(cd "$(dirname "$0")" && pwd)
skip() { echo "comedi-vm: skipped: $*"; exit 77; }
"$SL" record --driver list | grep -q '^comedi ' || skip "this shakelab was built without comedi"
command -v qemu-system-x86_64 >/dev/null || skip "qemu-system-x86_64 is not installed"
BB=$(command -v busybox) || skip "busybox is not installed"
file -L "$BB" 2>/dev/null | grep -q "statically linked" || [ -x /bin/busybox ] || skip "no static busybox"
mkdir -p "$CACHE" && CACHE=$(cd "$CACHE" && pwd)
KVER=$(cd "$CACHE" && ls -d k/boot 2>/dev/null >/dev/null && ls k/boot | sed -n 's/^vmlinuz-//p' | head -1)
if [ -z "$KVER" ]; then
    pkg=$(apt-cache depends linux-image-amd64 2>/dev/null | awk '/Depends: linux-image-[0-9]/ { print $2; exit }')
    [ -n "$pkg" ] || skip "apt-cache knows no linux-image-amd64 (run apt-get update)"
    (cd "$CACHE" && apt-get download "$pkg" >/dev/null 2>&1) || skip "cannot download $pkg"
    (cd "$CACHE" && dpkg-deb -x "$pkg"_*.deb k) || skip "cannot unpack $pkg"
    KVER=$(ls "$CACHE/k/boot" | sed -n 's/^vmlinuz-//p' | head -1)
fi
K=$CACHE/k
MOD=$K/lib/modules/$KVER/kernel/drivers/comedi
[ -r "$MOD/comedi.ko" ] && [ -r "$MOD/drivers/comedi_test.ko" ] || skip "no comedi modules in $KVER"

T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
cd "$T"
fails=0 checks=0
ok() { checks=$((checks + 1)); }
no() { checks=$((checks + 1)); fails=$((fails + 1)); echo "FAIL: $*" >&2; }
check() { if eval "$1"; then ok; else no "$1"; fi; }

AMP_UV=2000000 PERIOD_US=500000
cat >map2.ini <<'M'
[acquisition]
rate = 100

[channel saw]
input = 0
role = other
unit = V
range = 0
aref = ground

[channel square]
input = 1
role = other
unit = V
range = 0
aref = ground
M
# a calibration as comedi_soft_calibrate writes it: channels 0 and 1 of range 0,
# counts to volts with a gain 1 % above the range's and an offset of 0.25 V
C0=0.25 C1=$(awk 'BEGIN { printf "%.17g", 1.01 * 20 / 65535 }') C2=1e-12
P2=$(awk 'BEGIN { printf "%.17g", 1e-12 }')   # C2 as the file will print it
cat >cal.txt <<C
{
	driver_name => "comedi_test",
	board_name => "comedi_test",
	calibrations => [
		{
			subdevice => 0,
			channels => [0, 1,],
			ranges => [0,],
			arefs => [],
			caldacs => [],
			softcal_to_phys => {
				expansion_origin => 32768,
				coefficients => [$C0, $C1, $C2,],
			},
		},
	],
}
C
{ cat map2.ini; printf '\n[channel flat]\ninput = 2\nrole = other\nunit = V\nrange = 0\n'; } >map3.ini
{ printf '[acquisition]\nrate = 1000\n'; for c in 0 1 2 3 4 5 6 7; do
    printf '\n[channel c%d]\ninput = %d\nrole = other\nunit = V\nrange = 0\n' $c $c; done; } >map8.ini
cat >init <<EOF2
#!/bin/busybox sh
/bin/busybox --install -s /bin
export PATH=/bin
mount -t proc proc /proc; mount -t sysfs sys /sys; mount -t devtmpfs dev /dev
insmod /lib/modules/comedi.ko comedi_default_buf_size_kb=4
insmod /lib/modules/comedi_test.ko amplitude=$AMP_UV period=$PERIOD_US
for i in 1 2 3 4 5 6 7 8 9 10; do [ -e /dev/comedi0 ] && break; sleep 0.2; done
cd /work
out() { echo "\$@" >/dev/ttyS1; }
shakelab --db vm.db record --driver comedi:/dev/comedi0 --channels /map2.ini --duration 4 \
    --out runs >rec.out 2>rec.err
out "REC_RC \$?"
shakelab --db vm.db record --driver comedi:/dev/comedi0 --channels /map8.ini --out ovr \
    >ovr.out 2>ovr.err & pid=\$!
sleep 1; kill -STOP \$pid; sleep 2; kill -CONT \$pid; wait \$pid
out "OVR_RC \$?"
shakelab --db vm.db record --driver comedi:/dev/comedi0 --channels /map2.ini --rate 3 \
    --duration 1 --out bad >bad.out 2>bad.err
out "BAD_RC \$?"
shakelab --db vm.db record --driver comedi:/dev/comedi0,cal=/cal.txt --channels /map2.ini \
    --duration 2 --out cal >cal.out 2>cal.err
out "CAL_RC \$?"
shakelab --db vm.db record --driver comedi:/dev/comedi0,cal=/cal.txt --channels /map3.ini \
    --duration 1 --out cal3 >cal3.out 2>cal3.err
out "CAL3_RC \$?"
shakelab --db vm.db record --driver comedi:/dev/comedi0,cal=/map2.ini --channels /map2.ini \
    --duration 1 --out calbad >calbad.out 2>calbad.err
out "CALBAD_RC \$?"
shakelab --db vm.db record --driver comedi:/dev/comedi0 --channels /map2.ini \
    --trigger 'rising:saw>0.5V' --pre-trigger 1 --post-trigger 1 --out trig >trig.out 2>trig.err
out "TRIG_RC \$?"
for s in 0 1 9; do
    shakelab --db vm.db record --driver comedi:/dev/comedi0 --channels /map2.ini \
        --trigger dio:\$s/0 --out dio >dio\$s.out 2>dio\$s.err
    out "DIO\${s}_RC \$?"
done
shakelab --db vm.db record --driver comedi:/dev/comedi0 --channels /map2.ini --trigger ext:0 \
    --out ext >ext.out 2>ext.err
out "EXT_RC \$?"
shakelab --db vm.db record --driver comedi:/dev/comedi0 --channels /map2.ini --duration 0.5 \
    --out after >after.out 2>after.err
out "AFTER_RC \$?"
shakelab --db vm.db record --driver comedi:/dev/comedi0 --channels /map8.ini --trigger 'c0>50V' \
    --out armovr >armovr.out 2>armovr.err & pid=\$!
sleep 1; kill -STOP \$pid; sleep 2; kill -CONT \$pid; wait \$pid
out "ARMOVR_RC \$?"
shakelab drive play --driver comedi:/dev/comedi0 --file /ramp.wav --volts-per-g 10 \
    >play.out 2>play.err
out "PLAY_RC \$?"
shakelab drive play --driver comedi:/dev/comedi0 --file /ramp.wav --volts-per-g 10 \
    >und.out 2>und.err & pid=\$!
sleep 1; kill -STOP \$pid; sleep 3; kill -CONT \$pid; wait \$pid
out "UND_RC \$?"
shakelab drive play --driver comedi:/dev/comedi0 --file /ramp.wav --volts-per-g 100 \
    >range.out 2>range.err
out "RANGE_RC \$?"
shakelab drive play --driver comedi:/dev/comedi0 --file /ramp.wav --volts-per-g 10 --ao 0,9 \
    >chan.out 2>chan.err
out "CHAN_RC \$?"
shakelab --db vm.db runs --csv >runs.csv
shakelab --db vm.db record --driver comedi:/dev/comedi0 --channels /map2.ini --play /ramp.wav \
    --volts-per-g 10 --out played >recplay.out 2>recplay.err
out "RECPLAY_RC \$?"
# the run files are named run-NNNNNN-IDENTITY.wav; a source refused leaves no run
cp runs/run-000001-*.wav rec.wav; cp ovr/run-000002-*.wav ovr.wav; cp cal/run-000003-*.wav cal.wav
cp trig/run-000004-*.wav trig.wav
ls dio ext >leftover.txt 2>&1
for f in rec.err ovr.err bad.err cal.err cal3.err calbad.err runs.csv rec.wav ovr.wav cal.wav \
    trig.err trig.wav dio0.err dio1.err dio9.err ext.err leftover.txt armovr.err play.out \
    play.err und.out und.err range.err chan.err recplay.out recplay.err; do
    out "BEGIN \$f"; base64 \$f >/dev/ttyS1; out "END \$f"
done
out "DONE"
poweroff -f
EOF2
chmod +x init
# a drive file written by python (RIFF by hand: 6 float64 channels at 500 S/s
# and the [drive] chunk), a ramp to 0.5 g over 6 s, k 1/2: its last frame
# at 10 V/g is 5 V and 2.5 V, codes 49151 and 40959 of the +-10 V range
python3 - ramp.wav <<'P' || { echo "FAIL: cannot write the drive file"; exit 1; }
import struct, sys
n, rate = 3000, 500
ini = ("[drive]\nplan = vm\nplan_run_id = 1\nrecord = ramp\nhpga_g = 0.5\nk = 0.5\nrep = 1\n"
       + "".join("channel%d = %s\n" % (c, x) for c, x in enumerate(
           ["acc_h_g", "acc_v_g", "vel_h_m_s", "disp_h_m", "vel_v_m_s", "disp_v_m"]))).encode()
if len(ini) % 2: ini += b"\n"
data = b"".join(struct.pack("<6d", 0.5 * i / (n - 1), 0.25 * i / (n - 1), 0, 0, 0, 0) for i in range(n))
fmt = struct.pack("<HHIIHH", 3, 6, rate, rate * 48, 48, 64)
body = b"WAVE" + b"fmt " + struct.pack("<I", len(fmt)) + fmt + b"slrn" + struct.pack("<I", len(ini)) + ini
body += b"data" + struct.pack("<I", len(data)) + data
open(sys.argv[1], "wb").write(b"RIFF" + struct.pack("<I", len(body)) + body)
P
python3 "$HERE/vm_initramfs.py" initrd.gz "$SL" "$BB" init "$MOD/comedi.ko" \
    "$MOD/drivers/comedi_test.ko" -- "$T/map2.ini=/map2.ini" "$T/map8.ini=/map8.ini" \
    "$T/map3.ini=/map3.ini" "$T/cal.txt=/cal.txt" "$T/ramp.wav=/ramp.wav" ||
    { echo "FAIL: cannot build the initramfs"; exit 1; }
start=$(date +%s)
timeout 600 qemu-system-x86_64 -accel tcg -m 512 -smp 1 -nodefaults -display none -no-reboot \
    -kernel "$K/boot/vmlinuz-$KVER" -initrd initrd.gz \
    -append "console=ttyS0 rdinit=/init panic=-1 quiet" \
    -serial file:console.txt -serial file:data.raw
echo "comedi-vm: kernel $KVER booted and ran in $(( $(date +%s) - start )) s"
tr -d '\r' <data.raw >data.txt   # the serial line ends in CRLF
grep -q DONE data.txt || { echo "FAIL: the VM did not finish"; tail -30 console.txt; exit 1; }
extract() { awk -v f="$1" '$0 == "BEGIN " f { on = 1; next } $0 == "END " f { on = 0 } on' data.txt | base64 -d; }
for f in rec.err ovr.err bad.err cal.err cal3.err calbad.err runs.csv rec.wav ovr.wav cal.wav \
    trig.err trig.wav dio0.err dio1.err dio9.err ext.err leftover.txt armovr.err play.out \
    play.err und.out und.err range.err chan.err recplay.out recplay.err; do
    extract $f >$f
done

# 1. the recording: two channels at 100 S/s for 4 s, read back by sox
check 'grep -q "^REC_RC 0$" data.txt'
check '[ "$(sox --i -c rec.wav)" = 2 ] && [ "$(sox --i -r rec.wav)" = 100 ] && [ "$(sox --i -b rec.wav)" = 16 ]'
check '[ "$(sox --i -s rec.wav)" = 400 ]'
sox rec.wav -t raw -e signed -b 16 rec.raw
python3 - rec.raw "$AMP_UV" "$PERIOD_US" >saw.txt <<'P' || no "sawtooth analysis"
import struct, sys
raw = open(sys.argv[1], 'rb').read()
x = struct.unpack('<%dh' % (len(raw) // 2), raw)
saw = [v + 32768 for v in x[0::2]]           # stored = count - 32768
volts = [-10 + 20 * c / 65535 for c in saw]  # range 0: +-10 V, 16 bits
amp, per = int(sys.argv[2]) * 1e-6, int(sys.argv[3]) * 1e-6
drops = [i for i in range(1, len(volts)) if volts[i] - volts[i - 1] < -amp]
n_per = (drops[-1] - drops[0]) / (len(drops) - 1)   # samples per period
slopes = []                                         # volts per sample on each ramp
for a, b in zip(drops, drops[1:]):
    seg = volts[a + 1:b - 1]
    n = len(seg); mx = (n - 1) / 2; my = sum(seg) / n
    slopes.append(sum((i - mx) * (v - my) for i, v in enumerate(seg)) / sum((i - mx) ** 2 for i in range(n)))
slope = sum(slopes) / len(slopes)
rate = n_per / per                                   # the scan rate the board really ran
amp_meas = slope * n_per / 2                         # ramp of 2A over one period
print("%.6f %.6f %.6f %d" % (amp_meas, n_per * 0.01, rate, len(drops)))
P
read amp_m per_m rate_m ndrops <saw.txt
echo "comedi-vm: sawtooth amplitude $amp_m V (set $((AMP_UV / 1000)) mV), period $per_m s at the file's 100 S/s, scan rate $rate_m S/s, $ndrops resets"
check 'awk -v a="$amp_m" -v s="$AMP_UV" "BEGIN { exit !(a > 0.99 * s / 1e6 && a < 1.01 * s / 1e6) }"'
check 'awk -v p="$per_m" -v s="$PERIOD_US" "BEGIN { exit !(p > 0.99 * s / 1e6 && p < 1.01 * s / 1e6) }"'
check 'awk -v r="$rate_m" "BEGIN { exit !(r > 99 && r < 101) }"'
check 'grep -Eq "^1,,,,,,complete,400,runs/run-000001-[0-9a-f]{8}\.wav," runs.csv'

# 2. the overrun: reported, the run failed, the file readable
check 'grep -q "^OVR_RC 1$" data.txt'
check 'grep -q "buffer overrun" ovr.err'
check 'grep -q "^2,.*,failed," runs.csv'
n=$(sox --i -s ovr.wav 2>/dev/null)
check '[ "${n:-0}" -gt 500 ] && grep -Eq "^2,.*,failed,$n,ovr/run-000002-[0-9a-f]{8}\.wav," runs.csv'

# 3. a rate the board cannot do: what it grants is said
check 'grep -q "^BAD_RC 1$" data.txt && grep -q "cannot sample at 3 samples/s; it grants 3.0000" bad.err'
check '[ "$(grep -c "^[0-9]" runs.csv)" = 5 ]'   # no source: no run, no file (4, 5: below)

# 4. the soft calibration: each channel's polynomial as the file has it, its
# origin moved by the 32768 that makes counts signed; the recorded sawtooth
# through that polynomial is 1 % above the range's 2 V; what it does not
# cover, and a file that is not a calibration, are refused
check 'grep -q "^CAL_RC 0$" data.txt && grep -Eq "^3,.*,complete,200,cal/run-000003-[0-9a-f]{8}\.wav," runs.csv'
for c in 0 1; do
    check 'strings cal.wav | grep -qxF "phys$c = $C0 $C1 $P2 0 @ 0"'
    check 'strings cal.wav | grep -qxF "comedi_conversion$c = soft calibration"'
done
check 'strings cal.wav | grep -qxF "comedi_calibration_file = /cal.txt"'
sox cal.wav -t raw -e signed -b 16 cal.raw
amp_c=$(python3 - cal.raw "$C0" "$C1" "$C2" <<'P'
import struct, sys
raw = open(sys.argv[1], 'rb').read()
c0, c1, c2 = map(float, sys.argv[2:5])
x = struct.unpack('<%dh' % (len(raw) // 2), raw)[0::2]
v = [c0 + c1 * u + c2 * u * u for u in x]           # the calibration, applied by hand
drops = [i for i in range(1, len(v)) if v[i] - v[i - 1] < -1]
n_per = (drops[-1] - drops[0]) / (len(drops) - 1)
slopes = []
for a, b in zip(drops, drops[1:]):
    seg = v[a + 1:b - 1]
    n = len(seg); mx = (n - 1) / 2; my = sum(seg) / n
    slopes.append(sum((i - mx) * (y - my) for i, y in enumerate(seg)) / sum((i - mx) ** 2 for i in range(n)))
print("%.6f" % (sum(slopes) / len(slopes) * n_per / 2))
P
)
echo "comedi-vm: through the soft calibration the sawtooth's amplitude is $amp_c V (2.02 V wanted: 1 % above the range's 2 V)"
check 'awk -v a="$amp_c" "BEGIN { exit !(a > 0.99 * 2.02 && a < 1.01 * 2.02) }"'
check 'grep -q "^CAL3_RC 1$" data.txt && grep -q "cal=/cal.txt has no calibration of subdevice 0 input 2 range 0" cal3.err'
check 'grep -q "^CALBAD_RC 1$" data.txt && grep -q "cal=/map2.ini: not a comedi calibration file" calbad.err'

# 5. a level trigger on the sawtooth: 1 s kept before the trigger, 1 s from
# it; the trigger frame is the first whose value, less the mean of the 100
# frames before it, rises through 0.5 V (python, on the file's own counts)
check 'grep -q "^TRIG_RC 0$" data.txt'
check 'python3 - runs.csv <<"PY"
import csv, sys
r = [x for x in csv.DictReader(open(sys.argv[1])) if x["run_id"] == "4"][0]
assert r["status"] == "complete" and r["frames"] == "200", r
assert r["trigger"] == "rising:saw>0.5V" and r["trigger_frame"] == "100" and r["pre_trigger_s"] == "1", r
PY'
sox trig.wav -t raw -e signed -b 16 trig.raw
check 'python3 - trig.raw <<"PY"
import struct, sys
raw = open(sys.argv[1], "rb").read()
x = struct.unpack("<%dh" % (len(raw) // 2), raw)[0::2]
v = [-10 + 20 * (c + 32768) / 65535 for c in x]
off = sum(v[:100]) / 100
assert v[99] - off <= 0.5 < v[100] - off, (v[99] - off, v[100] - off)
print("comedi-vm: the trigger frame 100 of the sawtooth: %.4f V then %.4f V over the pre-trigger mean (level 0.5 V)" % (v[99] - off, v[100] - off))
PY'
# 6. a digital line: comedi_test has none (no DI or DIO subdevice in this
# kernel), so each subdevice asked for is refused, by name, before anything
# starts; and TRIG_EXT, which its analog input's command test does not
# grant, is refused the same way: no run, no file, and the board records
# again at once
check 'grep -q "^DIO0_RC 1$" data.txt && grep -q "subdevice 0 is analog input, not a digital input" dio0.err'
check 'grep -q "^DIO1_RC 1$" data.txt && grep -q "subdevice 1 is analog output, not a digital input" dio1.err'
check 'grep -q "^DIO9_RC 1$" data.txt && grep -q "has no subdevice 9 (it has 2: 0-1)" dio9.err'
check 'grep -q "^EXT_RC 1$" data.txt && grep -q "the board cannot start on an external trigger (its command test grants no TRIG_EXT start); use --trigger dio:SUBDEVICE/LINE" ext.err'
check 'grep -q "^AFTER_RC 0$" data.txt && grep -q "^5,.*,complete,50," runs.csv'
check '! grep -q "wav" leftover.txt'   # dio/ and ext/ hold no file
# 7. an overrun while armed (the recorder paused at 1,000 S/s x 8 channels,
# waiting for a level it never sees) is reported as any overrun: no run
check 'grep -q "^ARMOVR_RC 1$" data.txt && grep -q "buffer overrun" armovr.err'
echo "comedi-vm: comedi_test's DIO line: $(head -1 dio0.err)"
echo "comedi-vm: comedi_test's TRIG_EXT start: $(head -1 ext.err)"

# 8. a drive file on the analogue output (issue 15, item 7): one command
# started by its internal trigger, every frame taken at the rate asked for,
# the last code read back by instruction equal to the last frame's; a
# player paused until the 4 KiB buffer drained is an underrun, said; a
# voltage beyond the range and a channel the board lacks refused
check 'grep -q "^PLAY_RC 0$" data.txt'
check 'grep -q "^played /ramp.wav on comedi:/dev/comedi0: 3000 frames at 500 S/s in " play.out'
check 'python3 - play.out <<"PY"
import re, sys
t = open(sys.argv[1]).read()
el = float(re.search(r"in ([0-9.]+) s \(6.000 s asked\)", t).group(1))
assert abs(el / 6.0 - 1) < 0.02, el
assert "output channel 0: last code sent 49151, read back 49151 (" in t, t
assert "output channel 1: last code sent 40959, read back 40959 (" in t, t
print("comedi-vm: 3000 frames played at 500 S/s in %.3f s (6 s asked)" % el)
PY'
check 'grep -q "^UND_RC 1$" data.txt && grep -q "underrun: the board ran out of samples after" und.err'
check 'python3 -c "import re, sys; n = int(re.search(r\"after (\d+) frames\", open(sys.argv[1]).read()).group(1)); assert 500 <= n < 3000, n" und.err'
check 'grep -q "^RANGE_RC 1$" data.txt && grep -q "output channel 0: the drive reaches 50 V at frame 2999, beyond its range -10 to 10 V" range.err'
check 'grep -q "^CHAN_RC 1$" data.txt && grep -q "the analogue output has 8 channels (0-7), not 9" chan.err'
echo "comedi-vm: underrun: $(head -1 und.err)"
# the drive started with a recording: its output command armed first and
# triggered the moment the acquisition starts; the run lasts the drive and
# 1 s more (700 frames at 100 S/s), the drive plays whole
check 'grep -q "^RECPLAY_RC 0$" data.txt && grep -q "^run 6 complete: 700 frames" recplay.out'
check 'python3 - recplay.out <<"PY"
import re, sys
t = open(sys.argv[1]).read()
m = re.search(r"drive +/ramp.wav: 3000 frames at 500 S/s in ([0-9.]+) s", t)
assert m and abs(float(m.group(1)) / 6.0 - 1) < 0.02, t
print("comedi-vm: recorded while playing: 700 frames at 100 S/s, the drive 3000 frames in %s s" % m.group(1))
PY'

echo "comedi-vm: $checks checks, $fails failed"
[ "$fails" -eq 0 ] && [ "$checks" -gt 0 ]
