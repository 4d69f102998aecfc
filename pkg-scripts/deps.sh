#!/usr/bin/env bash
# The dependency graph of src/: for each layer (a top-level module of the crate, `bin` for the
# command line), the other layers it uses (`use crate::X`, `crate::X::…` in code, `railvib::X`
# in src/bin), with the number of files that do; then every `cfg(target_arch …)` and every
# edge that the layering of src/lib.rs does not allow.
#   bash pkg-scripts/deps.sh           print the graph
#   bash pkg-scripts/deps.sh --check   print it and exit 1 if an edge is not allowed
# Only reads files (grep); runs in well under a second.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

CHECK=0
[ "${1:-}" = --check ] && CHECK=1

# What each layer may use (src/lib.rs, README "Repository layout"): downward only.
declare -A ALLOWED=(
    [params]=""
    [model]="params"
    [validation]="params model"
    [results]="params"
    [solver]="params model validation results"
    [analysis]=""
    [jobs]=""
    [palette]=""
    [report]="params model validation results solver analysis"
    [sweep]="params model validation results solver analysis report jobs"
    [study]="params model validation results solver analysis report jobs palette"
    [wasm]="*"
    [bin]="*"
    [lib]="*"
)

layer_of() {
    local f="${1#src/}"
    case "$f" in
        lib.rs) echo lib ;;
        bin/*) echo bin ;;
        */*) echo "${f%%/*}" ;;
        *) echo "${f%.rs}" ;;
    esac
}

declare -A EDGES=()
while IFS= read -r file; do
    from=$(layer_of "$file")
    if [ "$from" = bin ]; then pattern='railvib::[a-z_]+'; else pattern='(\$|\b)crate::[a-z_]+'; fi
    # Comments (//, //!, ///) do not count, nor a macro's call of itself (`$crate::name!`).
    for to in $(sed -E 's#^\s*//.*$##' "$file" | grep -oE "$pattern!?" | grep -v '!$' | sed -E 's/.*:://' | sort -u); do
        [ "$to" = "$from" ] && continue
        EDGES["$from $to"]=$((${EDGES["$from $to"]:-0} + 1))
    done
done < <(find src -name '*.rs' | sort)

echo "dependency graph of src/ (layer -> layer: files that use it)"
bad=0
for from in $(printf '%s\n' "${!EDGES[@]}" | cut -d' ' -f1 | sort -u); do
    line=""
    for key in $(printf '%s\n' "${!EDGES[@]}" | tr ' ' ':' | grep "^$from:" | sort); do
        to="${key#*:}"
        mark=""
        allowed="${ALLOWED[$from]-}"
        if [ "$allowed" != "*" ] && ! [[ " $allowed " == *" $to "* ]]; then
            mark=" (NOT ALLOWED)"
            bad=$((bad + 1))
        fi
        line="$line $to:${EDGES["$from $to"]}$mark"
    done
    printf '  %-10s ->%s\n' "$from" "$line"
done

echo "cfg(target_arch …) outside src/wasm and src/bin:"
cfgs=$(grep -rn 'cfg(.*target_arch' src --include='*.rs' | grep -v '^src/wasm/' | grep -v '^src/bin/' \
    | grep -vE '^[^:]+:[0-9]+:\s*//' || true)
if [ -n "$cfgs" ]; then
    echo "$cfgs" | sed 's/^/  /'
else
    echo "  none"
fi
echo "edges not allowed by the layering: $bad"
if [ "$CHECK" = 1 ] && [ "$bad" != 0 ]; then
    exit 1
fi
