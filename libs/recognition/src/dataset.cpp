// Synthetic labelled gestures with per-user variation (the few-shot evaluation's data): random
// personal words from each action's DFA, drawn by simulated users through the doodle synthesizer of
// §6.4 with --human on. The thesis's user study (§5.1) trained gestures per user; these users stand in
// for them, so the accuracy they give is a property of learning + recognition, not of real hands.

#include <smd/recognition/dataset.hpp>

#include <smd/error.hpp>
#include <smd/io.hpp>
#include <smd/recognition/matcher.hpp>
#include <smd/recognition/pattern.hpp>
#include <smd/recognition/segmenter.hpp>

#include <algorithm>
#include <cmath>
#include <deque>
#include <filesystem>
#include <optional>

namespace smd::recognition {

namespace {

// Shortest token path from `from` to an accepting state (BFS, tokens in id order), without T_STILL.
std::optional<std::vector<Token>> shortest_completion(const Dfa& dfa, Dfa::State from) {
    std::vector<int> via(dfa.state_count(), -1);
    std::vector<Dfa::State> parent(dfa.state_count(), 0);
    std::vector<bool> seen(dfa.state_count(), false);
    std::deque<Dfa::State> queue{from};
    seen[from] = true;
    while (!queue.empty()) {
        const Dfa::State s = queue.front();
        queue.pop_front();
        if (dfa.accepting(s)) {
            std::vector<Token> path;
            for (Dfa::State c = s; c != from; c = parent[c])
                path.push_back(static_cast<Token>(via[c]));
            std::reverse(path.begin(), path.end());
            return path;
        }
        for (int t = 0; t < kTokenCount; ++t) {
            if (static_cast<Token>(t) == kStill) continue;
            const Dfa::State n = dfa.next(s, static_cast<Token>(t));
            if (seen[n] || !dfa.live(n)) continue;
            seen[n] = true;
            parent[n] = s;
            via[n] = t;
            queue.push_back(n);
        }
    }
    return std::nullopt;
}

} // namespace

std::vector<Token> random_word(const Dfa& dfa, std::mt19937_64& rng) {
    const auto shortest = shortest_completion(dfa, dfa.start());
    if (!shortest) throw Error("the pattern accepts no word without T_STILL");
    const std::size_t cap = 2 * (shortest->size() + 2);
    std::vector<Token> word;
    Dfa::State s = dfa.start();
    std::bernoulli_distribution stop(0.5);
    while (true) {
        if (dfa.accepting(s) && word.size() >= std::max<std::size_t>(shortest->size(), 1) && stop(rng)) return word;
        std::vector<Token> options;
        for (int t = 0; t < kTokenCount; ++t)
            if (static_cast<Token>(t) != kStill && dfa.live(dfa.next(s, static_cast<Token>(t))))
                options.push_back(static_cast<Token>(t));
        if (options.empty() || word.size() >= cap) {
            const auto rest = shortest_completion(dfa, s);
            if (rest) word.insert(word.end(), rest->begin(), rest->end());
            return word;
        }
        const Token t = options[std::uniform_int_distribution<std::size_t>(0, options.size() - 1)(rng)];
        word.push_back(t);
        s = dfa.next(s, t);
    }
}

std::vector<DatasetTake> synthesize_dataset(const Library& library, const DatasetParams& params) {
    std::vector<DatasetTake> out;
    std::mt19937_64 rng(params.seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const auto between = [&](double lo, double hi) { return lo + (hi - lo) * unit(rng); };
    const double alpha = static_cast<double>(sensitivity_samples(params.rate_hz, params.synth.alpha_seconds));
    for (std::size_t u = 0; u < params.users; ++u) {
        const std::string user = "user" + std::to_string(u + 1);
        SynthParams synth = params.synth;
        synth.rate_hz = params.rate_hz;
        synth.human = true;
        synth.speed *= between(0.7, 1.4);
        synth.angular_speed *= between(0.7, 1.4);
        synth.human_params.tremor_amplitude *= between(0.5, 1.5);
        synth.human_params.pause_probability = between(0.1, 0.4);
        synth.human_params.speed_jitter = between(0.08, 0.18);
        const glm::dvec3 where{between(-1.0, 1.0), between(0.8, 1.4), between(-1.0, 1.0)};
        const double yaw = between(-3.14159, 3.14159);
        for (const ActionSpec& action : library.actions) {
            if (std::find(params.skip.begin(), params.skip.end(), action.name) != params.skip.end()) continue;
            const Pattern pattern = Pattern::compile(action.pattern, action.name);
            std::vector<Token> word;
            try {
                word = random_word(pattern.dfa(), rng);
            } catch (const Error& e) {
                throw Error(Location{{}, {}, {}, "action '" + action.name + "'"}, e.message());
            }
            std::string personal;
            for (const Token t : word)
                personal += (personal.empty() ? "(" : " (") + std::string(token_name(t)) + ")+";
            // A cyclic word repeats whole; equal neighbours would merge into one stroke across passes.
            if (action.cyclic) personal = "(" + format_tokens(collapse_runs(word)) + ")+";
            Library mine;
            ActionSpec spec = action;
            spec.pattern = personal;
            spec.loop = false;
            mine.actions = {spec};
            ActionSpec idle;
            idle.name = "Idle";
            idle.pattern = "(T_STILL)+";
            idle.cyclic = true;
            mine.actions.push_back(idle);
            const double shortest = static_cast<double>(word.size()) * (alpha + 1.0) / params.rate_hz;
            for (std::size_t k = 0; k < params.examples; ++k) {
                Script script;
                script.rate_hz = params.rate_hz;
                ScriptTrack track;
                track.id = "prop";
                track.start = pose_from_yaw(where, yaw);
                SynthParams each = synth;
                each.seed = rng();
                DatasetTake take;
                take.user = user;
                take.action = action.name;
                take.example = k + 1;
                take.word = format_tokens(word);
                // Some lengths cannot be filled (a cyclic word grows by whole passes): come closer to
                // the shortest duration until one can.
                const double drawn = action.cyclic ? between(1.1, 1.7) : between(2.0, 3.5);
                for (double stretch = drawn;; stretch = 1.0 + (stretch - 1.0) / 2.0) {
                    track.actions = {{"Idle", 0.4, std::nullopt, std::nullopt},
                                     {action.name, shortest * stretch, std::nullopt, std::nullopt},
                                     {"Idle", 0.4, std::nullopt, std::nullopt}};
                    script.tracks = {track};
                    try {
                        take.take = synthesize_script(script, mine, each);
                        break;
                    } catch (const Error&) {
                        if (stretch < 1.01) throw;
                    }
                }
                out.push_back(std::move(take));
            }
        }
    }
    return out;
}

void write_dataset(const Library& library, const std::string& library_source, const DatasetParams& params,
                   const std::string& dir) {
    for (const ActionSpec& action : library.actions) {
        const std::string& n = action.name;
        if (n.empty() || n == "." || n == ".." || n.front() == '.' ||
            n.find_first_of(std::string("/\\\0", 3)) != std::string::npos)
            throw Error(Location{library_source, {}, {}, "action '" + n + "'"},
                        "its name cannot be a folder of the data set (no '/', '\\', leading '.')");
    }
    const std::vector<DatasetTake> takes =
        within_file(library_source, [&] { return synthesize_dataset(library, params); });
    for (const DatasetTake& t : takes) {
        const std::filesystem::path folder = std::filesystem::path(dir) / t.user / t.action;
        std::filesystem::create_directories(folder);
        write_take(t.take, (folder / (std::to_string(t.example) + ".smd.json")).string());
    }
}

} // namespace smd::recognition
