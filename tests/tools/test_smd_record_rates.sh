#!/usr/bin/env bash
# Takes record the measured rate_hz, and the recognizer's sensitivity follows it: the same doodle
# synthesized at 90 Hz and at 200 Hz, each recorded through smd-record (a replay at --speed 0 whose
# take declares a wrong nominal rate), gives takes whose rate_hz is the measured one, and
# smd-recognize finds the same actions in both. The sensitivity α is a duration (samples =
# round(α_seconds × rate_hz)): a 200 Hz take read as if it were 90 Hz is segmented differently.
#   test_smd_record_rates.sh TOOLS_DIR DATA_DIR
set -uo pipefail
tools=$1
data=$2
record=$tools/smd-record
synth=$tools/smd-synth
recognize=$tools/smd-recognize
source "$(dirname "${BASH_SOURCE[0]}")/tool_support.sh"
need_python
script=$data/scripts/story.script.json
want=$(jq -r '.tracks[0].actions | map(.action) | join(",")' "$script")

# The recorder's rule (recorder.hpp): per track (n − 1) / (t_last − t_first), the mean over tracks,
# to 1 mHz.
measured_rate() { # TAKE
  "$py" - "$1" <<'EOF'
import json, sys
take = json.load(open(sys.argv[1]))
rates = [(len(t["samples"]) - 1) / (t["samples"][-1][0] - t["samples"][0][0]) for t in take["tracks"] if len(t["samples"]) > 1]
print(round(sum(rates) / len(rates), 3))
EOF
}

for rate in 90 200; do
  jq ".rate_hz = $rate" "$script" >"$scratch/story-$rate.script.json"
  "$synth" --human --seed 4 "$scratch/story-$rate.script.json" -o "$scratch/synth-$rate.smd.json" 2>"$scratch/err" ||
    fail "synth at $rate Hz failed: $(cat "$scratch/err")"
  # A nominal rate that is wrong: the recorded take must say what was measured, not this.
  jq '.rate_hz = 50' "$scratch/synth-$rate.smd.json" >"$scratch/nominal-$rate.smd.json"
  "$record" -d "replay:$scratch/nominal-$rate.smd.json" --speed 0 -q -o "$scratch/rec-$rate.smd.json" 2>"$scratch/err" ||
    fail "recording the $rate Hz replay failed: $(cat "$scratch/err")"
  got_rate=$(jq '.rate_hz' "$scratch/rec-$rate.smd.json")
  expected_rate=$(measured_rate "$scratch/rec-$rate.smd.json")
  "$py" -c "import sys; g, e, r = map(float, sys.argv[1:]); sys.exit(0 if g == e and abs(g - r) < 0.005 * r else 1)" \
    "$got_rate" "$expected_rate" "$rate" || fail "$rate Hz: the take says rate_hz $got_rate, measured $expected_rate"
  "$recognize" "$scratch/rec-$rate.smd.json" -o "$scratch/rec-$rate.actions.json" 2>"$scratch/err" ||
    fail "recognizing the $rate Hz take failed: $(cat "$scratch/err")"
  got=$(jq -r '.tracks[0].actions | map(.action) | join(",")' "$scratch/rec-$rate.actions.json")
  eval "actions_$rate=\$got"
  [[ "$got" == "$want" ]] || fail "$rate Hz: recognized [$got], scripted [$want]"
done
[[ "$actions_90" == "$actions_200" ]] || fail "90 Hz and 200 Hz disagree: [$actions_90] / [$actions_200]"

# The sensitivity follows the recorded rate (the track's measured_rate_hz, else the take's rate_hz):
# the 200 Hz take labelled 90 Hz runs α over 5 samples (25 ms) instead of 11 (55 ms), and segments
# into more tokens (about twice as many).
jq -e '.tracks[0].measured_rate_hz == 200' "$scratch/rec-200.smd.json" >/dev/null ||
  fail "the 200 Hz track does not record its measured rate"
jq '.rate_hz = 90 | .tracks[].measured_rate_hz = 90' "$scratch/rec-200.smd.json" >"$scratch/mislabelled.smd.json"
"$recognize" "$scratch/mislabelled.smd.json" --tokens -o "$scratch/mislabelled.actions.json" 2>/dev/null
"$recognize" "$scratch/rec-200.smd.json" --tokens -o "$scratch/rec-200.tokens.json" 2>/dev/null ||
  fail "recognizing with --tokens failed"
right=$(jq '.tracks[0].tokens | length' "$scratch/rec-200.tokens.json")
wrong=$(jq '.tracks[0].tokens | length' "$scratch/mislabelled.actions.json" 2>/dev/null || echo 0)
[[ $wrong -gt $right ]] || fail "labelled 90 Hz, the 200 Hz take gives $wrong tokens, not more than its $right"

# A libsurvive recording (gzip, two objects at 120 Hz among IMU lines, one bad POSE line) recorded
# with --speed 0: one track per codename, the measured rate, the bad line located.
"$py" - "$scratch/take.rec.gz" <<'EOF'
import gzip, math, sys
with gzip.open(sys.argv[1], "wt", newline="") as f:
    f.write("0.000000 OPTION record s take.rec.gz\n")
    for i in range(240):
        for code, offset in (("T20", 0.0), ("WM0", 0.002)):
            t, a = 2.0 + i / 120.0 + offset, 0.01 * i
            f.write("%0.6f %s POSE %0.6f 0.200000 %0.6f %0.6f 0.000000 0.000000 %0.6f\r\n"
                    % (t, code, math.sin(a), 1.0 + a, math.cos(a / 2), math.sin(a / 2)))
            f.write("%0.6f %s i 255 1 0.1 0.2 9.8 0 0 0 0 0 0 0\r\n" % (t + 0.001, code))
    f.write("5.000000 WM0 POSE 1 2 3\r\n")
EOF
"$record" -d "survive-rec:$scratch/take.rec.gz" --speed 0 -o "$scratch/survive.smd.json" 2>"$scratch/err" ||
  fail "recording a libsurvive recording failed: $(cat "$scratch/err")"
jq -e '[.tracks[].id] == ["T20", "WM0"] and [.tracks[].samples | length] == [240, 240] and .rate_hz == 120' \
  "$scratch/survive.smd.json" >/dev/null ||
  fail "survive-rec take wrong: $(jq -c '{rate_hz, ids: [.tracks[].id]}' "$scratch/survive.smd.json")"
# The first pose, 1 m up in libsurvive's Z-up world, is 1 m up in ours (+Y), turned −90° about X.
jq -e '.tracks[0].samples[0] == [2, 0, 1, -0.2, 0.7071067811865476, -0.7071067811865476, 0, 0]' \
  "$scratch/survive.smd.json" >/dev/null ||
  fail "survive-rec frame: $(jq -c '.tracks[0].samples[0]' "$scratch/survive.smd.json")"
grep -q "take.rec.gz: line 962: POSE line of 6 fields" "$scratch/err" ||
  fail "the bad POSE line is not located: $(cat "$scratch/err")"
grep -q "malformed 1" "$scratch/err" || fail "the bad POSE line is not counted: $(cat "$scratch/err")"

# OSC trackers at about 100 Hz for 0.8 s (datagrams built here, byte by byte): the take's rate is the
# one measured from the arrival times.
port=$("$py" -c 'import socket; s=socket.socket(socket.AF_INET, socket.SOCK_DGRAM); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
"$record" -d "osc:$port" -o "$scratch/osc.smd.json" 2>"$scratch/osc.err" &
pid=$!
"$py" - "$port" "$scratch/osc.err" <<'EOF' || fail "sending OSC failed"
import socket, struct, sys, time
def pad(b): return b + b"\0" * (4 - len(b) % 4)
def message(path, *v): return pad(path.encode()) + pad(b",fff") + struct.pack(">3f", *v)
deadline = time.time() + 5
while "recording from" not in open(sys.argv[2]).read():  # the socket is bound
    if time.time() > deadline: sys.exit("smd-record did not start")
    time.sleep(0.01)
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
start = time.time()
for i in range(80):
    while time.time() < start + i / 100.0: time.sleep(0.001)
    s.sendto(message("/tracking/trackers/1/position", 0.01 * i, 1.0, 0.5), ("127.0.0.1", int(sys.argv[1])))
    s.sendto(message("/tracking/trackers/1/rotation", 0.0, 90.0, 0.0), ("127.0.0.1", int(sys.argv[1])))
EOF
sleep 0.2
kill -s INT "$pid"
wait "$pid"; rc=$?
[[ $rc -eq 0 ]] || fail "osc recording: exit $rc: $(cat "$scratch/osc.err")"
jq -e '.tracks[0].id == "tracker-1" and (.tracks[0].samples | length) == 80 and .rate_hz > 80 and .rate_hz < 125' \
  "$scratch/osc.smd.json" >/dev/null ||
  fail "osc take wrong: $(jq -c '{rate_hz, ids: [.tracks[].id], n: [.tracks[].samples | length]}' "$scratch/osc.smd.json")"
jq -e '.tracks[0].samples[1][1:4] == [0.009999999776482582, 1, -0.5]' "$scratch/osc.smd.json" >/dev/null ||
  fail "osc position not mirrored: $(jq -c '.tracks[0].samples[1]' "$scratch/osc.smd.json")"

echo "smd-record rates: $failures failure(s)"
[[ $failures -eq 0 ]]
