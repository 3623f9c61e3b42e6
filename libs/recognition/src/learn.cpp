// Learning an action expression, thesis §4.2.5: n ≥ 2 example doodles are averaged into a mean doodle
// by dynamic time warping with the l2 norm (after [Ciccone et al., 2017]: point correspondences, then
// the mean of each correspondence), the n + 1 doodles are tokenized, runs longer than 2 are compressed
// to 2, runs of 2 become mandatory tokens aligned in parallel into r_i = (m_i0 | … | m_in)+ (r_i* past
// the shortest mandatory sequence), and the optional tokens between mandatory ones are inserted before
// each r_i as alternatives of starred tokens (plain tokens when all sequences agree). See learn.hpp for
// the exact reading and why every training sequence matches the result.
// Decisions: docs/decisions.md#425-learning-action-expression
#include <smd/recognition/learn.hpp>

#include "dtw.hpp"

#include <smd/error.hpp>
#include <smd/recognition/pattern.hpp>
#include <smd/resample.hpp>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iterator>
#include <sstream>
#include <limits>
#include <string>
#include <utility>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

namespace smd::recognition {

namespace {

Location located(std::string where) {
    Location location;
    location.where = std::move(where);
    return location;
}

// One compressed sequence split into mandatory tokens and the optional slots around them:
// slots[i] precedes mandatory[i]; slots.back() is the trailing part (slots.size() = mandatory.size() + 1).
struct Split {
    std::vector<Token> mandatory;
    std::vector<std::vector<Token>> slots;
};

Split split(const std::vector<Token>& compressed) {
    Split out;
    out.slots.emplace_back();
    for (std::size_t i = 0; i < compressed.size();) {
        std::size_t j = i;
        while (j < compressed.size() && compressed[j] == compressed[i]) ++j;
        if (j - i >= 2) {
            out.mandatory.push_back(compressed[i]);
            out.slots.emplace_back();
        } else {
            out.slots.back().push_back(compressed[i]);
        }
        i = j;
    }
    return out;
}

// "(a|b|c)" or "a" for one alternative.
std::string alternation(const std::vector<std::string>& alternatives) {
    if (alternatives.size() == 1) return alternatives.front();
    std::string out = "(";
    for (std::size_t k = 0; k < alternatives.size(); ++k) {
        if (k > 0) out += "|";
        out += alternatives[k];
    }
    return out + ")";
}

void add_unique(std::vector<std::string>& list, std::string item) {
    if (std::find(list.begin(), list.end(), item) == list.end()) list.push_back(std::move(item));
}

// The optional part õ_i of slot i ("" when every sequence's slot is empty).
std::string optional_part(const std::vector<Split>& splits, std::size_t slot) {
    std::vector<std::vector<Token>> subsequences;
    subsequences.reserve(splits.size());
    for (const Split& s : splits) subsequences.push_back(slot < s.slots.size() ? s.slots[slot] : std::vector<Token>{});
    const bool all_equal = std::all_of(subsequences.begin(), subsequences.end(),
                                       [&](const std::vector<Token>& o) { return o == subsequences.front(); });
    if (all_equal) return format_tokens(subsequences.front()); // "" when all empty: nothing to insert
    std::vector<std::string> alternatives;
    for (const std::vector<Token>& o : subsequences) {
        if (o.empty()) continue;
        std::string text;
        for (const Token t : o) text += (text.empty() ? "" : " ") + token_name(t) + "*";
        add_unique(alternatives, std::move(text));
    }
    return alternation(alternatives);
}

glm::dvec3 relative(const Track& track, std::size_t k) { return track.samples[k].p - track.samples.front().p; }

// DTW of `b` against `a` (l2 on relative positions): for each sample of `a`, the samples of `b` matched to it.
std::vector<std::vector<std::size_t>> dtw_matches(const Track& a, const Track& b) {
    const detail::DtwTable table =
        detail::dtw_table(a.size(), b.size(), std::numeric_limits<double>::infinity(),
                          [&](std::size_t i, std::size_t j) { return glm::distance(relative(a, i), relative(b, j)); });
    std::vector<std::vector<std::size_t>> matches(a.size());
    table.backtrack([&](std::size_t i, std::size_t j) { matches[i].push_back(j); });
    return matches;
}

} // namespace

std::vector<Token> compress_runs(std::span<const Token> tokens, std::size_t max_run) {
    std::vector<Token> out;
    std::size_t run = 0;
    for (std::size_t k = 0; k < tokens.size(); ++k) {
        run = (k > 0 && tokens[k] == tokens[k - 1]) ? run + 1 : 1;
        if (run <= max_run) out.push_back(tokens[k]);
    }
    return out;
}

std::string learn_pattern(const std::vector<std::vector<Token>>& sequences) {
    if (sequences.size() < 2)
        throw Error("learning an action needs at least two token sequences, got " + std::to_string(sequences.size()));
    std::vector<Split> splits;
    std::size_t shortest = std::numeric_limits<std::size_t>::max(), longest = 0;
    for (std::size_t k = 0; k < sequences.size(); ++k) {
        if (sequences[k].empty())
            throw Error(located("sequence " + std::to_string(k + 1)), "no motion: the token sequence is empty");
        splits.push_back(split(compress_runs(sequences[k])));
        shortest = std::min(shortest, splits.back().mandatory.size());
        longest = std::max(longest, splits.back().mandatory.size());
    }
    std::vector<std::string> parts;
    for (std::size_t i = 0; i <= longest; ++i) {
        if (std::string o = optional_part(splits, i); !o.empty()) parts.push_back(std::move(o));
        if (i == longest) break;
        std::vector<std::string> alternatives;
        for (const Split& s : splits)
            if (i < s.mandatory.size()) add_unique(alternatives, token_name(s.mandatory[i]));
        parts.push_back(alternation(alternatives) + (i < shortest ? "+" : "*"));
    }
    std::string text;
    for (const std::string& part : parts) text += (text.empty() ? "" : " ") + part;
    return text; // non-empty: some sequence has a token, so a slot or an r_i is written
}

Track mean_doodle(const std::vector<Track>& tracks, std::size_t count) {
    if (tracks.size() < 2)
        throw Error("averaging doodles needs at least two tracks, got " + std::to_string(tracks.size()));
    if (count < 2) throw Error("averaging doodles needs a sample count of at least 2");
    std::vector<Track> resampled;
    double duration = 0.0;
    glm::dvec3 start{0.0};
    for (std::size_t k = 0; k < tracks.size(); ++k) {
        if (tracks[k].size() < 2)
            throw Error(located("example " + std::to_string(k + 1)), "no motion: fewer than two samples");
        resampled.push_back(resample_count(tracks[k], count));
        duration += tracks[k].duration();
        start += tracks[k].samples.front().p;
    }
    const double n = static_cast<double>(tracks.size());
    const Track& reference = resampled.front();

    std::vector<glm::dvec3> offset(count, glm::dvec3{0.0});
    std::vector<glm::dquat> rotation(count, glm::dquat{0.0, 0.0, 0.0, 0.0});
    for (const Track& track : resampled) {
        const auto matches = dtw_matches(reference, track);
        for (std::size_t i = 0; i < count; ++i) {
            const double w = 1.0 / static_cast<double>(matches[i].size()); // each track weighs 1 per sample
            for (const std::size_t j : matches[i]) {
                offset[i] += w * relative(track, j);
                glm::dquat q = track.samples[j].q;
                if (glm::dot(q, reference.samples[i].q) < 0.0) q = -q;
                rotation[i] += w * q;
            }
        }
    }
    Track mean;
    mean.id = "mean";
    for (std::size_t i = 0; i < count; ++i) {
        Sample s;
        s.t = static_cast<double>(i) * (duration / n) / static_cast<double>(count - 1);
        s.p = start / n + offset[i] / n;
        s.q = glm::normalize(rotation[i]);
        mean.samples.push_back(s);
    }
    return mean;
}

LearnedAction learn_action(const std::vector<Track>& examples, double rate_hz, const SegmenterParams& params,
                           const std::vector<std::string>& sources, const TemplateParams& templates) {
    if (examples.size() < 2)
        throw Error("learning an action needs at least two examples, got " + std::to_string(examples.size()));
    if (!(rate_hz > 0.0) || !std::isfinite(rate_hz)) throw Error("learning an action needs a positive rate");
    const auto where = [&](std::size_t k) {
        if (k < sources.size()) return Location{sources[k], {}, {}, {}};
        return located(k < examples.size() ? "example " + std::to_string(k + 1) : "mean doodle");
    };
    LearnedAction out;
    // The tokens of the gesture and the samples they cover: the stillness before and after the
    // gesture is where the user held the prop, not the gesture.
    const auto tokens_of = [&](const Track& track, std::size_t k, std::size_t* first_sample = nullptr,
                               std::size_t* last_sample = nullptr) {
        if (track.size() < 2) throw Error(where(k), "no motion: fewer than two samples");
        const std::vector<TokenEvent> events = segment(track, rate_hz, params);
        const auto moving = [](const TokenEvent& e) { return e.token != kStill; };
        const auto first = std::find_if(events.begin(), events.end(), moving);
        if (first == events.end()) throw Error(where(k), "no motion: the segmenter found no motion token");
        const auto last = std::find_if(events.rbegin(), events.rend(), moving).base();
        if (first_sample) *first_sample = first->first;
        if (last_sample) *last_sample = std::prev(last)->last;
        std::vector<Token> tokens;
        for (auto e = first; e != last; ++e) tokens.push_back(e->token);
        return tokens;
    };
    double duration = 0.0;
    for (std::size_t k = 0; k < examples.size(); ++k) {
        std::size_t first = 0, last = 0;
        out.sequences.push_back(tokens_of(examples[k], k, &first, &last));
        duration += examples[k].duration();
        if (auto path = template_path(examples[k], first, last, templates)) out.templates.push_back(std::move(*path));
    }
    const double count = std::round(duration / static_cast<double>(examples.size()) * rate_hz) + 1.0;
    out.mean = mean_doodle(examples, static_cast<std::size_t>(std::max(2.0, count)));
    out.sequences.push_back(tokens_of(out.mean, examples.size()));
    out.pattern = learn_pattern(out.sequences);
    return out;
}

LearnedAction learn_examples(const std::vector<Example>& examples, const SegmenterParams& params,
                             std::vector<std::string>* warnings, double max_duration_ratio,
                             const TemplateParams& templates) {
    if (examples.size() < 2)
        throw Error("learning an action needs at least two examples, got " + std::to_string(examples.size()));
    const double rate = examples.front().rate_hz;
    std::vector<Track> tracks;
    std::vector<std::string> sources;
    std::size_t shortest = 0, longest = 0;
    for (std::size_t k = 0; k < examples.size(); ++k) {
        const Example& e = examples[k];
        if (e.track.size() < 2) throw Error(Location{e.file, {}, {}, {}}, "no motion: fewer than two samples");
        tracks.push_back(std::abs(e.rate_hz - rate) > 1e-9 * rate ? resample_rate(e.track, rate) : e.track);
        sources.push_back(e.file);
        if (e.track.duration() < examples[shortest].track.duration()) shortest = k;
        if (e.track.duration() > examples[longest].track.duration()) longest = k;
    }
    const double lo = examples[shortest].track.duration(), hi = examples[longest].track.duration();
    if (warnings && hi > max_duration_ratio * lo) {
        std::ostringstream w;
        w << std::setprecision(3) << examples[longest].file << " lasts " << hi << " s but " << examples[shortest].file
          << " only " << lo << " s; examples of very different lengths make a loose pattern";
        warnings->push_back(w.str());
    }
    return learn_action(tracks, rate, params, sources, templates);
}

} // namespace smd::recognition
