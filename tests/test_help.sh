#!/usr/bin/env bash
# test_help.sh — help that helps (issue 12, item 9): every command's and
# subcommand's help, on stdout, exit 0, within 80 columns; mistakes named in
# the shakelab: CMD: form with a suggestion; --db anywhere; the man page
# rendered by man(1) naming exactly the options each --help names; bash
# completion sourced in bash and run. Commands, subcommands and options are
# read from the binary's own help, never listed here, so a new command is
# checked as soon as its help names it.
# usage: test_help.sh SHAKELAB SOURCE_ROOT BUILD_ROOT
SL=$(realpath "$1")
SRC=$(realpath "$2")
BUILD=$(realpath "$3")
. "$(dirname "$0")/lib.sh"
MAN=$SRC/src/cli/shakelab.1
COMPLETION=$SRC/src/cli/shakelab.bash

# the longest line of a file, in characters: UTF-8's continuation bytes
# (10xxxxxx) dropped, so that § counts one
width() { LC_ALL=C sed 's/[\x80-\xbf]//g' "$1" | LC_ALL=C awk '{ if (length > m) m = length } END { print m + 0 }'; }
# the commands `shakelab --help` lists, and a command's subcommands: the
# SUB of its usage lines "usage: shakelab CMD SUB ..." (as the completion)
commands() { $SL --help | awk '/^commands:/ { on = 1; next } on && /^  [a-z]/ { print $1; next } on { exit }'; }
subcommands() {
    $SL help "$1" | sed -n "s/^\(usage: \|       \)shakelab $1 \([a-z][a-z-]*\).*/\2/p" | sort -u
}
# the --options a text names, one a line, sorted
options() { grep -oh -- '--[a-z0-9][a-z0-9-]*' "$@" | sort -u; }

CMDS=$(commands)
check '[ "$(echo $CMDS | wc -w)" -ge 13 ]'
for c in motion slide predict record runs recover reduce friction compare report demo config help; do
    check 'grep -qx "$c" <<<"$CMDS"'
done

# --- every page: help CMD [SUB], CMD [SUB] --help and -h alike, on stdout,
# exit 0, nothing on stderr, <= 80 columns, no printf escape left, no store
# touched (the folder has none and gets none)
mkdir walk && cd walk || exit 1
page() { # page NAME ARGS...: the help ARGS print, as page NAME
    local name=$1; shift
    "$@" >"../$name.txt" 2>"../$name.err"; local rc=$?
    if [ "$rc" -ne 0 ]; then no "exit $rc (want 0): $*"; return; fi
    if [ -s "../$name.err" ]; then no "stderr from $*: $(head -1 "../$name.err")"; return; fi
    # (in characters: UTF-8's continuation bytes dropped)
    local bad; bad=$(LC_ALL=C sed 's/[\x80-\xbf]//g' "../$name.txt" | LC_ALL=C awk '
        NR == 1 && !/^usage: shakelab/ { print "no usage line first"; exit }
        length > 80 { print length " columns: " $0; exit }
        /%%/ { print "a printf escape left: " $0; exit }')
    if [ -n "$bad" ]; then no "$*: $bad"; return; fi
    ok
}
same() { if cmp -s "../$1.txt" "../$2.txt"; then ok; else no "'$3' and '$4' differ"; fi; }
page main $SL --help
page main-h $SL -h
page main-help $SL help
same main main-h "shakelab --help" "shakelab -h"
same main main-help "shakelab --help" "shakelab help"
pages=0
for c in $CMDS; do
    page "$c" $SL help "$c"
    page "$c-long" $SL "$c" --help
    page "$c-short" $SL "$c" -h
    same "$c" "$c-long" "shakelab help $c" "shakelab $c --help"
    same "$c" "$c-short" "shakelab help $c" "shakelab $c -h"
    pages=$((pages + 1))
    for s in $(subcommands "$c"); do
        page "$c-$s" $SL help "$c" "$s"
        page "$c-$s-long" $SL "$c" "$s" --help
        page "$c-$s-short" $SL "$c" "$s" -h
        same "$c-$s" "$c-$s-long" "shakelab help $c $s" "shakelab $c $s --help"
        same "$c-$s" "$c-$s-short" "shakelab help $c $s" "shakelab $c $s -h"
        pages=$((pages + 1))
    done
done
echo "help: $pages help pages walked"
# a --db beside help changes nothing
page help-db $SL help --db x.db friction --db=y.db add
same help-db friction-add "shakelab help --db x.db friction add" "shakelab help friction add"
# the subcommands the issue names are found, each with a page of its own
# where its command file has one
for cs in "motion generate" "motion import" "motion list" "motion export" "friction add" \
    "friction summary" "runs set" "runs show" "runs exclude" "runs include" "runs delete" \
    "campaigns show"; do
    check 'grep -qx "${cs#* }" <<<"$(subcommands ${cs% *})"'
done
check '! cmp -s ../motion.txt ../motion-generate.txt && ! cmp -s ../friction-add.txt ../friction-summary.txt'
# help before operands: wherever --help stands, before a "--"
page runs-set-run $SL runs set 7 --help
page runs-set-bad $SL runs set --marker-left-in x --help
page friction-add-pull $SL friction add pull --help
page friction-add-bad $SL friction add slide --angle 3 -h
page import-half $SL motion import --name x nowhere.txt --help
page record-value $SL record --driver --help
page runs-csv $SL runs --csv --help
check 'grep -q "friction add tilt" ../friction-add-pull.txt'
check 'grep -q "runs set RUN" ../runs-set-run.txt'
check '[ -z "$(ls -A)" ]'
# a file named --help after "--" is an operand, not a question
expect 1 "cannot open" $SL slide --mu-d 0.2 -- --help
# help never reads the config: it works beside a broken one
printf 'nonsense\n' >shakelab.ini
page broken-config $SL record --help
page broken-config-help $SL help friction add
rm -f shakelab.ini
cd .. || exit 1

# --- mistakes: one line each, in the shakelab: CMD: form, with a suggestion
# when one name is near (Damerau-Levenshtein <= 2, or a unique prefix)
said() { # said CODE LINE CMD...: exit code, and stderr is exactly LINE
    local code=$1 line=$2; shift 2
    "$@" >out.txt 2>err.txt; local rc=$?
    if [ "$rc" -ne "$code" ]; then no "exit $rc (want $code): $*"; cat err.txt >&2; return; fi
    if [ "$(cat err.txt)" != "$line" ]; then no "stderr of '$*' is '$(cat err.txt)', want '$line'"; return; fi
    ok
}
said 2 "shakelab: reduce: unknown option '--low-pass' (did you mean '--lowpass'?)" $SL reduce --low-pass 20
said 2 "shakelab: unknown command 'recrod' (did you mean 'record'?)" $SL recrod
said 2 "shakelab: unknown command 'frobnicate' (see 'shakelab --help')" $SL frobnicate
said 2 "shakelab: unknown command 'mot' (did you mean 'motion'?)" $SL mot
said 2 "shakelab: predict: option '--hpga' needs a value (see 'shakelab predict --help')" \
    $SL predict --motions s --mu-d 0.2 --hpga
said 2 "shakelab: reduce: unknown option '--zzzzzz' (see 'shakelab reduce --help')" $SL reduce --zzzzzz
said 2 "shakelab: motion generate: unknown option '--nmae' (did you mean '--name'?)" \
    $SL motion generate --nmae x
said 2 "shakelab: record: unknown option '--drvier' (did you mean '--driver'?)" $SL record --drvier sim:
said 2 "shakelab: motion: unknown subcommand 'generat' (did you mean 'generate'?)" $SL motion generat
said 2 "shakelab: friction: unknown subcommand 'sumary' (did you mean 'summary'?)" $SL friction sumary
said 2 "shakelab: motion: unknown subcommand 'generat' (did you mean 'generate'?)" \
    $SL motion generat --help
said 2 "shakelab: help: unknown command 'recrod' (did you mean 'record'?)" $SL help recrod
said 2 "shakelab: motion: unknown subcommand 'gen' (did you mean 'generate'?)" $SL help motion gen
said 2 "shakelab: slide: 'slide' has no subcommands (see 'shakelab slide --help')" $SL help slide x
said 2 "shakelab: unknown option '--vesion' (did you mean '--version'?)" $SL --vesion
said 2 "shakelab: reduce: option '--low' is ambiguous: --lowpass --lowpass-order" $SL reduce --low 3
said 2 "shakelab: motion list: option '--csv' takes no value (see 'shakelab motion list --help')" \
    $SL motion list --csv=yes
said 2 "shakelab: slide: unknown option '-x' (see 'shakelab slide --help')" $SL slide -x f
# two names equally near, or a name too short to guess from: no guess
said 2 "shakelab: predict: unknown option '--mu-x' (see 'shakelab predict --help')" \
    $SL predict --mu-x 3
said 2 "shakelab: compare: unknown option '--ft' (see 'shakelab compare --help')" $SL compare --ft
# the messages the issue quotes, whatever follows them
expect 2 "shakelab: reduce: unknown option '--low-pass' (did you mean '--lowpass'?)" $SL reduce --all --low-pass
expect 2 "shakelab: unknown command 'recrod' (did you mean 'record'?)" $SL recrod --driver x

# --- --db before or after the command, up to a "--"
check '$SL friction add tilt --angle 10 --db a.db >/dev/null && [ -f a.db ] && [ ! -e shakelab.db ]'
check '$SL friction add tilt --angle 12 --db=b.db --surface s >/dev/null && [ -f b.db ]'
check '[ "$(sqlite3 a.db "SELECT count(*) FROM friction_test")" = 1 ]'
# the last --db wins; one after the command beats one before it
check '$SL --db a.db friction summary --db b.db --csv | grep -q "^tilt,1,0.212557,"'
check '$SL --db=b.db friction summary --csv | grep -q "^tilt,1,0.212557,"'
check '$SL friction --db a.db summary --csv | grep -q "^tilt,1,0.176327,"'
said 2 "shakelab: friction: option '--db' needs a value (see 'shakelab --help')" $SL friction summary --db
said 2 "shakelab: option '--db' needs a value (see 'shakelab --help')" $SL --db
# after "--" it is an operand: a record file called --db
printf '0\n0.1\n-0.05\n0\n' >./--db
check '$SL --db a.db motion import --name m --dt 0.01 -- --db | grep -q "^--db: single, 4 samples"'
check '[ "$(sqlite3 a.db "SELECT name FROM motion")" = "--db" ]'

# --- the man page: man(1) renders it, and each command's part names every
# option that command's --help names, and no other
if ! command -v man >/dev/null; then
    echo "help: man is not installed: the man page is not checked (SKIP)"
else
    MANWIDTH=80 LC_ALL=C MANPAGER=cat PAGER=cat man -l "$MAN" 2>man.err |
        sed 's/.\x08//g' >man.txt
    check '[ -s man.txt ] && [ ! -s man.err ]'
    [ -s man.err ] && cat man.err >&2
    check '[ "$(width man.txt)" -le 80 ]'
    # the parts: a subsection of COMMANDS starts at column 3 ("   motion
    # generate"); its text, down to the next, goes to part-NAME.txt
    mkdir parts
    awk '/^[A-Z]/ { on = 0; g = "" }
         /^COMMANDS$/ { on = 1; next }
         /^OPTIONS$/ { g = "parts/_options.txt"; print "" >g; next }
         on && /^   [a-z]/ { f = $0; sub(/^ +/, "", f); gsub(/ /, "_", f); f = "parts/" f ".txt"; print "" >f; next }
         on && f { print >f }
         g { print >g }' man.txt
    check '[ -s parts/_options.txt ]'
    # the global options: the "options" block of shakelab --help
    # lacking WANT GOT: the lines of WANT that GOT lacks (both sorted)
    lacking() { comm -23 <(printf '%s\n' $1) <(printf '%s\n' $2) | paste -sd' '; }
    main_opts=$($SL --help | awk '/^options/ { on = 1; next } on && /^$/ { exit } on' | options)
    got=$(options parts/_options.txt)
    miss=$(lacking "$main_opts" "$got") extra=$(lacking "$got" "$main_opts")
    if [ -z "$miss" ]; then ok; else no "the man page's OPTIONS lacks $miss (shakelab --help names it)"; fi
    if [ -z "$extra" ]; then ok; else no "the man page's OPTIONS names $extra, which shakelab --help does not"; fi
    for c in $CMDS; do
        subs=$(subcommands "$c")
        # the man page's part of c: "c" and every "c SUB"
        mine=$(ls parts | grep -E "^$c(_[a-z-]+)?\.txt$")
        if [ -z "$mine" ]; then no "the man page has no part for '$c' (shakelab --help lists it)"; continue; fi
        ok
        want=$( { $SL help "$c"; for s in $subs; do $SL help "$c" "$s"; done; } | options)
        got=$( (cd parts && options $mine))
        miss=$(lacking "$want" "$got") extra=$(lacking "$got" "$want")
        if [ -z "$miss" ]; then ok; else
            no "the man page lacks $miss in its part for '$c' (shakelab help $c ${subs:+[SUB] }names it)"
        fi
        if [ -z "$extra" ]; then ok; else
            no "the man page names $extra for '$c', which no 'shakelab help $c' page names"
        fi
        # a subcommand with a part of its own: exactly its own page's options
        for s in $subs; do
            [ -f "parts/${c}_$s.txt" ] || continue
            w=$($SL help "$c" "$s" | options) g=$(options "parts/${c}_$s.txt")
            if [ "$w" = "$g" ]; then ok; else
                no "the man page's '$c $s' names {$(echo $g)}, 'shakelab help $c $s' names {$(echo $w)}"
            fi
        done
    done
    # and no option anywhere in it that no help names
    all=$( { $SL --help; for c in $CMDS; do $SL help "$c"; for s in $(subcommands "$c"); do
        $SL help "$c" "$s"; done; done; } | options)
    extra=$(lacking "$(options man.txt)" "$all")
    if [ -z "$extra" ]; then ok; else no "the man page names $extra, which no --help names"; fi
fi

# --- bash completion: sourced in bash, completing as bash would on TAB
# (COMP_WORDS up to the cursor), shakelab found on PATH
completes() { # completes WORD...: the completions of the last word, sorted, on one line
    PATH="$(dirname "$SL"):$PATH" bash --norc -c '
        . "$1" || exit 1; shift
        COMP_WORDS=("$@"); COMP_CWORD=$(($# - 1))
        COMP_LINE="$*"; COMP_POINT=${#COMP_LINE}
        _shakelab shakelab "${COMP_WORDS[COMP_CWORD]}" "${COMP_WORDS[COMP_CWORD - 1]}"
        printf "%s\n" "${COMPREPLY[@]}"' _ "$COMPLETION" "$@" 2>compl.err | sort | paste -sd' '
}
is() { # is "WANT" WORD...: what completing WORD... gives
    local want=$1; shift
    local got; got=$(completes "$@")
    if [ "$got" = "$want" ]; then ok; else no "completing '$*<TAB>' gives '$got', want '$want'"; fi
}
is "record recover reduce report" shakelab re
is "--driver" shakelab record --dr
is "motion" shakelab mo
is "export generate import list" shakelab motion ""
is "--seed" shakelab motion generate --se
is "--normal --note" shakelab friction add pull --no
is "friction" shakelab --db x.db fri
is "friction" shakelab --db=x.db fri
is "motion" shakelab help mo
is "add summary" shakelab help friction ""
is "set show" shakelab runs s
is "exclude" shakelab runs ex
is "show" shakelab campaigns s
is "--csv" shakelab runs --cs
is "--db --help --version" shakelab --
is "sim:" shakelab record --driver si
is "" shakelab --db ""
check '[ ! -s compl.err ]'
check 'bash --norc -c ". \"$COMPLETION\" && complete -p shakelab" | grep -q -- "-F _shakelab shakelab$"'
# every command's options complete, as its help names them
for c in $CMDS; do
    [ "$c" = help ] && continue
    want=$( { $SL help "$c" | options; echo --db; echo --help; } | sort -u | paste -sd' ')
    is "$want" shakelab "$c" --
done

# --- meson installs both: the man page into man1, the completion as
# completions/shakelab
if [ -f "$BUILD/meson-info/intro-installed.json" ]; then
    check 'python3 - "$BUILD/meson-info/intro-installed.json" <<'\''PY'\''
import json, sys
to = list(json.load(open(sys.argv[1])).values())
assert any(t.endswith("/man1/shakelab.1") or t.endswith("/man1/shakelab.1.gz") for t in to), to
assert any(t.endswith("/completions/shakelab") for t in to), to
PY'
else
    no "no $BUILD/meson-info/intro-installed.json"
fi

finish help
