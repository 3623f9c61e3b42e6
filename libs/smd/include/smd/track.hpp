#pragma once
// A track: the samples of one prop (one character) over time.

#include <smd/sample.hpp>

#include <string>
#include <vector>

namespace smd {

struct Track {
    std::string id;          // unique inside a take ("left", "tracker-3")
    std::string character;   // optional: which character the prop plays
    std::vector<Sample> samples;
    std::string extra_json;  // unknown members of the track object, kept verbatim as a JSON object ("" = none)

    bool empty() const noexcept { return samples.empty(); }
    std::size_t size() const noexcept { return samples.size(); }
    double duration() const noexcept { return samples.size() < 2 ? 0.0 : samples.back().t - samples.front().t; }
};

} // namespace smd
