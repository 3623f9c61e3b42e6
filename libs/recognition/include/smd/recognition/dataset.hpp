#pragma once
// Synthetic labelled gesture data for few-shot evaluation (fewshot.hpp), with per-user variation.
//
// Each simulated user has a personal way of drawing every action: a word of the action's pattern
// chosen by a random walk over its DFA (optional parts taken or not, loops run once or twice), which
// the user repeats in every example, each stroke held as long as the example's duration asks
// (the personal pattern is "(t1)+ (t2)+ …", or "(t1 t2 …)+" for cyclic actions). Users differ in
// speed, angular speed, tremor, pauses and where they stand; examples differ in duration and seed: strokes
// held 2–3.5× their shortest (so that a stroke gives one to three tokens, as a hand's do), cyclic
// words run 1.1–1.7× their shortest (whole passes). Every take is: 0.4 s still, the gesture, 0.4 s still, --human.

#include <smd/library.hpp>
#include <smd/recognition/synth.hpp>
#include <smd/take.hpp>

#include <cstddef>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace smd::recognition {

struct DatasetParams {
    std::size_t users = 3;
    std::size_t examples = 6;   // per user and action
    std::uint64_t seed = 1;
    double rate_hz = 90.0;
    SynthParams synth;          // base speeds and human parameters, varied per user
    std::vector<std::string> skip = {"Idle"};  // actions left out
};

struct DatasetTake {
    std::string user;     // "user1", …
    std::string action;
    std::size_t example = 0;  // 1-based
    std::string word;         // the user's personal word (token names)
    Take take;
};

// A random word of the DFA's language (T_STILL never chosen): at each state a live token uniformly,
// stopping at an accepting state with probability 1/2 once the word is as long as the shortest one;
// past 2 × (shortest + 2) tokens the shortest completion is taken.
std::vector<Token> random_word(const Dfa& dfa, std::mt19937_64& rng);

// Every user × action × example, users then actions in library order. Throws smd::Error naming the
// action when its pattern does not compile or accepts no word.
std::vector<DatasetTake> synthesize_dataset(const Library& library, const DatasetParams& params);

// synthesize_dataset written as dir/<user>/<action>/<example>.smd.json (each user's folder is what
// read_labelled_takes reads). Action names become folder names, so every one is checked first: a
// name that is empty, starts with '.', or holds '/' or '\\' is an error naming the action in
// `library_source`, before anything is written.
void write_dataset(const Library& library, const std::string& library_source, const DatasetParams& params,
                   const std::string& dir);

} // namespace smd::recognition
