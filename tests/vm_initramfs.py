#!/usr/bin/env python3
"""Write a gzip'd newc initramfs: busybox, the shakelab binary with the
shared libraries it links (as ldd lists them), PLplot's svg device and
data, the comedi modules, extra files, and an /init script. usage: vm_initramfs.py OUT SHAKELAB BUSYBOX
INIT KO... [-- SRC=DST ...]"""
import glob, gzip, os, stat, subprocess, sys

def entries(pairs):
    seen_dirs = set()
    for src, dst in pairs:
        parts = dst.strip('/').split('/')
        for i in range(1, len(parts)):
            d = '/'.join(parts[:i])
            if d not in seen_dirs:
                seen_dirs.add(d)
                yield d, None, 0o040755
        data = open(src, 'rb').read()
        mode = 0o100755 if os.access(src, os.X_OK) else 0o100644
        yield dst.strip('/'), data, mode

def newc(name, data, mode, ino):
    name_b = name.encode() + b'\0'
    size = len(data) if data is not None else 0
    hdr = '070701' + ''.join('%08x' % v for v in (
        ino, mode, 0, 0, 1, 0, size, 0, 0, 0, 0, len(name_b), 0))
    out = hdr.encode() + name_b
    out += b'\0' * ((4 - len(out) % 4) % 4)
    if data:
        out += data + b'\0' * ((4 - size % 4) % 4)
    return out

def main():
    args = sys.argv[1:]
    extra = []
    if '--' in args:
        i = args.index('--')
        extra = [a.split('=', 1) for a in args[i + 1:]]
        args = args[:i]
    out, shakelab, busybox, init = args[:4]
    kos = args[4:]
    pairs = [(busybox, '/bin/busybox'), (shakelab, '/bin/shakelab'), (init, '/init')]
    for ko in kos:
        pairs.append((ko, '/lib/modules/' + os.path.basename(ko)))
    for line in subprocess.run(['ldd', shakelab], capture_output=True, text=True,
                               check=True).stdout.splitlines():
        f = line.split()
        path = f[2] if len(f) >= 3 and f[1] == '=>' else f[0]
        if path.startswith('/') and os.path.exists(path):
            pairs.append((os.path.realpath(path), path))
    # PLplot's svg device is a module it loads at run time (the quick look
    # record writes after each run draws through it), and its fonts and
    # palettes: both where libplplot looks for them
    for pattern in ('/usr/lib/*/plplot*/drivers/svg.*', '/usr/share/plplot*/*.fnt',
                    '/usr/share/plplot*/*.pal'):
        pairs += [(f, f) for f in glob.glob(pattern)]
    pairs += [(s, d) for s, d in extra]
    blob = b''
    for ino, (name, data, mode) in enumerate(entries(pairs), 1):
        blob += newc(name, data, mode, ino)
    for i, d in enumerate(('dev', 'proc', 'sys', 'tmp', 'work'), 10000):
        blob += newc(d, None, 0o040755, i)
    blob += newc('TRAILER!!!', b'', 0, 0)
    with gzip.open(out, 'wb', compresslevel=1) as f:
        f.write(blob)

main()
