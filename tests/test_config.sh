#!/usr/bin/env bash
# test_config.sh — defaults in a file (issue 12, item 11): ./shakelab.ini and
# $XDG_CONFIG_HOME/shakelab/config.ini hold the store, the default surface
# and the folder for run files; the command line beats the environment, which
# beats ./shakelab.ini, which beats the XDG file, key by key, which beats the
# built-in defaults; `shakelab config` names where each setting came from;
# a bad file is refused naming its file and line. Each setting is checked
# where it takes effect too: the store friction add writes, its surface.
# usage: test_config.sh SHAKELAB
SL=$(realpath "$1")
. "$(dirname "$0")/lib.sh"
export HOME=$T/home XDG_CONFIG_HOME=$T/xdg
unset SHAKELAB_DB SHAKELAB_SURFACE SHAKELAB_OUT_DIR
mkdir -p "$HOME" "$XDG_CONFIG_HOME/shakelab" lab
XDG=$XDG_CONFIG_HOME/shakelab/config.ini
cd lab || exit 1
# setting KEY: its line in `shakelab config` ("path = x   ; source")
setting() { $SL config | grep "^$1 = "; }
# the surface friction add (with ARGS before it) stored its test under
wrote() {
    local out
    out=$($SL "$@" friction add tilt --angle 10) || return 1
    out=${out#tilt test on \'}
    echo "${out%%\'*}"
}

# --- nothing configured: the built-in defaults, both files absent
$SL config >c0.txt || no "config"
check 'grep -qx "; ./shakelab.ini: absent" c0.txt'
check 'grep -qx "; $XDG: absent" c0.txt'
check 'grep -q "^path = shakelab.db  *; built-in default$" c0.txt'
check 'grep -q "^surface = default  *; built-in default$" c0.txt'
check 'grep -q "^out_dir = runs  *; built-in default$" c0.txt'
# the output is a config file itself: its sections, in order
check '[ "$(grep "^\[" c0.txt | paste -sd" ")" = "[store] [lab]" ]'
check '[ "$(wrote)" = default ] && [ -f shakelab.db ]'
rm -f shakelab.db*

# --- the XDG file alone
cat >"$XDG" <<'EOF'
; the lab's defaults
[store]
path = xdg.db

[lab]
surface = xdg-steel   ; an inline comment
out_dir = xdg-runs
EOF
check 'setting path | grep -q "^path = xdg.db  *; $XDG:3$"'
check 'setting surface | grep -q "^surface = xdg-steel  *; $XDG:6$"'
check 'setting out_dir | grep -q "^out_dir = xdg-runs  *; $XDG:7$"'
check '$SL config | grep -qx "; $XDG: read"'
check '[ "$(wrote)" = xdg-steel ] && [ -f xdg.db ] && [ ! -e shakelab.db ]'
check '[ "$(sqlite3 xdg.db "SELECT name FROM surface")" = xdg-steel ]'

# --- ./shakelab.ini beats the XDG file, key by key
printf '[lab]\nsurface = cwd-steel\n' >shakelab.ini
check 'setting surface | grep -q "^surface = cwd-steel  *; ./shakelab.ini:2$"'
check 'setting path | grep -q "; $XDG:3$"'
check 'setting out_dir | grep -q "; $XDG:7$"'
check '[ "$(wrote)" = cwd-steel ] && [ "$(sqlite3 xdg.db "SELECT count(*) FROM surface")" = 2 ]'
printf '[store]\npath = cwd.db\n[lab]\nout_dir = cwd-runs\n' >shakelab.ini
check 'setting path | grep -q "^path = cwd.db  *; ./shakelab.ini:2$"'
check 'setting out_dir | grep -q "^out_dir = cwd-runs  *; ./shakelab.ini:4$"'
check 'setting surface | grep -q "; $XDG:6$"'
check '[ "$(wrote)" = xdg-steel ] && [ -f cwd.db ]'
# a relative XDG_CONFIG_HOME is ignored (the XDG spec): ~/.config instead
mkdir -p "$HOME/.config/shakelab"
printf '[lab]\nsurface = home-steel\n' >"$HOME/.config/shakelab/config.ini"
check 'XDG_CONFIG_HOME=rel setting surface | grep -q "; $HOME/.config/shakelab/config.ini:2$"'
check 'XDG_CONFIG_HOME= setting surface | grep -q "^surface = home-steel "'
check 'env -u XDG_CONFIG_HOME $SL config | grep -q "^surface = home-steel "'
# ~/ is the home folder
printf '[store]\npath = ~/home.db\n' >shakelab.ini
check 'setting path | grep -q "^path = $HOME/home.db  *; ./shakelab.ini:2$"'
check '[ "$(wrote)" = xdg-steel ] && [ -f "$HOME/home.db" ]'

# --- the environment beats both files; empty is not set
printf '[store]\npath = cwd.db\n[lab]\nsurface = cwd-steel\nout_dir = cwd-runs\n' >shakelab.ini
check 'SHAKELAB_SURFACE=env-steel setting surface | grep -q "^surface = env-steel  *; environment SHAKELAB_SURFACE$"'
check 'SHAKELAB_DB=env.db setting path | grep -q "^path = env.db  *; environment SHAKELAB_DB$"'
check 'SHAKELAB_OUT_DIR=env-runs setting out_dir | grep -q "^out_dir = env-runs  *; environment SHAKELAB_OUT_DIR$"'
check 'SHAKELAB_SURFACE= setting surface | grep -q "; ./shakelab.ini:4$"'
check '[ "$(SHAKELAB_SURFACE=env-steel SHAKELAB_DB=env.db wrote)" = env-steel ] && [ -f env.db ]'
check '[ "$(sqlite3 env.db "SELECT name FROM surface")" = env-steel ]'

# --- the command line beats the environment
check 'SHAKELAB_DB=env.db $SL --db cli.db config | grep -q "^path = cli.db  *; command line --db$"'
check 'SHAKELAB_DB=env.db $SL config --db=cli.db | grep -q "^path = cli.db  *; command line --db$"'
check '[ "$(SHAKELAB_SURFACE=env-steel SHAKELAB_DB=env.db wrote --db cli.db)" = env-steel ] && [ -f cli.db ]'
out=$(SHAKELAB_SURFACE=env-steel $SL --db cli.db friction add tilt --angle 10 --surface cli-steel)
check '[ "$out" = "tilt test on '\''cli-steel'\'': mu_s = 0.176327" ]'

# --- record takes its run folder and its surface from the settings; the
# command line beats them
SRC=${SHAKELAB_SOURCE:-$(dirname "$0")/..}
printf '[store]\npath = rec.db\n[lab]\nsurface = cfg-floor\nout_dir = cfg-runs\n' >shakelab.ini
SIMC="sim:motion=$SRC/fixtures/halfsine-0.5g-0.5s.at2,hpga=0.5,mu_d=0.2,adc_bits=16"
$SL record --driver "$SIMC" --channels "$SRC/fixtures/rig.ini" --quiet || no "record, configured"
check '[ "$(sqlite3 rec.db "SELECT s.name, r.file_path FROM run r JOIN surface s USING (surface_id)" | cut -d/ -f1)" = "cfg-floor|cfg-runs" ]'
$SL record --driver "$SIMC" --channels "$SRC/fixtures/rig.ini" --surface cli-floor --out-dir cli-runs \
    --quiet || no "record, command line"
check '[ "$(sqlite3 rec.db "SELECT s.name, r.file_path FROM run r JOIN surface s USING (surface_id) WHERE run_id = 2" | cut -d/ -f1)" = "cli-floor|cli-runs" ]'

# --- friction summary's surface: --surface, else the configured one, else
# 'default' or the one surface with tests
rm -f shakelab.ini "$XDG" "$HOME/.config/shakelab/config.ini"
$SL --db s.db friction add pull --force 30 --normal 100 --surface steel >/dev/null
$SL --db s.db friction add pull --force 20 --normal 100 --surface wood >/dev/null
expect 1 "no friction tests for surface 'default'" $SL --db s.db friction summary
check 'SHAKELAB_SURFACE=wood $SL --db s.db friction summary --csv | grep -qx "all,1,0.200000,0.7,0.140000"'
printf '[lab]\nsurface = steel\n' >shakelab.ini
check '$SL --db s.db friction summary --csv | grep -qx "all,1,0.300000,0.7,0.210000"'
check '$SL --db s.db friction summary --csv --surface wood | grep -qx "all,1,0.200000,0.7,0.140000"'
printf '[lab]\nsurface = glass\n' >shakelab.ini
expect 1 "no friction tests for surface 'glass'" $SL --db s.db friction summary
rm -f shakelab.ini
$SL --db one.db friction add tilt --angle 10 --surface only >/dev/null
check '$SL --db one.db friction summary | grep -qx "surface '\''only'\''"'

# --- a bad file: refused by every command, naming the file and the line,
# exit 2; help still works
bad() { # bad LINE-IN-MESSAGE FILE-TEXT: ./shakelab.ini holding the text is refused
    local msg=$1
    printf '%b' "$2" >shakelab.ini
    expect 2 "shakelab: config: ./shakelab.ini:$msg" $SL config
    expect 2 "shakelab: friction: ./shakelab.ini:$msg" $SL friction summary
    rm -f shakelab.ini
}
bad "3: unknown key 'srface' in [lab] (it holds: surface, out_dir)" '[store]\n[lab]\nsrface = x\n'
bad "2: unknown section [labs] (the sections are [store] and [lab])" '; c\n[labs]\nsurface = x\n'
bad "1: 'path' is outside any section (the keys are under [store] and [lab])" 'path = x.db\n'
bad "2: not a [section] or a 'key = value' line" '[lab]\nsurface steel\n'
bad "3: [lab] surface is given twice (first on line 2)" '[lab]\nsurface = a\nsurface = b\n'
bad "2: [store] path is empty" '[store]\npath =\n'
bad "1: not a [section] or a 'key = value' line" '[lab\nsurface = a\n'
# the first bad line is the one named
bad "2: unknown key 'x' in [store] (it holds: path)" '[store]\nx = 1\ny = 2\n'
# the XDG file is named with its own path
printf '[lab]\nsurface = ok\n\n[lab]\nout_dir = a\nout_dir = b\n' >"$XDG"
expect 2 "shakelab: config: $XDG:6: [lab] out_dir is given twice (first on line 5)" $SL config
check 'grep -q "(see '\''shakelab config --help'\'')" err.txt'
expect 2 "$XDG:6:" $SL motion list
check '$SL --help >/dev/null && $SL friction add --help >/dev/null && $SL help config >/dev/null'
rm -f "$XDG"
# ~ with no home folder
printf '[store]\npath = ~/x.db\n' >shakelab.ini
expect 2 "./shakelab.ini:2: '~/x.db' starts with ~, but there is no home folder (HOME)" env -u HOME $SL config
rm -f shakelab.ini
# a config that cannot be read is not taken for absent
mkdir shakelab.ini
expect 2 "./shakelab.ini: cannot read" $SL config
rmdir shakelab.ini
printf '[lab]\nsurface = a\0b\n' >shakelab.ini
expect 2 "./shakelab.ini: not a text file" $SL config
rm -f shakelab.ini
# nothing was made by a refused command
check '[ ! -e shakelab.db ]'

# --- config takes no operands and documents every key
expect 2 "unexpected argument 'x'" $SL config x
$SL config --help >help.txt || no "config --help"
for k in '\[store\]' 'path =' '\[lab\]' 'surface =' 'out_dir =' SHAKELAB_DB SHAKELAB_SURFACE \
    SHAKELAB_OUT_DIR ./shakelab.ini XDG_CONFIG_HOME; do
    check 'grep -q "$k" help.txt'
done

finish config
