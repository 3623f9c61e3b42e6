#!/usr/bin/env bash
# smd-record as a user meets it: help, version and usage errors (exit 2); a replay recorded exactly;
# kill -9 during a 1000 Hz replay loses at most the last 100 ms and --recover restores the rest;
# SIGINT / SIGTERM write the take and remove the journal; malformed stream lines counted, not fatal;
# a device failing mid-take keeps what came before and exits 1; no output at all on bad input; an
# existing journal is never overwritten; a UDP stream on 127.0.0.1 recorded exactly.
#   test_smd_record.sh TOOLS_DIR DATA_DIR
set -uo pipefail
tools=$1
record=$tools/smd-record
source "$(dirname "${BASH_SOURCE[0]}")/tool_support.sh"
need_python
pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill -9 "$pid" 2>/dev/null; done
  rm -rf "$scratch"
}
trap cleanup EXIT
now() { date +%s.%N; }
# Waits (at most 5 s) until the journal FILE holds a header and a record: the recording is running.
await_journal() {
  for _ in $(seq 500); do
    [[ -f "$1" && $(head -n 2 "$1" 2>/dev/null | wc -l) -ge 2 ]] && return 0
    sleep 0.01
  done
  return 1
}

# A take of TRACKS tracks at RATE Hz lasting SECONDS, with 17-digit numbers.
make_take() { # OUT RATE SECONDS TRACKS
  "$py" - "$@" <<'EOF'
import json, math, random, sys
out, rate, seconds, tracks = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), int(sys.argv[4])
rng = random.Random(5)
take = {"format": "smd-take/1", "rate_hz": rate, "device": "generator", "tracks": []}
for k in range(tracks):
    rows = []
    for i in range(int(rate * seconds)):
        a = rng.uniform(0, math.pi)
        rows.append([i / rate, rng.uniform(-1, 1), rng.uniform(0, 2), rng.uniform(-1, 1),
                     math.cos(a / 2), math.sin(a / 2), 0.0, 0.0])
    take["tracks"].append({"id": "prop-%d" % k, "samples": rows})
json.dump(take, open(out, "w"))
EOF
}
# Compares the samples of two takes exactly; with a third argument, only the first samples of the
# second (a prefix: what a crash kept). Prints the number of samples compared.
same_samples() { # GOT EXPECTED [prefix]
  "$py" - "$@" <<'EOF'
import json, sys
got, want = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
prefix = len(sys.argv) > 3
g = {t["id"]: t["samples"] for t in got["tracks"]}
w = {t["id"]: t["samples"] for t in want["tracks"]}
if set(g) != set(w): sys.exit("tracks %s, expected %s" % (sorted(g), sorted(w)))
n = 0
for k in w:
    expected = w[k][:len(g[k])] if prefix else w[k]
    if g[k] != expected: sys.exit("track %s: samples differ" % k)
    n += len(g[k])
print(n)
EOF
}

# --- usage -------------------------------------------------------------------------------------
"$record" --help >"$scratch/out" 2>&1 || fail "--help exits non-zero"
grep -q -- "--recover" "$scratch/out" || fail "--help does not list --recover"
"$record" --version >"$scratch/out" 2>&1 || fail "--version exits non-zero"
grep -qE '^smd-record [0-9]+\.[0-9]+' "$scratch/out" || fail "--version prints no version: $(cat "$scratch/out")"
"$record" --list-devices | grep -q '^udp:HOST:PORT' || fail "--list-devices lacks udp"
"$record" >/dev/null 2>&1; rc=$?
[[ $rc -eq 2 ]] || fail "no argument should be a usage error (2), got $rc"
for spec in "usb:1" "udp:99999" "replay:" "udp:host:x" ""; do
  "$record" -d "$spec" -o "$scratch/bad.smd.json" >/dev/null 2>"$scratch/err"; rc=$?
  [[ $rc -eq 2 ]] || fail "spec '$spec': expected exit 2, got $rc"
  grep -q "expected replay:FILE" "$scratch/err" || fail "spec '$spec': message lacks the expected forms: $(cat "$scratch/err")"
done
"$record" --track left -o "$scratch/bad.smd.json" >/dev/null 2>"$scratch/err"; rc=$?
[[ $rc -eq 2 ]] || fail "--track without = should exit 2, got $rc"
"$record" -d stdin >/dev/null 2>&1 </dev/null; rc=$?
[[ $rc -eq 2 ]] || fail "no -o should exit 2, got $rc"
ls "$scratch"/bad* >/dev/null 2>&1 && fail "usage errors left files: $(ls "$scratch")"

# --- replay, exactly -----------------------------------------------------------------------------
make_take "$scratch/in.smd.json" 1000 2 2
"$record" -d "replay:$scratch/in.smd.json" --speed 0 -o "$scratch/fast.smd.json" 2>"$scratch/err" ||
  fail "replay --speed 0 failed: $(cat "$scratch/err")"
n=$(same_samples "$scratch/fast.smd.json" "$scratch/in.smd.json") || fail "replay is not exact: $n"
[[ "$n" == 4000 ]] || fail "replay: $n samples, expected 4000"
[[ -e "$scratch/fast.smd.jsonl" ]] && fail "the journal was not removed"
jq -e '.rate_hz == 1000 and .device == "generator" and .format == "smd-take/1"' "$scratch/fast.smd.json" >/dev/null ||
  fail "replayed take: rate/device wrong: $(jq -c '{rate_hz, device}' "$scratch/fast.smd.json")"

# --- kill -9 during a 1000 Hz replay at real speed, then --recover ---------------------------------
make_take "$scratch/long.smd.json" 1000 8 1
"$record" -d "replay:$scratch/long.smd.json" --speed 1 -q -o "$scratch/crash.smd.json" &
pid=$!
pids+=("$pid")
await_journal "$scratch/crash.smd.jsonl" || fail "kill -9: the recording did not start"
sleep 1.5
kill -9 "$pid"
killed=$(now) # after the kill: an upper bound of the recording's length
wait "$pid" 2>/dev/null
[[ -e "$scratch/crash.smd.json" ]] && fail "kill -9 left a take (it should only leave the journal)"
[[ -s "$scratch/crash.smd.jsonl" ]] || fail "kill -9 left no journal"
"$record" --recover "$scratch/crash.smd.jsonl" 2>"$scratch/err" || fail "--recover failed: $(cat "$scratch/err")"
[[ -s "$scratch/crash.smd.json" ]] || fail "--recover wrote no take"
n=$(same_samples "$scratch/crash.smd.json" "$scratch/long.smd.json" prefix) || fail "recovered samples differ: $n"
# The journal's header says when the recording started: what it holds reaches to within 100 ms of the kill.
"$py" - "$scratch/crash.smd.jsonl" "$scratch/crash.smd.json" "$killed" <<'EOF' || fail "kill -9 lost more than 100 ms"
import json, sys
header = json.loads(open(sys.argv[1]).readline())
take = json.load(open(sys.argv[2]))
samples = take["tracks"][0]["samples"]
elapsed = float(sys.argv[3]) - header["start_unix_s"]
lost = elapsed - samples[-1][0]
print("kill -9 after %.3f s of recording: %d samples kept, last at %.3f s, %.1f ms lost" %
      (elapsed, len(samples), samples[-1][0], 1000 * lost))
assert elapsed > 0.5, "the recording had hardly started"
assert lost <= 0.100 + 0.002, lost  # 100 ms, + the start time's rounding to 1 ms
assert len(samples) >= 1000 * (elapsed - 0.1) - 2, len(samples)
assert abs(take["rate_hz"] - 1000) < 1, take["rate_hz"]
EOF
# A cut last line (a crash mid-write) is tolerated and reported.
head -c -7 "$scratch/crash.smd.jsonl" >"$scratch/cut.smd.jsonl"
"$record" --recover "$scratch/cut.smd.jsonl" -o "$scratch/cut.smd.json" 2>"$scratch/err" ||
  fail "--recover of a cut journal failed: $(cat "$scratch/err")"
grep -q "truncated" "$scratch/err" || fail "the cut last line was not reported: $(cat "$scratch/err")"
"$record" --recover "$scratch/nothing.smd.jsonl" 2>"$scratch/err"; rc=$?
[[ $rc -eq 1 ]] || fail "--recover of a missing journal should exit 1, got $rc"

# --- an existing journal is never overwritten ----------------------------------------------------
cp "$scratch/crash.smd.jsonl" "$scratch/again.smd.jsonl"
"$record" -d "replay:$scratch/in.smd.json" --speed 0 -o "$scratch/again.smd.json" 2>"$scratch/err"; rc=$?
[[ $rc -eq 1 ]] || fail "an existing journal should exit 1, got $rc"
grep -q -- "--recover" "$scratch/err" || fail "the existing-journal message does not say --recover: $(cat "$scratch/err")"
cmp -s "$scratch/crash.smd.jsonl" "$scratch/again.smd.jsonl" || fail "the existing journal was changed"
[[ -e "$scratch/again.smd.json" ]] && fail "an existing journal: a take was written"

# --- SIGINT and SIGTERM write the take and remove the journal -----------------------------------------
for sig in INT TERM; do
  "$record" -d "replay:$scratch/long.smd.json" -q -o "$scratch/sig$sig.smd.json" &
  pid=$!
  pids+=("$pid")
  await_journal "$scratch/sig$sig.smd.jsonl" || fail "SIG$sig: the recording did not start"
  sleep 0.6
  kill -s $sig "$pid"
  wait "$pid"; rc=$?
  [[ $rc -eq 0 ]] || fail "SIG$sig: exit $rc"
  [[ -e "$scratch/sig$sig.smd.jsonl" ]] && fail "SIG$sig: the journal was not removed"
  n=$(same_samples "$scratch/sig$sig.smd.json" "$scratch/long.smd.json" prefix) || fail "SIG$sig: samples differ: $n"
  [[ $n -ge 500 && $n -le 1500 ]] || fail "SIG$sig after 0.6 s: $n samples"
done

# --- --duration ------------------------------------------------------------------------------
start=$(now)
"$record" -d "replay:$scratch/long.smd.json" --duration 0.5 -q -o "$scratch/dur.smd.json" || fail "--duration failed"
n=$(same_samples "$scratch/dur.smd.json" "$scratch/long.smd.json" prefix) || fail "--duration: samples differ"
"$py" -c "import sys; e=$(now)-$start; sys.exit(0 if 0.45 < e < 3 else 'took %.2f s' % e)" || fail "--duration 0.5 took too long"
[[ $n -ge 400 && $n -le 510 ]] || fail "--duration 0.5 at 1000 Hz: $n samples"

# --- the live status line: on a terminal only -----------------------------------------------------
if command -v script >/dev/null; then
  script -qec "'$record' -d 'replay:$scratch/long.smd.json' --duration 0.8 -o '$scratch/tty.smd.json'" /dev/null \
    >"$scratch/tty.out" 2>&1 || fail "recording on a terminal failed: $(cat "$scratch/tty.out")"
  grep -qE 'prop-0 [0-9]+/s \| [0-9]+ samples \| dropouts 0' "$scratch/tty.out" ||
    fail "no live status line on a terminal: $(cat -v "$scratch/tty.out")"
  "$record" -d "replay:$scratch/long.smd.json" --duration 0.3 -o "$scratch/notty.smd.json" 2>"$scratch/err" ||
    fail "recording without a terminal failed"
  grep -q $'\r' "$scratch/err" && fail "a status line was drawn on a non-terminal: $(cat -v "$scratch/err")"
else
  echo "note: script(1) not installed: the terminal status line is not checked"
fi

# --- stdin with malformed lines: counted, reported, not fatal ----------------------------------------
{
  echo '{"format":"smd-stream/1","rate_hz":100,"tracks":[{"id":"wand","character":"witch"}]}'
  echo '{"track":"wand","t":0.00,"p":[0,1,0],"q":[1,0,0,0]}'
  echo 'garbage'
  echo '{"track":"wand","t":0.01,"p":[0,1,0],"q":[1,0,0,0]}'
  echo '{"track":"wand","t":0.02,"p":[0,1],"q":[1,0,0,0]}'
  printf '%s' '{"track":"wand","t":0.03,"p":[0,1,0],"q":[1,0,0,0]}'
} | "$record" -d stdin -o "$scratch/stdin.smd.json" 2>"$scratch/err"; rc=$?
[[ $rc -eq 0 ]] || fail "stdin with malformed lines: exit $rc: $(cat "$scratch/err")"
jq -e '.tracks[0].id == "wand" and .tracks[0].character == "witch" and (.tracks[0].samples | length) == 3' \
  "$scratch/stdin.smd.json" >/dev/null || fail "stdin take wrong: $(cat "$scratch/stdin.smd.json")"
grep -q "malformed 2" "$scratch/err" || fail "the malformed lines are not counted: $(cat "$scratch/err")"
grep -q "<stdin>: line 3" "$scratch/err" || fail "a malformed line is not located: $(cat "$scratch/err")"
printf 'nothing good\n' | "$record" -d stdin -o "$scratch/empty.smd.json" 2>"$scratch/err"; rc=$?
[[ $rc -eq 1 ]] || fail "a stream without samples should exit 1, got $rc"
[[ -e "$scratch/empty.smd.json" || -e "$scratch/empty.smd.jsonl" ]] && fail "a stream without samples left files"

# --- a device failing mid-take: what came before is kept, exit 1 ------------------------------------
"$py" - "$scratch/in.smd.json" "$scratch/broken-capture.smd.jsonl" <<'EOF'
import json, sys
take = json.load(open(sys.argv[1]))
with open(sys.argv[2], "w") as out:
    out.write(json.dumps({"format": "smd-stream/1", "rate_hz": 1000}) + "\n")
    for i, r in enumerate(take["tracks"][0]["samples"]):
        if i == 1500: out.write('{"track": "prop-0", "t": oops\n')
        out.write(json.dumps({"track": "prop-0", "t": r[0], "p": r[1:4], "q": r[4:8]}) + "\n")
EOF
"$record" -d "replay:$scratch/broken-capture.smd.jsonl" --speed 0 -o "$scratch/broken.smd.json" 2>"$scratch/err"; rc=$?
[[ $rc -eq 1 ]] || fail "a device failing mid-take should exit 1, got $rc"
grep -q "broken-capture.smd.jsonl: line 1502" "$scratch/err" || fail "the failure is not located: $(cat "$scratch/err")"
grep -q "keeps what was captured" "$scratch/err" || fail "the failure message does not say the take is kept"
jq -e '(.tracks[0].samples | length) == 1500' "$scratch/broken.smd.json" >/dev/null ||
  fail "the take does not keep the 1500 samples before the failure"
[[ -e "$scratch/broken.smd.jsonl" ]] && fail "the journal was not removed after a device failure"

# --- no output at all on bad input -----------------------------------------------------------------
"$record" -d "replay:$scratch/missing.smd.json" -o "$scratch/none.smd.json" 2>"$scratch/err"; rc=$?
[[ $rc -eq 1 ]] || fail "a missing replay file should exit 1, got $rc"
grep -q "missing.smd.json" "$scratch/err" || fail "the missing file is not named: $(cat "$scratch/err")"
echo '{"format":"smd-take/1","rate_hz":90,"tracks":[]}' >"$scratch/invalid.smd.json"
"$record" -d "replay:$scratch/invalid.smd.json" -o "$scratch/none.smd.json" 2>"$scratch/err"; rc=$?
[[ $rc -eq 1 ]] || fail "an invalid replay file should exit 1, got $rc"
"$record" -d "replay:$scratch/in.smd.json" -o "$scratch/no/such/dir/x.smd.json" 2>"$scratch/err"; rc=$?
[[ $rc -eq 1 ]] || fail "an unwritable output should exit 1, got $rc"
ls "$scratch"/none* "$scratch"/.none* >/dev/null 2>&1 && fail "bad input left files: $(ls -a "$scratch")"

# --- a UDP stream on 127.0.0.1, two tracks, recorded exactly ------------------------------------------
port=$("$py" -c 'import socket; s=socket.socket(socket.AF_INET, socket.SOCK_DGRAM); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
"$record" -d "udp:$port" -o "$scratch/udp.smd.json" 2>"$scratch/udp.err" &
pid=$!
pids+=("$pid")
"$py" - "$scratch/in.smd.json" "$port" "$scratch/udp.err" <<'EOF' || fail "sending over UDP failed"
import json, socket, sys, time
take = json.load(open(sys.argv[1]))
deadline = time.time() + 5
while "recording from" not in open(sys.argv[3]).read():  # the socket is bound
    if time.time() > deadline: sys.exit("smd-record did not start")
    time.sleep(0.01)
lines = [json.dumps({"track": t["id"], "t": r[0], "p": r[1:4], "q": r[4:8]}) for t in take["tracks"] for r in t["samples"]]
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
for i in range(0, len(lines), 4):  # four lines a datagram, paced
    s.sendto("\n".join(lines[i:i + 4]).encode(), ("127.0.0.1", int(sys.argv[2])))
    if i % 200 == 0: time.sleep(0.002)
EOF
sleep 0.3
kill -s INT "$pid"
wait "$pid"; rc=$?
[[ $rc -eq 0 ]] || fail "udp recording: exit $rc: $(cat "$scratch/udp.err")"
n=$(same_samples "$scratch/udp.smd.json" "$scratch/in.smd.json") || fail "the UDP recording is not exact: $n"

echo "smd-record: $failures failure(s)"
[[ $failures -eq 0 ]]
