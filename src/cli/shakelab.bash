# shakelab.bash — bash completion for shakelab: its commands, subcommands
# and options, and the drivers after --driver.
#
# Nothing is listed here: each TAB asks the shakelab being completed (the
# one typed, else the one on PATH) for its help — `shakelab --help` for the
# commands, the usage lines of `shakelab help CMD` for the subcommands, the
# --options `shakelab help CMD [SUB]` names — so completion always agrees
# with the binary. meson installs it into bash-completion's folder as
# `shakelab`; without bash-completion, source it from ~/.bashrc.

# the commands: the "commands:" block of `shakelab --help`
_shakelab_commands()
{
    "$1" --help 2>/dev/null |
        awk '/^commands:/ { on = 1; next } on && /^  [a-z]/ { print $1; next } on { exit }'
}

# CMD's subcommands: SUB in its usage lines "usage: shakelab CMD SUB ..."
_shakelab_subcommands()
{
    "$1" help "$2" 2>/dev/null |
        sed -n "s/^\(usage: \|       \)shakelab $2 \([a-z][a-z-]*\).*/\2/p" | sort -u
}

# the --options a help text names
_shakelab_options()
{
    "$@" 2>/dev/null | grep -o -- '--[a-z0-9][a-z0-9-]*' | sort -u
}

_shakelab()
{
    local cur=${COMP_WORDS[COMP_CWORD]} prev=
    ((COMP_CWORD > 0)) && prev=${COMP_WORDS[COMP_CWORD - 1]}
    local sl=${COMP_WORDS[0]}
    [[ $sl == "~/"* ]] && sl=$HOME/${sl#"~/"}
    command -v -- "$sl" >/dev/null 2>&1 || return 0
    COMPREPLY=()

    # the command: the first word that is not an option, --db FILE skipped
    # (bash splits --db=FILE into --db, =, FILE)
    local i cmd= ci=0
    for ((i = 1; i < COMP_CWORD; i++)); do
        case ${COMP_WORDS[i]} in
        --db)
            [[ ${COMP_WORDS[i + 1]} == = ]] && ((i++))
            ((i++))
            ;;
        =) ((i++)) ;;
        -*) ;;
        *)
            cmd=${COMP_WORDS[i]} ci=$i
            break
            ;;
        esac
    done
    # a file after --db (an empty reply: bash's own file names)
    if [[ $prev == --db || ($prev == = && ${COMP_WORDS[COMP_CWORD - 2]} == --db) ]]; then
        return 0
    fi

    if [[ -z $cmd ]]; then
        if [[ $cur == -* ]]; then
            mapfile -t COMPREPLY < <(compgen -W "--db --help --version" -- "$cur")
        else
            mapfile -t COMPREPLY < <(compgen -W "$(_shakelab_commands "$sl")" -- "$cur")
        fi
        return 0
    fi

    # shakelab help COMMAND SUBCOMMAND
    if [[ $cmd == help ]]; then
        if ((COMP_CWORD == ci + 1)); then
            mapfile -t COMPREPLY < <(compgen -W "$(_shakelab_commands "$sl")" -- "$cur")
        elif ((COMP_CWORD == ci + 2)); then
            mapfile -t COMPREPLY < <(compgen -W \
                "$(_shakelab_subcommands "$sl" "${COMP_WORDS[ci + 1]}")" -- "$cur")
        fi
        return 0
    fi

    local subs sub=
    subs=$(_shakelab_subcommands "$sl" "$cmd")
    if [[ -n $subs ]] && ((COMP_CWORD == ci + 1)) && [[ $cur != -* ]]; then
        mapfile -t COMPREPLY < <(compgen -W "$subs" -- "$cur")
        return 0
    fi
    if [[ -n $subs ]] && ((COMP_CWORD > ci + 1)); then
        local w=${COMP_WORDS[ci + 1]}
        grep -qx -- "$w" <<<"$subs" && sub=$w
    fi

    if [[ $cur == -* ]]; then
        mapfile -t COMPREPLY < <(compgen -W "$( {
            _shakelab_options "$sl" help "$cmd" ${sub:+"$sub"}
            printf '%s\n' --help --db
        } | sort -u)" -- "$cur")
        return 0
    fi
    if [[ $prev == --driver ]]; then
        local drivers
        drivers=$("$sl" record --driver list 2>/dev/null | awk '{ print $1 ":" }')
        mapfile -t COMPREPLY < <(compgen -W "list $drivers" -- "$cur")
        [[ ${#COMPREPLY[@]} -eq 1 && ${COMPREPLY[0]} == *: ]] && compopt -o nospace 2>/dev/null
        return 0
    fi
    # operands and option values: bash's own file names
    return 0
}
complete -o default -F _shakelab shakelab
