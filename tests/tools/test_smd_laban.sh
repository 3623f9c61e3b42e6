#!/usr/bin/env bash
# smd-laban as a user meets it. fit-hmm: the library's result (tests/data/laban/fit_hmm_expected.json,
# which test_hmm_classifier.cpp checks against fit()), --init with 0 iterations returns the given
# parameters, training resumed from a written model continues exactly, the log-likelihood history
# never decreases, --tol -1 runs every iteration, --init disagreeing with --states / --topology /
# --covariance is a usage error, bad data names the file, and no failed run leaves its output.
# features: per-sample signals and the 50 statistics of a take segment. train / eval: the Drive and
# Element HMM classifiers on rendered Effort gestures (smd-synth --effort), one performer trains and
# the other tests; a class without examples is named; the model file is checked when read. mocap:
# Effort-labelled gestures from a character's clips, trained into a logistic model with the generator's.
#   test_smd_laban.sh TOOLS_DIR DATA_DIR
set -uo pipefail
tools=$1
data=$2
laban=$tools/smd-laban
source "$(dirname "${BASH_SOURCE[0]}")/tool_support.sh"
seqs=$data/laban/fit_hmm_data.json
expected=$data/laban/fit_hmm_expected.json

"$laban" --help | grep -q "fit-hmm" || fail "--help does not list fit-hmm"
"$laban" fit-hmm --help | grep -q -- "--topology" || fail "fit-hmm --help does not list --topology"
"$laban" --version | grep -qE '^smd-laban [0-9]+\.' || fail "--version"
"$laban" >/dev/null 2>&1; rc=$?
[[ $rc -eq 2 ]] || fail "no subcommand should be a usage error (2), got $rc"

# Close enough: every number of two JSON documents within 1e-9 (relative), same shape.
same_numbers() {
  jq -n --slurpfile a "$1" --slurpfile b "$2" '
    [$a[0], $b[0]] | map([paths(numbers) as $p | {p: $p, v: getpath($p)}]) as [$x, $y]
    | ($x | length) == ($y | length) and
      ([range($x | length)] | all(. as $i | $x[$i].p == $y[$i].p and
        (($x[$i].v - $y[$i].v) | fabs) <= 1e-9 * ([1, ($y[$i].v | fabs)] | max)))' | grep -q true
}
nondecreasing() {
  jq -e '.log_likelihood_history | . as $h |
         all(range(1; length); $h[.] >= $h[. - 1] - 1e-9 * ($h[. - 1] | fabs))' "$1" >/dev/null
}

# The library's result.
"$laban" fit-hmm "$seqs" --states 3 --topology ergodic --iterations 8 --tol -1 -o "$scratch/fit.json" ||
  fail "fit-hmm failed"
same_numbers "$scratch/fit.json" "$expected" || fail "fit-hmm differs from the library's fit (fit_hmm_expected.json)"
jq -e '.format == "smd-hmm/1" and .covariance == "diag" and (.log_likelihood_history | length) == 9' \
  "$scratch/fit.json" >/dev/null || fail "--tol -1 should run all 8 iterations (9 history entries)"
nondecreasing "$scratch/fit.json" || fail "log-likelihood decreased: $(jq -c .log_likelihood_history "$scratch/fit.json")"
# A positive tolerance stops early on this easy data.
"$laban" fit-hmm "$seqs" --states 3 --topology ergodic --iterations 50 --tol 1e-3 -o "$scratch/tol.json" ||
  fail "fit-hmm --tol failed"
jq -e '(.log_likelihood_history | length) < 51' "$scratch/tol.json" >/dev/null || fail "--tol 1e-3 did not stop early"

# --init with 0 iterations: the same parameters, and one history entry.
"$laban" fit-hmm "$seqs" --init "$scratch/fit.json" --iterations 0 -o "$scratch/same.json" || fail "--init K=0 failed"
[[ "$(jq -cS 'del(.log_likelihood_history)' "$scratch/same.json")" == \
   "$(jq -cS 'del(.log_likelihood_history)' "$scratch/fit.json")" ]] || fail "--init with 0 iterations changed the model"
jq -e '(.log_likelihood_history | length) == 1' "$scratch/same.json" >/dev/null || fail "K=0 history length"
# 3 iterations, then 5 more from the written model, equal 8 at once (training starts exactly there).
"$laban" fit-hmm "$seqs" --states 3 --topology ergodic --iterations 3 --tol -1 -o "$scratch/three.json" -q &&
  "$laban" fit-hmm "$seqs" --init "$scratch/three.json" --states 3 --topology ergodic --iterations 5 --tol -1 \
    -o "$scratch/resumed.json" || fail "resumed training failed"
[[ "$(jq -c 'del(.log_likelihood_history)' "$scratch/resumed.json")" == \
   "$(jq -c 'del(.log_likelihood_history)' "$scratch/fit.json")" ]] || fail "3 + 5 iterations differ from 8"
# Left-to-right and full covariance.
"$laban" fit-hmm "$seqs" --states 3 --topology left-right --covariance full --iterations 10 -o "$scratch/lr.json" ||
  fail "left-right full fit failed"
jq -e '.covariance == "full" and .start == [1, 0, 0] and .trans[0][2] == 0 and .trans[2] == [0, 0, 1]' \
  "$scratch/lr.json" >/dev/null || fail "left-to-right structure lost: $(jq -c '{start, trans}' "$scratch/lr.json")"
nondecreasing "$scratch/lr.json" || fail "full-covariance log-likelihood decreased"

# Usage errors (2), nothing written.
for args in "--states 3 --topology ergodic -o $scratch/u.json" \
            "--states 3 --iterations 2 -o $scratch/u.json" \
            "--states 3 --topology ergodic --iterations 2" \
            "--states 3 --topology sideways --iterations 2 -o $scratch/u.json" \
            "--init $scratch/fit.json --states 4 --iterations 2 -o $scratch/u.json" \
            "--init $scratch/fit.json --topology left-right --iterations 2 -o $scratch/u.json" \
            "--init $scratch/lr.json --covariance diag --iterations 2 -o $scratch/u.json"; do
  # shellcheck disable=SC2086
  "$laban" fit-hmm "$seqs" $args >/dev/null 2>"$scratch/err"; rc=$?
  [[ $rc -eq 2 ]] || fail "fit-hmm $args: expected usage error 2, got $rc"
done
"$laban" fit-hmm "$seqs" --init "$scratch/fit.json" --states 4 --iterations 2 -o "$scratch/u.json" 2>"$scratch/err"
grep -q "states 4 disagrees with .*fit.json, which has 3 states; omit --states with --init" "$scratch/err" ||
  fail "--states mismatch message: $(cat "$scratch/err")"
"$laban" fit-hmm "$seqs" --init "$scratch/fit.json" --topology left-right --iterations 2 -o "$scratch/u.json" \
  2>"$scratch/err"
grep -q "topology left-right disagrees with .*fit.json, whose transitions are ergodic" "$scratch/err" ||
  fail "--topology mismatch message: $(cat "$scratch/err")"
[[ -e "$scratch/u.json" ]] && fail "a usage error left its output"

# Bad input (1), the file named, nothing written.
printf '{"sequences": [[[1, 2], [3, 4]], [[5, 6], [7]]]}' >"$scratch/ragged.json"
"$laban" fit-hmm "$scratch/ragged.json" --states 1 --topology ergodic --iterations 2 -o "$scratch/out.json" \
  2>"$scratch/err"; rc=$?
[[ $rc -eq 1 ]] || fail "ragged data should exit 1, got $rc"
grep -q "ragged.json: line 1, column 43: sequences\[1\]\[1\]: has 1 entries, expected 2" "$scratch/err" || fail "ragged: $(cat "$scratch/err")"
printf '{"sequences": [[[1, 2], [3, 4' >"$scratch/cut.json"
"$laban" fit-hmm "$scratch/cut.json" --states 1 --topology ergodic --iterations 2 -o "$scratch/out.json" \
  2>"$scratch/err"; rc=$?
[[ $rc -eq 1 ]] && grep -q "cut.json" "$scratch/err" || fail "truncated data: $rc $(cat "$scratch/err")"
printf '{"sequences": [[[1], [2], [3]], [[4], [5]]]}' >"$scratch/short.json"
"$laban" fit-hmm "$scratch/short.json" --states 3 --topology left-right --iterations 2 -o "$scratch/out.json" \
  2>"$scratch/err"; rc=$?
[[ $rc -eq 1 ]] && grep -q "short.json: sequence 1: has 2 frames, fewer than the 3 states" "$scratch/err" ||
  fail "short sequence: $rc $(cat "$scratch/err")"
printf '{"sequences": [[[1], [2], [3]]]}' >"$scratch/one_d.json"
"$laban" fit-hmm "$scratch/one_d.json" --init "$scratch/fit.json" --iterations 2 -o "$scratch/out.json" \
  2>"$scratch/err"; rc=$?
[[ $rc -eq 1 ]] && grep -q "one_d.json: sequence 0: has 1 features, expected 2" "$scratch/err" ||
  fail "dimension mismatch: $rc $(cat "$scratch/err")"
jq '.trans[0][0] = 2' "$scratch/fit.json" >"$scratch/badmodel.json"
"$laban" fit-hmm "$seqs" --init "$scratch/badmodel.json" --iterations 2 -o "$scratch/out.json" 2>"$scratch/err"; rc=$?
[[ $rc -eq 1 ]] && grep -q "badmodel.json: line [0-9]*, column [0-9]*: trans\[0\]" "$scratch/err" || fail "bad model: $rc $(cat "$scratch/err")"
"$laban" fit-hmm "$scratch/missing.json" --states 2 --topology ergodic --iterations 2 -o "$scratch/out.json" \
  2>"$scratch/err"; rc=$?
[[ $rc -eq 1 ]] && grep -q "missing.json" "$scratch/err" || fail "missing data file: $rc $(cat "$scratch/err")"
[[ -e "$scratch/out.json" ]] && fail "a failed run left its output"
# Standard input.
"$laban" fit-hmm - --states 2 --topology ergodic --iterations 1 -o - <"$seqs" | jq -e '.format == "smd-hmm/1"' \
  >/dev/null || fail "fit-hmm from standard input"

# features: per-sample signals of a segment, in fit-hmm's data format, and the statistics.
take=$data/../../data/examples/main.smd.json
"$laban" features "$take" --first 2 --last 9 -o "$scratch/f.json" || fail "features failed"
jq -e '(.names | length) == 25 and (.sequences | length) == 1 and (.sequences[0] | length) == 8 and
       (.sequences[0][0] | length) == 25 and .first == 2 and .last == 9' "$scratch/f.json" >/dev/null ||
  fail "features: $(jq -c '{names: (.names | length), first, last}' "$scratch/f.json")"
"$laban" features "$take" --sets euclidean+equi-affine -o "$scratch/f2.json" || fail "features --sets failed"
jq -e '.names[0] == "speed" and (.names | length) == 7 and .sets == "euclidean+equi-affine"' "$scratch/f2.json" \
  >/dev/null || fail "features --sets: $(jq -c .names "$scratch/f2.json")"
"$laban" fit-hmm "$scratch/f2.json" --states 2 --topology left-right --iterations 3 -q -o "$scratch/f2.hmm.json" ||
  fail "fit-hmm does not read the features output"
# A 2-state left-right model over the 7 features, trained 3 iterations without losing likelihood.
jq -e '.format == "smd-hmm/1" and (.means | length) == 2 and (.means[0] | length) == 7 and
       .trans[1][0] == 0 and (.log_likelihood_history | length) >= 2 and
       ([.log_likelihood_history as $h | range(1; $h | length) | $h[.] >= $h[. - 1] - 1e-6] | all)' \
  "$scratch/f2.hmm.json" >/dev/null ||
  fail "fit-hmm on the features: $(jq -c '{format, states: (.means | length), dim: (.means[0] | length), trans, log_likelihood_history}' "$scratch/f2.hmm.json")"
"$laban" features "$take" --stats -o "$scratch/s.json" || fail "features --stats failed"
jq -e '(.names | length) == 50 and (.statistics | length) == 50 and .names[0] == "speed_mean"' "$scratch/s.json" \
  >/dev/null || fail "features --stats: $(jq -c '.names[0:2]' "$scratch/s.json")"
"$laban" features "$take" --first 2 -o "$scratch/x.json" >/dev/null 2>&1; rc=$?
[[ $rc -eq 2 ]] || fail "--first without --last should be a usage error, got $rc"
"$laban" features "$take" --first 2 --last 100000 -o "$scratch/x.json" 2>"$scratch/err"; rc=$?
[[ $rc -eq 1 ]] && grep -q "main.smd.json.*not inside" "$scratch/err" || fail "range out of the track: $rc $(cat "$scratch/err")"
"$laban" features "$take" --sets sideways -o "$scratch/x.json" 2>"$scratch/err"; rc=$?
[[ $rc -eq 1 ]] || fail "unknown feature set should exit 1, got $rc"
"$laban" features "$data/golden/take.smd.json" -o "$scratch/x.json" 2>"$scratch/err"; rc=$?
[[ $rc -eq 1 ]] && grep -q "take.smd.json: has 2 tracks ('left', 'right'); name one with --track" "$scratch/err" ||
  fail "two tracks without --track: $rc $(cat "$scratch/err")"
"$laban" features "$data/golden/take.smd.json" --track right -o "$scratch/r.json" || fail "features --track right"
jq -e '.track == "right" and (.sequences[0] | length) == 3' "$scratch/r.json" >/dev/null || fail "--track right"
[[ -e "$scratch/x.json" ]] && fail "a failed features run left its output"

# train / eval on rendered Effort gestures: p1 trains, p2 tests.
"$tools/smd-synth" --effort "$scratch/effort" --performers 2 --repetitions 1 --free 0 --seed 5 -q ||
  fail "smd-synth --effort failed"
manifest=$scratch/effort/dataset.json
for p in p1 p2; do
  jq --arg p "$p" '.examples |= map(select(.performer == $p))' "$manifest" >"$scratch/effort/$p.json"
done
"$laban" train --method hmm-drive --features euclidean+equi-affine --variants 4 --iterations 5 -q \
  "$scratch/effort/p1.json" -o "$scratch/drive.laban.json" || fail "train hmm-drive failed"
jq -e '.format == "smd-laban/1" and .method == "hmm-drive" and .features == "euclidean+equi-affine" and
       .classifier.classifier == "hmm-drive" and
       (.classifier.models | length) == 8 and .classifier.models[0].class == "Punch" and
       .classifier.models[0].format == "smd-hmm/1" and (.classifier.models[0].start | length) == 6 and
       (.classifier.standardization.names | length) == 7 and
       .provenance.examples == 88 and .provenance.variants == 4' "$scratch/drive.laban.json" >/dev/null ||
  fail "drive model: $(jq -c '{format, method, features, provenance}' "$scratch/drive.laban.json")"
"$laban" eval --model "$scratch/drive.laban.json" "$scratch/effort/p2.json" --json -o "$scratch/eval.json" ||
  fail "eval failed"
jq -e '.examples == 88 and .time.accuracy >= 0.8 and .drive.accuracy >= 0.3 and .drive.total == 88 and
       (.drive.columns | length) == 9 and (.state.confusion | length) == 4' "$scratch/eval.json" >/dev/null ||
  fail "drive eval: $(jq -c '{examples, time: .time.accuracy, drive: .drive.accuracy}' "$scratch/eval.json")"
"$laban" eval --model "$scratch/drive.laban.json" "$scratch/effort/p2.json" >"$scratch/eval.txt" || fail "eval (text)"
grep -q "^hmm-drive (euclidean+equi-affine) on .*p2.json" "$scratch/eval.txt" && grep -q "Drive confusion" "$scratch/eval.txt" ||
  fail "eval text: $(head -3 "$scratch/eval.txt")"
"$laban" train --method hmm-element --features euclidean --variants 2 --iterations 3 -q "$scratch/effort/p1.json" \
  -o "$scratch/element.laban.json" || fail "train hmm-element failed"
jq -e '.method == "hmm-element" and ([.classifier.models[].class] == ["Direct", "Indirect", "Sudden", "Sustained",
       "Strong", "Light"])' "$scratch/element.laban.json" >/dev/null || fail "element model classes"
"$laban" eval --model "$scratch/element.laban.json" "$scratch/effort/p2.json" --json | jq -e '.time.accuracy >= 0.8' \
  >/dev/null || fail "element eval"
# No Punch example: the class is named, nothing is written.
jq '.examples |= map(select(.take | test("-punch-") | not))' "$scratch/effort/p1.json" \
  >"$scratch/effort/no_punch.json"
"$laban" train --method hmm-drive "$scratch/effort/no_punch.json" -o "$scratch/never.json" -q 2>"$scratch/err"; rc=$?
[[ $rc -eq 1 ]] && grep -q "no_punch.json: Drive Punch (Direct/Sudden/Strong) has 0 examples; need at least 2" \
  "$scratch/err" || fail "no Punch: $rc $(cat "$scratch/err")"
"$laban" train --method hmm-drive --features euclidean+log "$scratch/effort/p1.json" -o "$scratch/never.json" -q \
  2>"$scratch/err"; rc=$?
[[ $rc -eq 1 ]] && grep -q "p1.json: '+log' adds the logarithms of the segment statistics, which hmm-drive does not read" \
  "$scratch/err" || fail "+log with HMMs: $rc $(cat "$scratch/err")"
"$laban" train --method hmm-tree "$scratch/effort/p1.json" -o "$scratch/never.json" >/dev/null 2>&1; rc=$?
[[ $rc -eq 2 ]] || fail "unknown --method should be a usage error, got $rc"
"$laban" train "$scratch/effort/p1.json" -o "$scratch/never.json" >/dev/null 2>&1; rc=$?
[[ $rc -eq 2 ]] || fail "train without --method should be a usage error, got $rc"
jq '.classifier.models[2].trans[0] = [0.5]' "$scratch/drive.laban.json" >"$scratch/broken.laban.json"
"$laban" eval --model "$scratch/broken.laban.json" "$scratch/effort/p2.json" -o "$scratch/never.json" \
  2>"$scratch/err"; rc=$?
[[ $rc -eq 1 ]] && grep -q "broken.laban.json: line [0-9]*, column [0-9]*: models\[2\].trans\[0\]: has 1 entries, expected 6" "$scratch/err" ||
  fail "broken model: $rc $(cat "$scratch/err")"
[[ -e "$scratch/never.json" ]] && fail "a failed train or eval left its output"

# The per-action reading (train --actions LIBRARY): the examples whose shape is an action of the
# library (here Stomps performed with every Time x Weight) also train it; eval reads them as that
# action unless --no-per-action.
mkdir -p "$scratch/stomps"
stomps=()
for seed in 1 2 3; do
  for t in 1 -1; do
    for w in 1 -1; do
      jq -n --argjson t $t --argjson w $w '{format: "smd-script/1", rate_hz: 90, tracks: [{id: "prop",
        start: {p: [0, 1, 0], yaw: 0}, actions: [{action: "Stomp", duration: 0.9, effort: {time: $t, weight: $w}}]}]}' \
        >"$scratch/stomps/s.script.json"
      "$tools/smd-synth" "$scratch/stomps/s.script.json" --human --seed $seed -o "$scratch/stomps/$seed$t$w.smd.json" ||
        fail "synth of a Stomp"
      stomps+=("{\"take\": \"stomps/$seed$t$w.smd.json\", \"time\": $t, \"weight\": $w, \"shape\": \"Stomp\"}")
    done
  done
done
jq --argjson s "[$(IFS=,; echo "${stomps[*]}")]" '.examples |= map(.take = "effort/" + .take) + $s' \
  "$scratch/effort/p1.json" >"$scratch/with_stomps.json"
library=$data/../../data/actions/default.library.json
"$laban" train --method logistic --features euclidean+equi-affine --actions "$library" "$scratch/with_stomps.json" \
  -o "$scratch/actions.laban.json" 2>"$scratch/err" || fail "train --actions: $(cat "$scratch/err")"
grep -q "^smd-laban: action reading of 1 actions, trained on 12 of their examples$" "$scratch/err" ||
  fail "train --actions summary: $(cat "$scratch/err")"
jq -e '.action_reading.actions == ["Stomp"] and .action_reading.examples == 12 and
       (.action_reading.weight.weights | length) == 14 and .provenance.action_reading.examples == 12' \
  "$scratch/actions.laban.json" >/dev/null || fail "action reading: $(jq -c '.action_reading | {actions, examples}' "$scratch/actions.laban.json")"
jq '{format, examples: [.examples[] | select(.shape == "Stomp")]}' "$scratch/with_stomps.json" >"$scratch/stomps.json"
"$laban" eval --model "$scratch/actions.laban.json" "$scratch/stomps.json" | head -1 | grep -q "per-action reading) on" ||
  fail "eval should say it reads with the per-action reading"
"$laban" eval --model "$scratch/actions.laban.json" "$scratch/stomps.json" --no-per-action | head -1 |
  grep -q "per-action" && fail "eval --no-per-action still says per-action"
# Trained on them, the per-action reading reads them (nearly) all, better than the general one.
"$laban" eval --json --model "$scratch/actions.laban.json" "$scratch/stomps.json" -o "$scratch/stomps.eval.json"
"$laban" eval --json --no-per-action --model "$scratch/actions.laban.json" "$scratch/stomps.json" \
  -o "$scratch/stomps.general.json"
jq -e --slurpfile g "$scratch/stomps.general.json" '.time.accuracy >= 0.9 and .weight.accuracy >= 0.9 and
  .weight.accuracy > $g[0].weight.accuracy' "$scratch/stomps.eval.json" >/dev/null ||
  fail "the per-action reading on its own examples: $(jq -c "{time: .time.accuracy, weight: .weight.accuracy}" \
    "$scratch/stomps.eval.json") against the general $(jq -c "{time: .time.accuracy, weight: .weight.accuracy}" \
    "$scratch/stomps.general.json")"
"$laban" train --method nb --actions "$library" "$scratch/with_stomps.json" -o "$scratch/never.json" 2>"$scratch/err"; rc=$?
[[ $rc -eq 1 && $(cat "$scratch/err") == "smd-laban: error: --actions trains a per-action reading, which needs --method logistic (not nb)" ]] ||
  fail "--actions with nb: $rc $(cat "$scratch/err")"
"$laban" train --method logistic --features euclidean --actions "$library" "$scratch/effort/p1.json" \
  -o "$scratch/never.json" 2>"$scratch/err"; rc=$?
[[ $rc -eq 1 ]] && grep -q "p1.json: an action reading was asked for, but no example's shape names one of the [0-9]* actions" \
  "$scratch/err" || fail "--actions without action examples: $rc $(cat "$scratch/err")"
[[ -e "$scratch/never.json" ]] && fail "a failed train left its output"

# Naive Bayes: train prints the kept features, eval reports, and the model classifies an action list.
"$laban" train --method nb --features euclidean+equi-affine --folds 3 "$scratch/effort/p1.json" \
  -o "$scratch/nb.laban.json" 2>"$scratch/nb.err" || fail "train nb failed: $(cat "$scratch/nb.err")"
jq -e '.method == "nb" and .classifier.classifier == "naive-bayes" and (.classifier.feature_names | length) == 14 and
       (.classifier.time.features | length) >= 1 and .provenance.examples == 88 and
       (.provenance.kept_features.time | length) >= 1' "$scratch/nb.laban.json" >/dev/null ||
  fail "nb model: $(jq -c '{method, provenance}' "$scratch/nb.laban.json")"
grep -q "^smd-laban: time: [0-9]* features kept: " "$scratch/nb.err" || fail "train nb should list the kept features"
"$laban" eval --json --model "$scratch/nb.laban.json" "$scratch/effort/p2.json" >"$scratch/nb.eval.json" ||
  fail "eval nb failed"
jq -e '.examples == 88 and .time.accuracy >= 0.75' "$scratch/nb.eval.json" >/dev/null ||
  fail "nb eval: $(jq -c '{examples, time: .time.accuracy}' "$scratch/nb.eval.json")"
# classify: every non-Idle segment of the bundled doodle gets Time and Weight (not Space), with the
# given model or the bundled default one; --space adds Space.
"$tools/smd-recognize" "$take" -o "$scratch/main.actions.json" || fail "recognize failed"
"$laban" classify "$take" --actions "$scratch/main.actions.json" --model "$scratch/nb.laban.json" -q \
  -o "$scratch/classified.json" || fail "classify failed"
jq -e '[.tracks[0].actions[] | select(.action != "Idle") | .effort | (.time | fabs) == 1 and (.weight | fabs) == 1
        and .space == null] | length > 0 and all' "$scratch/classified.json" >/dev/null ||
  fail "classified segments: $(jq -c '[.tracks[0].actions[] | [.action, .effort]]' "$scratch/classified.json")"
jq -e '[.tracks[0].actions[] | select(.action == "Idle") | .effort] | all(. == null)' "$scratch/classified.json" \
  >/dev/null || fail "Idle segments should stay neutral"
"$laban" classify "$take" --actions "$scratch/main.actions.json" --space -q -o "$scratch/spaced.json" ||
  fail "classify with the default model failed"
jq -e '[.tracks[0].actions[] | select(.action != "Idle") | .effort.space | fabs == 1] | all' "$scratch/spaced.json" \
  >/dev/null || fail "--space should write Space"
# smd-recognize --laban does both in one run.
"$tools/smd-recognize" "$take" --laban "$scratch/nb.laban.json" -o "$scratch/both.json" || fail "recognize --laban"
jq -e --slurpfile c "$scratch/classified.json" '.tracks == $c[0].tracks' "$scratch/both.json" >/dev/null ||
  fail "smd-recognize --laban and smd-laban classify disagree"
# The bundled default model reads the demo doodle's Jump (performed Sudden and Light) as such.
"$tools/smd-recognize" "$take" --laban default -o "$scratch/default.json" || fail "recognize --laban default"
jq -e '[.tracks[0].actions[] | select(.action == "Jump") | .effort] | .[0].time == 1 and .[0].weight == -1' \
  "$scratch/default.json" >/dev/null ||
  fail "default model on the Jump: $(jq -c '[.tracks[0].actions[] | select(.action == "Jump") | .effort]' "$scratch/default.json")"
# …and every Factor its script sets (data/examples/main.script.json): Side Walk Sustained and Light,
# the first Walk Light, the Jump Sudden and Light, the Stomp Sudden and Strong — the Walk and the
# Stomp with the model's per-action reading, which the general one alone misreads.
script=$data/../../data/examples/main.script.json
jq -c '[.tracks[0].actions[] | select(.action != "Idle") | [.action, .effort.time, .effort.weight]]' "$script" \
  >"$scratch/scripted.json"
jq -c '[.tracks[0].actions[] | select(.action != "Idle") | [.action, .effort.time, .effort.weight]]' \
  "$scratch/default.json" >"$scratch/read.json"
jq -e -n --slurpfile s "$scratch/scripted.json" --slurpfile r "$scratch/read.json" '
  ($s[0] | length) == 5 and ($r[0] | length) == 5 and
  ([range(5) as $k | $s[0][$k] as $a | $r[0][$k] as $b | $a[0] == $b[0] and
     ($a[1] == null or $a[1] == $b[1]) and ($a[2] == null or $a[2] == $b[2])] | all) and
  ([$s[0][] | .[1:][] | select(. != null)] | length) == 7' >/dev/null ||
  fail "the bundled doodle's efforts: scripted $(cat "$scratch/scripted.json"), read $(cat "$scratch/read.json")"
"$laban" classify "$take" --actions "$scratch/main.actions.json" --no-per-action -o "$scratch/general.json" \
  2>"$scratch/err" || fail "classify --no-per-action: $(cat "$scratch/err")"
grep -q "per-action" "$scratch/err" && fail "--no-per-action still read with the per-action reading: $(cat "$scratch/err")"
[[ $(jq -c '[.tracks[0].actions[].effort]' "$scratch/general.json") != $(jq -c '[.tracks[0].actions[].effort]' "$scratch/default.json") ]] ||
  fail "the per-action reading read exactly as the general one"
"$laban" classify "$take" --actions "$scratch/main.actions.json" -o /dev/null 2>"$scratch/err"
grep -q "; 5 read with the model's per-action reading$" "$scratch/err" || fail "classify summary: $(cat "$scratch/err")"
# Read relative to each action performed neutrally: every action but Idle gets an effort, and the
# reading differs from the model's alone on some segment (it is another reading, not a copy).
"$tools/smd-recognize" "$take" --relative-efforts -o "$scratch/never.json" 2>"$scratch/err"; rc=$?
[[ $rc -eq 2 && ! -e $scratch/never.json &&
   $(cat "$scratch/err") == "smd-recognize: error: --relative-efforts reads efforts, which needs --laban MODEL (e.g. --laban default)" ]] ||
  fail "--relative-efforts without --laban: $rc $(cat "$scratch/err")"
"$tools/smd-recognize" "$take" --laban default --relative-efforts -o "$scratch/relative.json" ||
  fail "recognize --relative-efforts"
jq -e '[.tracks[0].actions[] | select(.action != "Idle") | .effort | (.time == 1 or .time == -1) and (.weight == 1 or .weight == -1)] | all and length > 3' \
  "$scratch/relative.json" >/dev/null || fail "--relative-efforts: $(jq -c '[.tracks[0].actions[] | .effort]' "$scratch/relative.json")"
[[ $(jq -c '[.tracks[0].actions[].effort]' "$scratch/relative.json") != $(jq -c '[.tracks[0].actions[].effort]' "$scratch/default.json") ]] ||
  fail "--relative-efforts read exactly as the model alone"
"$laban" classify "$take" --actions "$scratch/main.actions.json" --model "$scratch/missing.laban.json" \
  -o "$scratch/never.json" 2>"$scratch/err"; rc=$?
[[ $rc -eq 1 ]] && grep -q "missing.laban.json" "$scratch/err" || fail "missing model: $rc $(cat "$scratch/err")"
[[ $(cat "$scratch/err") == "smd-laban: error: --model '$scratch/missing.laban.json': neither a file nor a model name \
(the names are 'default'; a model file is an smd-laban/1 model, as 'smd-laban train' writes)" ]] ||
  fail "missing model message: $(cat "$scratch/err")"
"$laban" classify "$take" --actions "$scratch/main.actions.json" --model Default -o "$scratch/never.json" 2>"$scratch/err"
[[ $(cat "$scratch/err") == *"--model 'Default': neither a file nor a model name; did you mean 'default'? (the names"* ]] ||
  fail "--model near miss: $(cat "$scratch/err")"
# The samples decide the times: a boundary moved by its samples alone is corrected, with a warning, in
# the list written.
jq '.tracks[0].actions[0].last += 9 | .tracks[0].actions[1].first += 9' "$scratch/main.actions.json" >"$scratch/moved.json"
"$laban" classify "$take" --actions "$scratch/moved.json" -q -o "$scratch/moved.classified.json" 2>"$scratch/err" ||
  fail "classify of a moved boundary failed: $(cat "$scratch/err")"
[[ $(grep -c "^smd-laban: warning: $scratch/moved.json: track 'hero', segment [12] ('[A-Za-z ]*'): t[01] is " "$scratch/err") == 2 ]] ||
  fail "moved boundary: expected two warnings, got $(cat "$scratch/err")"
jq -e --slurpfile t "$take" '.tracks[0].actions[0:2] | all(.t0 == $t[0].tracks[0].samples[.first][0] and
  .t1 == $t[0].tracks[0].samples[.last][0])' "$scratch/moved.classified.json" >/dev/null ||
  fail "classify should write the samples' times"
"$laban" classify "$take" --actions "$seqs" -o "$scratch/never.json" 2>"$scratch/err"; rc=$?
[[ $rc -eq 1 ]] || fail "classify with a non-action-list should exit 1, got $rc"
[[ -e "$scratch/never.json" ]] && fail "a failed classify left its output"

# mocap: Effort-labelled gestures from a character's clips (the mannequin's), both hands, both
# renderings, every Time x Weight; the takes read as takes; alone they cannot train Space; with the
# generator's gestures they train a logistic model that evaluates.
characters=$(cd "$(dirname "$0")/../../data/characters" && pwd)
"$laban" mocap "$characters/mannequin.glb" -o "$scratch/mocap" 2>"$scratch/err" || fail "mocap failed: $(cat "$scratch/err")"
grep -q "smd-laban mocap: .*mannequin.glb, 'Walk': [0-9]* gestures of 1.6 s × 2 joints × 2 renderings × 4 Efforts" \
  "$scratch/err" || fail "mocap progress: $(cat "$scratch/err")"
n=$(jq '.examples | length' "$scratch/mocap/dataset.json")
[[ $n -gt 0 && $((n % 16)) -eq 0 ]] || fail "mocap: $n examples, expected a multiple of 2 joints x 2 renderings x 4 Efforts"
jq -e '[.examples[] | [.time, .weight]] | unique == [[-1,-1],[-1,1],[1,-1],[1,1]]' "$scratch/mocap/dataset.json" >/dev/null ||
  fail "mocap labels: $(jq -c '[.examples[] | [.time, .weight]] | unique' "$scratch/mocap/dataset.json")"
jq -e '[.examples[].shape | split(":")[0]] | unique == ["kinematic", "modifiers"]' "$scratch/mocap/dataset.json" >/dev/null ||
  fail "mocap renderings: $(jq -c '[.examples[].shape] | unique' "$scratch/mocap/dataset.json")"
first=$(jq -r '.examples[0].take' "$scratch/mocap/dataset.json")
"$tools/smd-info" "$scratch/mocap/$first" >/dev/null || fail "mocap take $first does not read"
"$laban" mocap "$characters/mannequin.glb" --rendering kinematic -o "$scratch/mocap-k" 2>/dev/null || fail "mocap --rendering"
[[ $(jq '.examples | length' "$scratch/mocap-k/dataset.json") -eq $((n / 2)) ]] || fail "mocap --rendering kinematic: not half"
"$laban" mocap "$characters/mannequin.glb" --rendering cartoon -o "$scratch/mocap-bad" 2>"$scratch/err"; rc=$?
[[ $rc -eq 1 && ! -e $scratch/mocap-bad ]] || fail "mocap with a bad rendering: exit $rc, output left: $(ls "$scratch")"
[[ $(cat "$scratch/err") == "smd-laban: error: unknown Effort rendering 'cartoon' (the renderings are 'modifiers' and 'kinematic')" ]] ||
  fail "mocap bad rendering message: $(cat "$scratch/err")"
printf 'HIERARCHY\nROOT Hips\n{\n' >"$scratch/cut.bvh"
"$laban" mocap "$characters/mannequin.glb" "$scratch/cut.bvh" -o "$scratch/mocap-cut" 2>"$scratch/err"; rc=$?
[[ $rc -eq 1 && ! -e $scratch/mocap-cut && ! -e $scratch/mocap-cut.partial ]] ||
  fail "mocap with a truncated BVH after a good file: exit $rc, left $(ls -d "$scratch"/mocap-cut* 2>/dev/null)"
grep -q "cut.bvh" "$scratch/err" || fail "mocap truncated BVH message: $(cat "$scratch/err")"
"$laban" train --method logistic -q "$scratch/mocap/dataset.json" -o "$scratch/never.laban.json" 2>"$scratch/err"; rc=$?
[[ $rc -eq 1 && ! -e $scratch/never.laban.json ]] || fail "logistic on mocap alone: exit $rc"
[[ $(cat "$scratch/err") == "smd-laban: error: $scratch/mocap/dataset.json: logistic regression needs examples with Space labelled; none has (each axis trains on the examples that label it)" ]] ||
  fail "logistic on mocap alone: $(cat "$scratch/err")"
{ jq '.examples | map(.take = "effort/" + .take)' "$manifest"; jq '.examples | map(.take = "mocap/" + .take)' "$scratch/mocap/dataset.json"; } |
  jq -s '{format: "smd-laban-dataset/1", examples: add}' >"$scratch/mixed.json"
"$laban" train --method logistic -q "$scratch/mixed.json" -o "$scratch/lr.laban.json" || fail "train logistic failed"
jq -e '.method == "logistic" and .classifier.classifier == "logistic" and .provenance.examples_per_axis.time > .provenance.examples_per_axis.space' \
  "$scratch/lr.laban.json" >/dev/null || fail "logistic model: $(jq -c '{method, provenance}' "$scratch/lr.laban.json")"
"$laban" eval --model "$scratch/lr.laban.json" "$scratch/mocap-k/dataset.json" | grep -q "^accuracy: space n/a, time " ||
  fail "eval of the logistic model on mocap"

# adapt: a performer's neutral performance (mocap --with-neutral's windows as performed) moves the
# logistic model's boundaries; the adapted model reads; an HMM model cannot be adapted.
"$laban" mocap "$characters/mannequin.glb" --rendering kinematic --with-neutral -o "$scratch/mocap-n/" 2>/dev/null ||
  fail "mocap --with-neutral"
# (-o DIR/ is DIR: nothing of the work folder is left inside or beside it.)
[[ -f $scratch/mocap-n/dataset.json && ! -e $scratch/mocap-n/.partial && ! -e $scratch/mocap-n.partial ]] ||
  fail "mocap -o DIR/: $(ls -a "$scratch/mocap-n" | head -5)"
jq '.examples |= map(select(.time == 0 and .weight == 0))' "$scratch/mocap-n/dataset.json" >"$scratch/mocap-n/neutral.json"
[[ $(jq '.examples | length' "$scratch/mocap-n/neutral.json") -gt 0 ]] || fail "mocap --with-neutral wrote no neutral example"
"$laban" adapt --model "$scratch/lr.laban.json" --neutral "$scratch/mocap-n/neutral.json" -o "$scratch/adapted.laban.json" \
  2>"$scratch/err" || fail "adapt: $(cat "$scratch/err")"
grep -q "^smd-laban: adapted to [0-9]* neutral and 0 labelled examples; intercepts moved by space " "$scratch/err" ||
  fail "adapt summary: $(cat "$scratch/err")"
jq -e '.provenance.adapted.neutral_examples > 0' "$scratch/adapted.laban.json" >/dev/null || fail "adapt provenance"
"$laban" eval --model "$scratch/adapted.laban.json" "$scratch/mocap-k/dataset.json" >/dev/null || fail "eval of the adapted model"
"$laban" adapt --model "$scratch/drive.laban.json" --neutral "$scratch/mocap-n/neutral.json" -o "$scratch/never.laban.json" \
  2>"$scratch/err"; rc=$?
[[ $rc -eq 1 && ! -e $scratch/never.laban.json ]] || fail "adapt of an HMM model: exit $rc"
grep -q "needs a logistic model (smd-laban train --method logistic); this one is hmm-drive" "$scratch/err" ||
  fail "adapt of an HMM model: $(cat "$scratch/err")"
"$laban" adapt -o "$scratch/never.laban.json" 2>"$scratch/err"; rc=$?
[[ $rc -eq 2 ]] || fail "adapt without examples should be a usage error, got $rc"
# Labelled examples (the kinematic mocap's): map refits Time and Weight with the model as the prior,
# and reads them at least as well as the model did; platt rescales the margins.
"$laban" adapt --model "$scratch/lr.laban.json" --labelled "$scratch/mocap-k/dataset.json" -o "$scratch/map.laban.json" \
  2>"$scratch/err" || fail "adapt --labelled: $(cat "$scratch/err")"
grep -q "; 2 Factors refitted with the model as their prior (C = 0.1)$" "$scratch/err" || fail "adapt map summary: $(cat "$scratch/err")"
jq -e '.provenance.adapted.labelled_method == "map" and .provenance.adapted.refitted_axes == 2' "$scratch/map.laban.json" \
  >/dev/null || fail "adapt map provenance: $(jq -c .provenance.adapted "$scratch/map.laban.json")"
before=$("$laban" eval --json --model "$scratch/lr.laban.json" "$scratch/mocap-k/dataset.json" | jq '.time.correct + .weight.correct')
after=$("$laban" eval --json --model "$scratch/map.laban.json" "$scratch/mocap-k/dataset.json" | jq '.time.correct + .weight.correct')
((after >= before)) || fail "the map refit reads its own examples worse than the model: $after < $before"
"$laban" adapt --model "$scratch/lr.laban.json" --labelled "$scratch/mocap-k/dataset.json" --method platt -o "$scratch/platt.laban.json" \
  2>"$scratch/err" || fail "adapt --method platt: $(cat "$scratch/err")"
grep -q "; margins scaled by " "$scratch/err" || fail "adapt platt summary: $(cat "$scratch/err")"
"$laban" adapt --model "$scratch/lr.laban.json" --labelled "$scratch/mocap-k/dataset.json" --method bayes -o "$scratch/never.laban.json" \
  >/dev/null 2>&1; rc=$?
[[ $rc -eq 2 && ! -e $scratch/never.laban.json ]] || fail "adapt --method bayes should be a usage error, got $rc"

echo "smd-laban: $failures failure(s)"
[[ $failures -eq 0 ]]
