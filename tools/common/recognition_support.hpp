#pragma once
// For the tools that recognize or synthesize with a library (smd-recognize, smd-synth): every
// pattern of the library compiled before the work, so that a typo is reported in the library's
// file, at its action and column, with the tokens it may have meant — not later, in whichever file
// the work was reading; and why a track was given no actions. Header-only: only the tools that link
// smd::recognition include it.

#include <smd/error.hpp>
#include <smd/io.hpp>
#include <smd/library.hpp>
#include <smd/recognition/pattern.hpp>
#include <smd/recognition/segmenter.hpp>
#include <smd/suggest.hpp>

#include <cstdio>
#include <string>
#include <vector>

namespace smd::tools {

// How a pattern's tokens are written, for messages about a token that is not one.
inline constexpr const char* kTokenSyntax =
    "a token is T_STILL, or T_ (a translation) or R_ (a rotation) followed by the moving axes in X, Y, Z "
    "order, each N_-prefixed when negative: T_Z, T_N_X_Z, R_X_N_Y_Z";

namespace detail {

inline bool pattern_name_char(char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
}

// Compiles `pattern`; an error is thrown again at `file`, `where`, with the near tokens when the
// error is at a word that is not a token.
inline void check_pattern(const std::string& pattern, const std::string& name, const std::string& file,
                          const std::string& where) {
    try {
        (void)recognition::Pattern::compile(pattern, name);
    } catch (const Error& e) {
        std::string message = e.message();
        if (const auto column = e.location().column;
            column && *column >= 1 && *column <= pattern.size() && message.rfind("unknown token", 0) == 0) {
            // The word the parser stopped at: name characters up to where another token starts.
            const auto token_starts = [&](std::size_t i) {
                return i + 1 < pattern.size() && (pattern[i] == 'T' || pattern[i] == 'R') && pattern[i + 1] == '_';
            };
            std::size_t end = *column;
            while (end < pattern.size() && pattern_name_char(pattern[end]) && !token_starts(end))
                ++end;
            const std::string word = pattern.substr(*column - 1, end - (*column - 1));
            std::vector<std::string> tokens;
            tokens.reserve(recognition::kTokenCount);
            for (int t = 0; t < recognition::kTokenCount; ++t)
                tokens.push_back(recognition::token_name(static_cast<recognition::Token>(t)));
            const std::string near = did_you_mean(word, tokens);
            message += (near.empty() ? "" : "; " + near) + " (" + kTokenSyntax + ")";
        }
        throw Error(Location{file, {}, {}, where}, message);
    }
}

} // namespace detail

// Compiles the pattern of every action and interaction role of `library`, read from `library_path`.
// Throws smd::Error naming the file, the action (or interaction and role) and the column:
// "my.library.json: action 'Walk': unknown token 'T_XZ' at column 5; did you mean 'T_X_Z'? (a token is …)".
inline void check_library_patterns(const Library& library, const std::string& library_path) {
    const std::string file = display_name(library_path);
    for (const ActionSpec& action : library.actions)
        detail::check_pattern(action.pattern, action.name, file, "action '" + action.name + "'");
    for (const InteractionSpec& interaction : library.interactions)
        for (std::size_t r = 0; r < interaction.roles.size(); ++r)
            detail::check_pattern(interaction.roles[r].pattern, interaction.roles[r].action, file,
                                  "interaction '" + interaction.name + "', role " + std::to_string(r));
}

// One warning per track of `take` that `actions` gives no segment: a track too short to hold a
// motion token (thesis §4.2.2: a run of more than α samples of one class) is recognized as nothing.
// "one.smd.json: track 'hero': no actions: its 1 sample (0 s) holds no motion token (a run of more
// than 5 samples, 0.056 s at 90 Hz, moving one way or still)".
inline std::vector<std::string> empty_track_warnings(const Take& take, const ActionList& actions,
                                                     const std::string& take_name, double alpha_seconds) {
    std::vector<std::string> out;
    for (const Track& track : take.tracks) {
        const TrackActions* list = actions.find(track.id);
        if (list && !list->actions.empty()) continue;
        const double rate = track_rate_hz(take, track);
        const std::size_t alpha = recognition::sensitivity_samples(rate, alpha_seconds);
        const std::size_t n = track.samples.size();
        const double duration = n < 2 ? 0.0 : track.samples.back().t - track.samples.front().t;
        auto brief = [](double x) {
            char text[32];
            std::snprintf(text, sizeof text, "%.4g", x);
            return std::string(text);
        };
        out.push_back(take_name + ": track '" + track.id + "': no actions: its " + std::to_string(n) +
                      (n == 1 ? " sample (" : " samples (") + brief(duration) + (n == 1 ? " s) holds" : " s) hold") +
                      " no motion token (a run of more than " + std::to_string(alpha) + " samples, " +
                      brief(static_cast<double>(alpha) / rate) + " s at " + brief(rate) +
                      " Hz, moving one way or still)");
    }
    return out;
}

} // namespace smd::tools
