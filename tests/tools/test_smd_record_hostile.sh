#!/usr/bin/env bash
# smd-record on hostile live input: a stream header whose track extras nest 100,000 levels, piped
# into --device stdin, neither crashes nor blocks the next run. Alone it ends in exit 1 ("no sample
# was recorded", the line located in a warning) with no journal left; followed by records it is
# skipped and the take holds them; a line over 1 MiB is skipped the same way; then a run with the
# same -o records normally.
#   test_smd_record_hostile.sh TOOLS_DIR DATA_DIR
set -uo pipefail
tools=$1
record=$tools/smd-record
source "$(dirname "${BASH_SOURCE[0]}")/tool_support.sh"
need_python

# The hostile header, then (with an argument) two records of track "a" and a line of 2 MiB.
"$py" - "$scratch/deep.jsonl" <<'EOF'
import sys
depth = 100000
with open(sys.argv[1], "w") as out:
    out.write('{"format":"smd-stream/1","rate_hz":90,"tracks":[{"id":"a","extra":' + "[" * depth + "]" * depth + "}]}\n")
EOF
cp "$scratch/deep.jsonl" "$scratch/mixed.jsonl"
"$py" - "$scratch/mixed.jsonl" <<'EOF'
import sys
with open(sys.argv[1], "a") as out:
    out.write('{"track":"a","t":0.0,"p":[0,1,0],"q":[1,0,0,0]}\n')
    out.write('{"track":"a","t":0.5,"p":[0,1,0],"q":[1,0,0,0],"pad":"' + "x" * (2 << 20) + '"}\n')
    out.write('{"track":"a","t":1.0,"p":[0,1,0],"q":[1,0,0,0]}\n')
EOF

# --- the hostile header alone: exit 1, located, no journal ------------------------------------------
"$record" --device stdin -o "$scratch/take.smd.json" <"$scratch/deep.jsonl" 2>"$scratch/err"; rc=$?
[[ $rc -eq 1 ]] || fail "the hostile header alone should exit 1, got $rc: $(cat "$scratch/err")"
grep -q "warning: <stdin>: line 1: nesting deeper than 128 levels (at column 192) (line skipped)" "$scratch/err" ||
  fail "the hostile line is not located in a warning: $(cat "$scratch/err")"
grep -q "error: no sample was recorded (1 malformed line or message skipped)" "$scratch/err" ||
  fail "the error does not say why nothing was recorded: $(cat "$scratch/err")"
[[ -e "$scratch/take.smd.jsonl" ]] && fail "an empty journal was left behind"
[[ -e "$scratch/take.smd.json" ]] && fail "a take was written though nothing was recorded"

# --- the same -o works next: the hostile lines are skipped, the records kept ---------------------------
"$record" --device stdin -o "$scratch/take.smd.json" <"$scratch/mixed.jsonl" 2>"$scratch/err"; rc=$?
[[ $rc -eq 0 ]] || fail "the next run with the same -o should exit 0, got $rc: $(cat "$scratch/err")"
grep -q "<stdin>: line 1: nesting deeper than 128 levels" "$scratch/err" || fail "line 1 is not reported: $(cat "$scratch/err")"
grep -q "<stdin>: line 3: line longer than 1048576 bytes" "$scratch/err" ||
  fail "the over-long line is not reported: $(cat "$scratch/err")"
grep -q "malformed 2" "$scratch/err" || fail "the summary does not count 2 malformed lines: $(cat "$scratch/err")"
jq -e '.tracks | length == 1 and .[0].id == "a" and (.[0].samples | map(.[0])) == [0, 1]' "$scratch/take.smd.json" \
  >/dev/null || fail "the take does not hold the two records: $(head -c 300 "$scratch/take.smd.json")"
[[ -e "$scratch/take.smd.jsonl" ]] && fail "the journal was not removed after a good run"

# --- a journal left empty by a recording killed before its first sample does not block ----------------
: >"$scratch/killed.smd.jsonl"
tail -n 3 "$scratch/mixed.jsonl" | "$record" --device stdin -q -o "$scratch/killed.smd.json" 2>"$scratch/err"; rc=$?
[[ $rc -eq 0 ]] || fail "an empty stale journal should not block the run, got $rc: $(cat "$scratch/err")"
[[ -s "$scratch/killed.smd.json" ]] || fail "no take after taking over an empty journal"

echo "smd-record hostile input: $failures failure(s)"
[[ $failures -eq 0 ]]
