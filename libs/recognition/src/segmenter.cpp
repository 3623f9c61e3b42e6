// The Segmenter (segmenter.hpp). Decisions: docs/decisions.md#422-tokenization. Optional Laplacian
// pre-smoothing (§4.1.1) runs as a cascade of one stream stage per Jacobi iteration, computing
// exactly what smooth_laplacian computes on the track.
//
// The hot path (push) allocates nothing except when the token list grows, and never throws.
#include <smd/recognition/segmenter.hpp>

#include <smd/error.hpp>
#include <smd/rotation.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <string>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

namespace smd::recognition {

namespace {

// Token of each (kind, sign code) where code = (sx+1)·9 + (sy+1)·3 + (sz+1); built once from
// make_token so the id layout stays token.cpp's business.
struct TokenTable {
    std::array<std::array<Token, 27>, 2> ids{};
    TokenTable() {
        for (int kind = 0; kind < 2; ++kind)
            for (int code = 0; code < 27; ++code) {
                if (code == 13) continue;  // (0, 0, 0)
                ids[static_cast<std::size_t>(kind)][static_cast<std::size_t>(code)] =
                    make_token(kind == 0 ? TokenKind::translation : TokenKind::rotation, code / 9 - 1,
                               (code / 3) % 3 - 1, code % 3 - 1);
            }
    }
};

const TokenTable& token_table() {
    static const TokenTable table;
    return table;
}

int axis_sign(double component, double limit) noexcept {
    if (component >= limit) return 1;
    if (component <= -limit) return -1;
    return 0;
}

// `sv`, `sw` are |v|, |ω| (the caller has them already).
Token classify_with_norms(const glm::dvec3& v, const glm::dvec3& w, double sv, double sw,
                          const Thresholds& th) noexcept {
    if (sv <= th.still_speed && sw <= th.still_angular) return kStill;
    const bool translation = sv >= th.rho * sw;
    const glm::dvec3& u = translation ? v : w;
    const double norm = translation ? sv : sw;
    if (!(norm > 0.0) || !std::isfinite(norm)) return kStill;  // no direction to read (or not a number)
    const double limit = th.axis_cos * norm;
    int sx = axis_sign(u.x, limit);
    int sy = axis_sign(u.y, limit);
    int sz = axis_sign(u.z, limit);
    if (sx == 0 && sy == 0 && sz == 0) {
        // Only reachable with axis_cos > 1/√3: take the largest component alone.
        const double ax = std::abs(u.x), ay = std::abs(u.y), az = std::abs(u.z);
        if (ax >= ay && ax >= az)
            sx = u.x < 0.0 ? -1 : 1;
        else if (ay >= az)
            sy = u.y < 0.0 ? -1 : 1;
        else
            sz = u.z < 0.0 ? -1 : 1;
    }
    const int code = (sx + 1) * 9 + (sy + 1) * 3 + (sz + 1);
    return token_table().ids[translation ? 0 : 1][static_cast<std::size_t>(code)];
}

[[noreturn]] void bad_param(const std::string& name, double value, const std::string& expected) {
    throw Error(Location{{}, {}, {}, "segmenter parameter '" + name + "'"},
                std::to_string(value) + " is not " + expected);
}

bool finite_at_least(double value, double low) { return std::isfinite(value) && value >= low; }

bool valid_window(double seconds) { return finite_at_least(seconds, 0.0) && seconds <= kMaxVelocityWindow; }

[[noreturn]] void bad_window(double seconds) {
    bad_param("velocity_window_seconds", seconds, "a duration in [0, " + std::to_string(kMaxVelocityWindow) + "] s");
}

// Bits of a positive double: sign (0), 11 exponent bits, then the mantissa's top 4 bits select one of
// 16 linear sub-bins of the octave. Speeds outside [2^-20, 2^12) (and NaN) go to the end bins.
constexpr std::uint64_t kMinKey = std::uint64_t{1023 - 20} << 4;

std::size_t bin_of(double speed) noexcept {
    const std::uint64_t key = std::bit_cast<std::uint64_t>(speed) >> 48;
    if (key < kMinKey) return 0;
    return static_cast<std::size_t>(std::min<std::uint64_t>(key - kMinKey, Segmenter::SpeedQuantile::kBins - 1));
}

double bin_centre(std::size_t bin) noexcept {
    const std::uint64_t key = kMinKey + bin;
    return std::bit_cast<double>((key << 48) | (std::uint64_t{1} << 47));
}

// rotation_vector (rotation.hpp) with the arctangent's series where the angle is small, as it is
// across a 70 ms window: 2 atan2(s, w) / s = (2 / w)(1 − x²/3 + x⁴/5 − x⁶/7 + …), x = s / w; below
// x = 0.03 the first dropped term (x⁸/9) is under 1e-13, below the quaternion's own rounding after
// normalization. Saves the atan2 call, a tenth of the Segmenter's time.
glm::dvec3 small_rotation_vector(const glm::dquat& q) {
    const double sign = q.w < 0.0 ? -1.0 : 1.0;
    const glm::dvec3 v = sign * glm::dvec3(q.x, q.y, q.z);
    const double w = sign * q.w;
    const double s2 = glm::dot(v, v);
    if (!(s2 < 9e-4 * w * w)) return rotation_vector(q);
    const double x2 = s2 / (w * w);
    return v * ((2.0 / w) * (1.0 - x2 * (1.0 / 3.0 - x2 * (1.0 / 5.0 - x2 / 7.0))));
}

} // namespace

void SegmenterParams::validate() const {
    if (!finite_at_least(rho, 0.0)) bad_param("rho", rho, "a finite number >= 0 (m per rad)");
    if (!finite_at_least(still_floor_speed, 0.0))
        bad_param("still_floor_speed", still_floor_speed, "a finite speed >= 0 (m/s)");
    if (!finite_at_least(still_floor_angular, 0.0))
        bad_param("still_floor_angular", still_floor_angular, "a finite angular speed >= 0 (rad/s)");
    if (!(still_relative >= 0.0 && still_relative < 1.0))
        bad_param("still_relative", still_relative, "in [0, 1)");
    if (!(reference_quantile > 0.0 && reference_quantile <= 1.0))
        bad_param("reference_quantile", reference_quantile, "in (0, 1]");
    if (!finite_at_least(reference_speed, 0.0))
        bad_param("reference_speed", reference_speed, "a finite speed >= 0 (0 = estimate)");
    if (!finite_at_least(reference_angular, 0.0))
        bad_param("reference_angular", reference_angular, "a finite angular speed >= 0 (0 = estimate)");
    if (!(axis_cos > 0.0 && axis_cos <= 1.0)) bad_param("axis_cos", axis_cos, "in (0, 1]");
    if (!(std::isfinite(alpha_seconds) && alpha_seconds > 0.0))
        bad_param("alpha_seconds", alpha_seconds, "a positive duration (s)");
    if (!(finite_at_least(warmup_seconds, 0.0) && warmup_seconds <= 3600.0))
        bad_param("warmup_seconds", warmup_seconds, "a duration in [0, 3600] s");
    if (!valid_window(velocity_window_seconds)) bad_window(velocity_window_seconds);
    if (smooth) {
        if (smoothing.iterations < 0 || smoothing.iterations > kMaxSmoothingIterations)
            bad_param("smoothing.iterations", smoothing.iterations,
                      "in [0, " + std::to_string(kMaxSmoothingIterations) + "]");
        if (!(smoothing.lambda > 0.0 && smoothing.lambda <= 1.0))
            bad_param("smoothing.lambda", smoothing.lambda, "in (0, 1]");
    }
}

Token classify(const glm::dvec3& v, const glm::dvec3& w, const Thresholds& thresholds) noexcept {
    return classify_with_norms(v, w, glm::length(v), glm::length(w), thresholds);
}

std::size_t sensitivity_samples(double rate_hz, double alpha_seconds) {
    if (!(std::isfinite(rate_hz) && rate_hz > 0.0)) bad_param("rate_hz", rate_hz, "a positive rate (Hz)");
    if (!(std::isfinite(alpha_seconds) && alpha_seconds > 0.0))
        bad_param("alpha_seconds", alpha_seconds, "a positive duration (s)");
    const double samples = std::round(alpha_seconds * rate_hz);
    if (samples > 1e9) bad_param("alpha_seconds", alpha_seconds, "a duration of at most 1e9 samples");
    return std::max<std::size_t>(1, static_cast<std::size_t>(samples));
}

std::size_t velocity_half_window(double rate_hz, double window_seconds) {
    if (!(std::isfinite(rate_hz) && rate_hz > 0.0)) bad_param("rate_hz", rate_hz, "a positive rate (Hz)");
    if (!valid_window(window_seconds)) bad_window(window_seconds);
    return static_cast<std::size_t>(std::lround(0.5 * window_seconds * rate_hz));
}

// --- SpeedQuantile ------------------------------------------------------------------------------

void Segmenter::SpeedQuantile::insert(double speed) noexcept {
    const std::size_t bin = bin_of(speed);
    ++m_count[bin];
    ++m_total;
    if (bin < m_bin) ++m_below;
    // 1-based rank of the quantile among the m_total insertions.
    const auto wanted = static_cast<std::uint64_t>(std::ceil(m_quantile * static_cast<double>(m_total)));
    const std::uint64_t rank = std::clamp<std::uint64_t>(wanted, 1, m_total);
    while (m_below + m_count[m_bin] < rank) {
        m_below += m_count[m_bin];
        ++m_bin;
    }
    while (m_below >= rank) {
        --m_bin;
        m_below -= m_count[m_bin];
    }
}

double Segmenter::SpeedQuantile::value() const noexcept { return m_total == 0 ? 0.0 : bin_centre(m_bin); }

void Segmenter::SpeedQuantile::clear() noexcept {
    m_count.fill(0);
    m_total = 0;
    m_below = 0;
    m_bin = 0;
}

// --- Segmenter ----------------------------------------------------------------------------------

Segmenter::Segmenter(double rate_hz, const SegmenterParams& params)
    : m_params(params), m_rate_hz(rate_hz), m_alpha(sensitivity_samples(rate_hz, params.alpha_seconds)),
      m_speed(params.reference_quantile), m_angular(params.reference_quantile) {
    m_params.validate();
    m_half_window = velocity_half_window(rate_hz, m_params.velocity_window_seconds);
    m_warmup_min = static_cast<std::size_t>(std::ceil(kWarmupMinSeconds * rate_hz));
    m_warmup_max = static_cast<std::size_t>(std::ceil(m_params.warmup_seconds * rate_hz));
    m_warming = m_warmup_max > 0 && m_params.reference_speed <= 0.0;
    if (m_half_window > 0) m_window.resize(std::bit_ceil(2 * m_half_window + 1));  // a mask indexes it
    m_times.resize(std::bit_ceil(2 * m_alpha + 2));  // the classified samples of a run and its flicker
    if (m_params.smooth && m_params.smoothing.iterations > 0) {
        m_stages.resize(static_cast<std::size_t>(m_params.smoothing.iterations));
        m_delayed.resize(m_stages.size() + 1);
    }
}

void Segmenter::reset() noexcept {
    for (SmoothingStage& stage : m_stages) stage.count = 0;
    m_pushed = 0;
    m_last_time = 0.0;
    m_finished = false;
    m_consumed = 0;
    m_speed.clear();
    m_angular.clear();
    m_run_count = 0;
    m_run_emitted = false;
    m_interrupted.valid = false;
    m_tokens.clear();
    m_held.clear();
    m_warming = m_warmup_max > 0 && m_params.reference_speed <= 0.0;
}

std::vector<TokenEvent> Segmenter::take_tokens() {
    std::vector<TokenEvent> out;
    out.swap(m_tokens);
    return out;
}

Thresholds Segmenter::thresholds() const noexcept {
    const double sv = m_params.reference_speed > 0.0 ? m_params.reference_speed : m_speed.value();
    const double sw = m_params.reference_angular > 0.0 ? m_params.reference_angular : m_angular.value();
    return Thresholds{m_params.rho, std::max(m_params.still_floor_speed, m_params.still_relative * sv),
                      std::max(m_params.still_floor_angular, m_params.still_relative * sw), m_params.axis_cos};
}

bool Segmenter::push(const Sample& sample) {
    if (m_finished || !std::isfinite(sample.t)) return false;
    if (m_pushed > 0 && !(sample.t > m_last_time)) return false;
    m_last_time = sample.t;
    ++m_pushed;
    if (m_stages.empty()) {
        consume(sample);
    } else {
        // Written before feeding: the slot held a sample consumed k pushes ago.
        m_delayed[(m_pushed - 1) % m_delayed.size()] = sample;
        feed(0, sample.p);
    }
    return true;
}

void Segmenter::finish() {
    if (m_finished) return;
    m_finished = true;
    for (std::size_t level = 0; level < m_stages.size(); ++level) {
        SmoothingStage& stage = m_stages[level];
        // The last sample is an end point: it stays fixed at every level.
        if (stage.count >= 2) feed(level + 1, stage.previous);
    }
    // The last h samples: their windows end at the take's last sample.
    if (m_half_window > 0 && m_consumed > 0) {
        const std::size_t last = m_consumed - 1;
        const std::size_t from = m_consumed > m_half_window ? m_consumed - m_half_window : 0;
        for (std::size_t i = from; i <= last; ++i) windowed_step(i, last);
    }
    if (m_warming) end_warmup(m_params.still_floor_speed);  // too short or too uniform to show its speed
}

// Pushes a position into smoothing stage `level` and on down the cascade. A stage's output for input
// index j ≥ 2 is index j − 1, computed exactly as smooth_laplacian's Jacobi step; index 0 passes
// straight through (a fixed end point). Outputs leave the last stage in index order, k pushes late,
// and are joined with their sample's time and orientation from the ring.
void Segmenter::feed(std::size_t level, glm::dvec3 position) {
    const double lambda = m_params.smoothing.lambda;
    for (; level < m_stages.size(); ++level) {
        SmoothingStage& stage = m_stages[level];
        if (stage.count == 0) {
            stage.previous = position;
            stage.count = 1;
            continue;  // index 0 leaves unchanged
        }
        if (stage.count == 1) {
            stage.older = stage.previous;
            stage.previous = position;
            stage.count = 2;
            return;
        }
        const glm::dvec3 mean = 0.5 * (stage.older + position);
        const glm::dvec3 out = stage.previous + lambda * (mean - stage.previous);
        stage.older = stage.previous;
        stage.previous = position;
        ++stage.count;
        position = out;
    }
    Sample sample = m_delayed[m_consumed % m_delayed.size()];
    sample.p = position;
    consume(sample);
}

void Segmenter::consume(const Sample& sample) {
    const std::size_t index = m_consumed++;
    if (m_half_window > 0) {
        // Unit quaternions in the ring: the window's rotations then invert by conjugation.
        Sample& slot = m_window[index & (m_window.size() - 1)];
        slot = sample;
        slot.q = glm::normalize(sample.q);
        if (index >= m_half_window) windowed_step(index - m_half_window, index);
        return;
    }
    if (index > 0) {
        const double dt = sample.t - m_previous.t;
        const glm::dvec3 v = (glm::inverse(sample.q) * (sample.p - m_previous.p)) / dt;
        const glm::dvec3 w = rotation_vector(glm::inverse(m_previous.q) * sample.q) / dt;
        if (index == 1) step(0, m_previous.t, v, w);  // sample 0 takes sample 1's velocities
        step(index, sample.t, v, w);
    }
    m_previous = sample;
}

// Velocities of sample i over the samples [i − h, last] ∩ [0, ∞), h = m_half_window: the displacement
// and rotation across the window in sample i's frame, divided by the window's duration. Sensor jitter
// of σ per sample becomes σ√2 / (2h Δt) — independent of the rate, since h follows it — and tremor
// faster than the window averages out, where per-sample differences multiply jitter by the rate.
void Segmenter::windowed_step(std::size_t index, std::size_t last) {
    const std::size_t first = index >= m_half_window ? index - m_half_window : 0;
    if (last == first) return;  // a single sample has no velocity
    const std::size_t mask = m_window.size() - 1;
    const Sample& a = m_window[first & mask];
    const Sample& b = m_window[last & mask];
    const Sample& c = m_window[index & mask];
    const double rate = 1.0 / (b.t - a.t);
    const glm::dquat to_c = glm::conjugate(c.q);
    const glm::dvec3 v = (to_c * (b.p - a.p)) * rate;
    const glm::dvec3 w = ((to_c * a.q) * small_rotation_vector(glm::conjugate(a.q) * b.q)) * rate;
    step(index, c.t, v, w);
}

void Segmenter::step(std::size_t index, double t, const glm::dvec3& v, const glm::dvec3& w) {
    const double sv = glm::length(v);
    const double sw = glm::length(w);
    if (!m_warming) return classify_sample(index, t, v, w, sv, sw, thresholds());
    m_held.push_back(Held{index, t, v, w, sv, sw});
    const std::size_t n = m_held.size();
    if (n >= m_warmup_max) return end_warmup(m_params.still_floor_speed);
    if (n < m_warmup_min || n % 8 != 0) return;  // the contrast test every 8 samples
    // Motion against rest: kWarmupMinSeconds of samples kWarmupContrast times faster than the held
    // samples' 10th percentile (the rest's noise and tremor), and than the floor.
    m_held_speeds.clear();
    for (const Held& h : m_held) m_held_speeds.push_back(h.sv);
    const auto k = static_cast<std::ptrdiff_t>(0.1 * static_cast<double>(n - 1));
    std::nth_element(m_held_speeds.begin(), m_held_speeds.begin() + k, m_held_speeds.end());
    const double moving = std::max(m_params.still_floor_speed, kWarmupContrast * m_held_speeds[static_cast<std::size_t>(k)]);
    const auto count = static_cast<std::size_t>(
        std::count_if(m_held.begin(), m_held.end(), [&](const Held& h) { return h.sv >= moving; }));
    if (count >= m_warmup_min) end_warmup(moving);
}

// The held samples, classified in order with S_v at least the reference quantile of the held speeds
// at or above `moving` (the motion, not the rest before it).
void Segmenter::end_warmup(double moving) {
    m_warming = false;
    if (m_held.empty()) return;
    m_held_speeds.clear();
    for (const Held& h : m_held)
        if (h.sv >= moving) m_held_speeds.push_back(h.sv);
    const auto quantile = [&](double q) {
        if (m_held_speeds.empty()) return 0.0;
        const auto k = static_cast<std::ptrdiff_t>(q * static_cast<double>(m_held_speeds.size() - 1));
        std::nth_element(m_held_speeds.begin(), m_held_speeds.begin() + k, m_held_speeds.end());
        return m_held_speeds[static_cast<std::size_t>(k)];
    };
    const double seed = quantile(m_params.reference_quantile);
    // A rest before the first motion (at least kWarmupMinSeconds: a pause, not a stroke's ramp) is
    // measured too (its median speed:
    // tracker noise and tremor), and the held samples are split between the two at their geometric
    // mean when that is higher: a noisy rest before a slow first stroke sits above a tenth of the
    // stroke's speed. A take that starts moving has no such rest (its slow corners are not one).
    m_held_speeds.clear();
    for (const Held& h : m_held) {
        if (h.sv >= moving) break;
        m_held_speeds.push_back(h.sv);
    }
    const double rest = m_held_speeds.size() >= m_warmup_min ? quantile(0.5) : 0.0;
    const double split = std::max(m_params.still_relative * seed, std::sqrt(rest * seed));
    for (const Held& h : m_held) {
        Thresholds th = thresholds();
        th.still_speed = std::max(th.still_speed, split);
        classify_sample(h.index, h.t, h.v, h.w, h.sv, h.sw, th);
    }
    m_held.clear();
}

void Segmenter::classify_sample(std::size_t index, double t, const glm::dvec3& v, const glm::dvec3& w, double sv,
                                double sw, const Thresholds& th) {
    m_times[index & (m_times.size() - 1)] = t;
    const Token token = classify_with_norms(v, w, sv, sw, th);
    // Only motion feeds the statistics, each kind its own: still-phase sensor noise would otherwise
    // drag the take's "moving speed" towards the noise, and translation strokes say nothing about how
    // fast this user rotates.
    if (token != kStill) {
        if (kind_of(token) == TokenKind::translation)
            m_speed.insert(sv);
        else
            m_angular.insert(sw);
    }

    if (m_run_count == 0 || token != m_run_token) {
        if (m_params.absorb_flicker && m_interrupted.valid && token == m_interrupted.token && token != m_run_token) {
            // Back to the class a short run interrupted: that run's samples join this one.
            m_run_count += m_interrupted.count;
            m_run_first = m_interrupted.first;
            m_run_t0 = m_interrupted.t0;
            m_interrupted.valid = false;
            if (m_run_count > m_alpha) {  // the joined samples already make a token (both runs ≤ α)
                const std::size_t last = m_run_first + m_alpha;
                const std::size_t mask = m_times.size() - 1;
                m_tokens.push_back(TokenEvent{token, m_run_first, last, m_run_t0, m_times[last & mask]});
                m_run_count -= m_alpha + 1;
                m_run_first = last + 1;
                m_run_t0 = m_times[m_run_first & mask];
            }
        } else {
            if (token != m_run_token && (m_run_count > 0 || m_run_emitted)) {
                m_interrupted = Interrupted{m_run_token, m_run_count, m_run_count > 0 ? m_run_first : index,
                                            m_run_count > 0 ? m_run_t0 : t, true};
            } else {
                m_interrupted.valid = false;
            }
            m_run_count = 0;
            m_run_first = index;
            m_run_t0 = t;
        }
        m_run_token = token;
    }
    m_run_emitted = false;
    if (++m_run_count > m_alpha) {
        m_tokens.push_back(TokenEvent{token, m_run_first, index, m_run_t0, t});
        m_run_count = 0;
        m_run_emitted = true;
        m_interrupted.valid = false;
    }
}

std::vector<TokenEvent> segment(const Track& track, double rate_hz, const SegmenterParams& params) {
    params.validate();
    for (std::size_t i = 0; i < track.size(); ++i) {
        const double t = track.samples[i].t;
        if (!std::isfinite(t) || (i > 0 && !(t > track.samples[i - 1].t)))
            throw Error(Location{{}, {}, {}, "track '" + track.id + "', sample " + std::to_string(i)},
                        i > 0 ? "time does not increase (" + std::to_string(t) + " after " +
                                    std::to_string(track.samples[i - 1].t) + ")"
                              : "time is not a finite number");
    }
    SegmenterParams unsmoothed = params;
    unsmoothed.smooth = false;
    Segmenter segmenter(rate_hz, unsmoothed);
    const Track smoothed = params.smooth ? smooth_laplacian(track, params.smoothing) : Track{};
    for (const Sample& sample : (params.smooth ? smoothed : track).samples) segmenter.push(sample);
    segmenter.finish();
    return segmenter.take_tokens();
}

} // namespace smd::recognition
