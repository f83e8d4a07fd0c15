#!/usr/bin/env bash
# Runs `scripts/reproduce --quick` against the built safefall and checks the generated report:
# every experiment's section, the paper-vs-ours and Table I tables, one CoM-track SVG per
# experiment and profile with its curves, no failed trial. Usage: reproduce_quick_test.sh BIN
set -euo pipefail
bin="$1"
root="$(cd "$(dirname "$0")/../.." && pwd)"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
help="$("$root/scripts/reproduce" --help)"
grep -q -- "--quick" <<<"$help"
"$root/scripts/reproduce" --quick --bin "$bin" --out "$tmp/reproduction.md" 2>"$tmp/progress"
report="$tmp/reproduction.md"
grep -q "^reproduce: \[1\]" "$tmp/progress"           # progress shown per trial
grep -q "(0 failed)" "$tmp/progress"
for heading in "## Table I" "## Paper vs ours" "## (1)" "## (2)" "## (3)" "## (4)" "## (5)"; do
  grep -qF "$heading" "$report" || { echo "missing section: $heading" >&2; exit 1; }
done
# A generated number in the paper-vs-ours table (measured with its prediction).
grep -Eq "^\| e2 \| lift_right \|.*\| -?[0-9]+° \(-?[0-9]+°\)" "$report"
# Every row that misses its aim (✗ or a failed trial in the paper-vs-ours table) is named in the
# known gaps.
gaps="$(sed -n '/^## Not reproduced/,$p' "$report")"
while IFS='|' read -r _ exp row _; do
  exp="$(xargs <<<"$exp")"
  row="$(xargs <<<"$row")"
  grep -qF "* $exp $row, " <<<"$gaps" || { echo "miss not explained: $exp $row" >&2; exit 1; }
done < <(sed -n '/^## Paper vs ours/,/^## (1)/p' "$report" | grep '^| e[0-9]' | grep -E '✗|failed')
for e in e1 e2 e3 e4 e5; do
  for p in ideal nao_hardware; do
    svg="$tmp/img/reproduction_${e}_${p}.svg"
    test -s "$svg" || { echo "missing $svg" >&2; exit 1; }
    grep -q "<polyline" "$svg"
    grep -qF "img/reproduction_${e}_${p}.svg" "$report"
  done
done
# Bad input: an unknown option is an error, a missing binary is reported.
if "$root/scripts/reproduce" --no-such-flag 2>/dev/null; then exit 1; fi
if "$root/scripts/reproduce" --quick --bin "$tmp/none" --out "$tmp/x.md" 2>/dev/null; then exit 1; fi
echo "reproduce --quick: ok"
