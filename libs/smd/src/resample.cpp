// Uniform resampling of a track in time (the devices of thesis chapter 3 deliver irregular or
// differing rates; the segmenter of §4.2.2 counts samples): positions are interpolated linearly,
// orientations by slerp along the shorter arc.
//
// glm::slerp (0.9.9.8, ext/quaternion_common.inl) already negates the second quaternion when the
// dot product is negative, so q and −q neighbours do not turn the long way; its result is
// renormalized here because its near-parallel branch is a plain lerp.
#include <smd/error.hpp>
#include <smd/resample.hpp>

#include <algorithm>
#include <cmath>
#include <string>

#include <glm/gtc/quaternion.hpp>

namespace smd {
namespace {

// Far beyond any take (about 13 days at 90 Hz); guards the allocation against a mistyped rate.
constexpr double kMaxResampleCount = 1e8;

Location where(const Track& track) { return Location{{}, {}, {}, "track '" + track.id + "'"}; }

void require_samples(const Track& track) {
    if (track.empty()) throw Error(where(track), "cannot resample an empty track");
}

Sample interpolate(const Sample& a, const Sample& b, double t) {
    const double span = b.t - a.t;
    Sample out;
    out.t = t;
    if (!(span > 0.0)) {  // repeated time stamp: no interval to interpolate over
        out.p = b.p;
        out.q = b.q;
        return out;
    }
    const double u = std::clamp((t - a.t) / span, 0.0, 1.0);
    out.p = a.p + u * (b.p - a.p);
    out.q = glm::normalize(glm::slerp(a.q, b.q, u));
    return out;
}

// Samples the track at increasing times; `cursor` walks forward so a whole grid costs O(n + m).
Sample sample_forward(const Track& track, double t, std::size_t& cursor) {
    const auto& s = track.samples;
    if (t <= s.front().t) return s.front();
    if (t >= s.back().t) return s.back();
    while (cursor + 2 < s.size() && s[cursor + 1].t <= t) ++cursor;
    return interpolate(s[cursor], s[cursor + 1], t);
}

Track empty_like(const Track& track) {
    Track out;
    out.id = track.id;
    out.character = track.character;
    out.extra_json = track.extra_json;
    return out;
}

} // namespace

Sample sample_at(const Track& track, double t) {
    require_samples(track);
    if (std::isnan(t)) throw Error(where(track), "cannot sample at a time that is not a number");
    const auto& s = track.samples;
    if (t <= s.front().t) return s.front();
    if (t >= s.back().t) return s.back();
    // First sample strictly after t; t is inside the span, so both neighbours exist.
    const auto next = std::upper_bound(s.begin(), s.end(), t, [](double value, const Sample& x) { return value < x.t; });
    const auto index = static_cast<std::size_t>(next - s.begin());
    return interpolate(s[index - 1], s[index], t);
}

Track resample_count(const Track& track, std::size_t n) {
    if (n < 2) throw Error(where(track), "resample_count: n must be >= 2, got " + std::to_string(n));
    require_samples(track);
    if (track.size() == 1) return track;  // nothing to spread over: the single sample is the whole track

    Track out = empty_like(track);
    out.samples.reserve(n);
    const double t0 = track.samples.front().t;
    const double t1 = track.samples.back().t;
    const double last = static_cast<double>(n - 1);
    std::size_t cursor = 0;
    for (std::size_t k = 0; k < n; ++k) {
        // Written as an interpolation so k = n − 1 lands exactly on t1.
        const double u = static_cast<double>(k) / last;
        const double t = k + 1 == n ? t1 : t0 + u * (t1 - t0);
        out.samples.push_back(sample_forward(track, t, cursor));
    }
    out.samples.front() = track.samples.front();
    out.samples.back() = track.samples.back();
    return out;
}

Track resample_rate(const Track& track, double rate_hz) {
    if (!(rate_hz > 0.0) || !std::isfinite(rate_hz))
        throw Error(where(track), "resample_rate: rate_hz must be positive and finite, got " + std::to_string(rate_hz));
    require_samples(track);
    if (track.size() == 1) return track;

    const double t0 = track.samples.front().t;
    const double t1 = track.samples.back().t;
    const double steps = (t1 - t0) * rate_hz;
    if (!(steps < kMaxResampleCount))
        throw Error(where(track), "resample_rate: rate_hz " + std::to_string(rate_hz) + " over " +
                                      std::to_string(t1 - t0) + " s would produce too many samples");
    // A relative slack so a duration that is a whole number of steps keeps its last grid point.
    const auto last_k = static_cast<std::size_t>(std::floor(steps * (1.0 + 1e-12) + 1e-9));

    Track out = empty_like(track);
    out.samples.reserve(last_k + 2);
    std::size_t cursor = 0;
    for (std::size_t k = 0; k <= last_k; ++k) {
        const double t = std::min(t0 + static_cast<double>(k) / rate_hz, t1);
        out.samples.push_back(sample_forward(track, t, cursor));
    }
    out.samples.front() = track.samples.front();
    const double step = 1.0 / rate_hz;
    if (t1 - out.samples.back().t > 0.1 * step) out.samples.push_back(track.samples.back());
    return out;
}

} // namespace smd
