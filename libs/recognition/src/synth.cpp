// Doodle synthesis, thesis §6.4 ("Implicit Actions"): minimal SMD from an action's Levenshtein
// expression (§4.2.3; here Dfa::shortest_word), one straight stroke per token in the prop's current
// local frame (token → direction D of the token's normalized axis signs, magnitude speed / rate — the
// thesis's 2ε), strokes sized by the Segmenter's α rule (§4.2.2: a run of L samples emits
// floor(L/(α+1)) tokens), target reaching by rotation then scaling about the first point (eq. 6.8) and
// the orientation smoothing of eq. 6.9, solved in closed form on the fraction of the target rotation
// each sample carries. The `human` additions (raised minimum-jerk speed bells, corner blends and
// pauses, band-limited tremor) are bounded sample by sample against the Segmenter's thresholds, so
// they never change a planned token. Laban Efforts on an action (smd/effort_profile.hpp's law,
// thesis §4.3) reshape the speeds along its strokes, never their sample counts or directions, so the
// tokens stay the plan's. Also the smd-script/1 parser and the script synthesizer.
#include <smd/recognition/synth.hpp>

#include <smd/effort_profile.hpp>
#include <smd/rotation.hpp>
#include <smd/suggest.hpp>
#include <smd/tremor.hpp>

#include <algorithm>
#include <initializer_list>
#include <array>
#include <cstdio>
#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <string>
#include <utility>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <smd/internal/json.hpp>

namespace smd::recognition {

namespace {

using json::Json;

constexpr glm::dvec3 kUp{0.0, 1.0, 0.0};
// A target needs the doodle to get somewhere: net travel at least this fraction of its path length.
constexpr double kMinNetTravel = 0.1;

std::string action_where(const std::string& name) { return name.empty() ? std::string{} : "action '" + name + "'"; }

[[noreturn]] void fail(const std::string& where, const std::string& message) {
    throw Error(Location{{}, {}, {}, where}, message);
}

std::string seconds(double s) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.3f s", s);
    return buffer;
}

std::string hertz(double rate) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%g Hz", rate);
    return buffer;
}

glm::dvec3 unit_direction(Token token) {
    const auto s = signs_of(token);
    const glm::dvec3 d{static_cast<double>(s[0]), static_cast<double>(s[1]), static_cast<double>(s[2])};
    const double n = glm::length(d);
    return n > 0.0 ? d / n : glm::dvec3{0.0};
}

int axis_count(Token token) {
    const auto s = signs_of(token);
    return std::abs(s[0]) + std::abs(s[1]) + std::abs(s[2]);
}

// ---- planning -----------------------------------------------------------------------------------

struct RunSpec {
    Token token;
    std::size_t k;
};

std::vector<RunSpec> group_runs(const std::vector<Token>& emissions) {
    std::vector<RunSpec> runs;
    for (const Token t : emissions) {
        if (!runs.empty() && runs.back().token == t)
            ++runs.back().k;
        else
            runs.push_back({t, 1});
    }
    return runs;
}

// Sample budget of a run sequence: corners of `corner` samples between runs, and reserves at the
// action's ends where the neighbouring action continues the same token (the runs merge there).
struct Budget {
    std::size_t alpha = 5;
    std::size_t corner = 0;
    std::size_t reserve_left = 0;
    std::size_t reserve_right = 0;

    std::vector<std::size_t> caps(const std::vector<RunSpec>& runs) const {
        std::vector<std::size_t> out(runs.size());
        for (std::size_t r = 0; r < runs.size(); ++r) {
            std::size_t used = 0;
            if (r > 0) used += corner;
            if (r + 1 < runs.size()) used += corner;
            if (r == 0) used += reserve_left;
            if (r + 1 == runs.size()) used += reserve_right;
            out[r] = used >= alpha ? 0 : alpha - used;
        }
        return out;
    }
    std::size_t min_samples(const std::vector<RunSpec>& runs) const {
        std::size_t n = 0;
        for (const RunSpec& r : runs) n += r.k * (alpha + 1);
        return n + (runs.empty() ? 0 : (runs.size() - 1) * corner);
    }
    std::size_t max_samples(const std::vector<RunSpec>& runs) const {
        std::size_t n = min_samples(runs);
        for (const std::size_t c : caps(runs)) n += c;
        return n;
    }
};

std::vector<Token> power(const std::vector<Token>& word, std::size_t times) {
    std::vector<Token> out;
    out.reserve(word.size() * times);
    for (std::size_t i = 0; i < times; ++i) out.insert(out.end(), word.begin(), word.end());
    return out;
}

// Emissions filling `samples` under `budget`, or nullopt when the pattern cannot fill them (too short
// or too long); `why` says which.
std::optional<std::vector<Token>> stretch(const std::vector<Token>& word, const Dfa* dfa, bool cyclic,
                                          std::optional<std::size_t> repeat, std::size_t samples,
                                          const Budget& budget, bool& too_short) {
    too_short = false;
    std::size_t passes = repeat.value_or(1);
    if (cyclic && !repeat && dfa != nullptr) {
        // Fewest passes whose longest strokes reach the duration: long strokes read most robustly.
        while (budget.max_samples(group_runs(power(word, passes))) < samples) {
            const auto next = power(word, passes + 1);
            if (!dfa->matches(next) || budget.min_samples(group_runs(next)) > samples) break;
            ++passes;
        }
    }
    std::vector<Token> emissions = power(word, passes);
    // Single tokens repeated round-robin where the pattern still accepts (§6.4's m segments per token).
    while (dfa != nullptr && budget.max_samples(group_runs(emissions)) < samples) {
        bool grew = false;
        for (std::size_t i = 0; i < emissions.size() && budget.max_samples(group_runs(emissions)) < samples;) {
            std::vector<Token> candidate = emissions;
            candidate.insert(candidate.begin() + static_cast<std::ptrdiff_t>(i), emissions[i]);
            if (dfa->matches(candidate)) {
                emissions = std::move(candidate);
                grew = true;
                i += 2;
            } else {
                ++i;
            }
        }
        if (!grew) break;
    }
    const auto runs = group_runs(emissions);
    if (budget.min_samples(runs) > samples) {
        too_short = true;
        return std::nullopt;
    }
    if (budget.max_samples(runs) < samples) return std::nullopt;
    return emissions;
}

struct PlanContext {
    bool share_left = false;   // the previous action ends with this action's first token
    bool share_right = false;  // the next action starts with this action's last token
};

ActionPlan make_plan(const std::vector<Token>& word, const Dfa* dfa, const ActionRequest& request,
                     const SynthParams& params, const PlanContext& context) {
    params.validate();
    const std::string where = action_where(request.name);
    if (word.empty()) fail(where, "the word to synthesize is empty");
    if (!(request.duration > 0.0) || !std::isfinite(request.duration))
        fail(where, "duration must be positive (got " + std::to_string(request.duration) + ")");
    if (request.repeat && *request.repeat == 0) fail(where, "repeat must be at least 1");
    if (request.repeat && *request.repeat > kMaxRepeat)
        fail(where, "repeat must be at most " + std::to_string(kMaxRepeat) + " (got " +
                        std::to_string(*request.repeat) + ")");
    if (request.duration * params.rate_hz > static_cast<double>(kMaxScriptSamples))
        fail(where, "duration " + seconds(request.duration) + " at " + hertz(params.rate_hz) + " is more than " +
                        std::to_string(kMaxScriptSamples) + " samples");
    if (request.repeat && dfa != nullptr && !dfa->matches(power(word, *request.repeat)))
        fail(where, "the pattern does not accept its word repeated " + std::to_string(*request.repeat) + " times");
    const std::size_t alpha = sensitivity_samples(params.rate_hz, params.alpha_seconds);
    const auto samples = static_cast<std::size_t>(std::llround(request.duration * params.rate_hz));

    Budget budget;
    budget.alpha = alpha;
    budget.reserve_left = context.share_left ? alpha / 2 : 0;
    budget.reserve_right = context.share_right ? alpha - alpha / 2 : 0;
    std::vector<std::size_t> corner_options;
    if (params.human && params.human_params.blend_corners && alpha >= 2) corner_options.push_back(alpha / 2);
    corner_options.push_back(0);

    std::optional<std::vector<Token>> emissions;
    bool too_short = false;
    for (const std::size_t corner : corner_options) {
        budget.corner = corner;
        emissions = stretch(word, dfa, request.cyclic, request.repeat, samples, budget, too_short);
        if (emissions) break;
    }
    if (!emissions) {
        // Report the plain bounds of the word as given (one pass unless repeat says otherwise).
        budget.corner = 0;
        const auto runs = group_runs(power(word, request.repeat.value_or(1)));
        const double lo = static_cast<double>(budget.min_samples(runs)) / params.rate_hz;
        if (too_short && static_cast<double>(samples) >= static_cast<double>(budget.min_samples(runs)))
            // Long enough, but between two lengths the runs can take: next to a neighbour that shares
            // this action's edge token, a run's length is constrained to steps of α + 1 samples.
            fail(where, "duration " + seconds(request.duration) + " cannot be filled exactly at " +
                            hertz(params.rate_hz) + " (runs of " + std::to_string(alpha + 1) +
                            " samples per token, partly shared with the neighbouring action): lengthen or "
                            "shorten it by a few hundredths of a second");
        if (too_short)
            fail(where, "duration " + seconds(request.duration) + " is too short: its " +
                            std::to_string(word.size()) + "-token word needs at least " + seconds(lo) + " at " +
                            hertz(params.rate_hz));
        const double hi = static_cast<double>(budget.max_samples(runs)) / params.rate_hz;
        fail(where, "duration " + seconds(request.duration) + " is longer than the pattern can fill (" +
                        seconds(hi) + " with " + format_tokens(power(word, request.repeat.value_or(1))) +
                        " and no token it lets repeat): split it or add an Idle");
    }

    ActionPlan plan;
    plan.emissions = *emissions;
    plan.samples = samples;
    const auto runs = group_runs(plan.emissions);
    const auto caps = budget.caps(runs);
    std::vector<std::size_t> extra(runs.size(), 0);
    std::size_t left = samples - budget.min_samples(runs);
    while (left > 0) {
        bool added = false;
        for (std::size_t r = 0; r < runs.size() && left > 0; ++r)
            if (extra[r] < caps[r]) {
                ++extra[r];
                --left;
                added = true;
            }
        if (!added) break;  // unreachable: max_samples ≥ samples
    }
    for (std::size_t r = 0; r < runs.size(); ++r)
        plan.strokes.push_back({runs[r].token, runs[r].k, runs[r].k * (alpha + 1) + extra[r],
                                r + 1 < runs.size() ? budget.corner : 0});
    return plan;
}

// ---- sample generation --------------------------------------------------------------------------

// One sample's local motion: position step in the frame of the sample's own orientation (so that
// q_i⁻¹ (p_i − p_{i−1}) = d exactly, docs/decisions.md#411-spatial-motion-doodle) and the local
// rotation vector from the previous sample.
struct Increment {
    glm::dvec3 d{0.0};
    glm::dvec3 theta{0.0};
    bool turnable = false;  // a translation core sample: may carry part of a target's turn (eq. 6.9)
};

// State carried along a track while actions are appended.
struct TrackState {
    std::mt19937_64 rng;
    Tremor position_tremor;
    Tremor angular_tremor;
    Track track;
    Pose pose;
    double t0 = 0.0;  // s: the time of the track's first sample (a script's start.t)
};

double safe_ratio(double limit, double bound) { return bound > 0.0 ? std::min(1.0, limit / bound) : 1.0; }

// Angular margin (rad) of a token's direction to the boundary of its bin (Segmenter rule: an axis
// counts when its normalized component is ≥ axis_cos).
double bin_margin(Token token, double axis_cos) {
    const double edge = std::acos(std::clamp(axis_cos, -1.0, 1.0));
    const double k = static_cast<double>(axis_count(token));
    const double to_nonzero = edge - std::acos(1.0 / std::sqrt(k));
    const double to_zero = k < 3.0 ? std::numbers::pi / 2.0 - edge : to_nonzero;
    return std::max(0.0, std::min(to_nonzero, to_zero));
}

// Per-sample progress of the Time warp `time` over n samples, raised by a floor: mean 1.
std::vector<double> warped_speeds(double time, std::size_t n, double floor) {
    std::vector<double> out(n, 1.0);
    const double count = static_cast<double>(n);
    for (std::size_t j = 0; j < n; ++j) {
        const double ds = time_progress(time, (static_cast<double>(j) + 1.0) / count) -
                          time_progress(time, static_cast<double>(j) / count);
        out[j] = floor + (1.0 - floor) * count * ds;
    }
    return out;
}

// Weight's uniformity on a straight stroke (§4.3: Strong and Light "mostly differ in the uniform
// aspect of motions as well as their amplitude"). A curved gesture renders it by following
// equi-affine arc length (effort_profile.hpp); a straight stroke has none (κ = 0), so Light evens the
// stroke's speed bell about its mean (kLightEvenness of its variation gone at Light) and Strong
// sharpens it (each speed's ratio to the mean raised to 1 + kStrongSharpness, renormalized), the
// mean — the stroke's length — kept either way. Unlike amplitude, this survives the scaling that
// reaches a target (eq. 6.8): a Light Walk to a place was the neutral Walk there. It shapes the bell
// before Sudden's beats are blended in, so a Sudden Light stroke keeps its impulses (evening those
// read Flicks as Sustained: held-out Time 0.97 → 0.81).
constexpr double kLightEvenness = 0.7;
constexpr double kStrongSharpness = 0.5;
void apply_weight_uniformity(std::vector<double>& speeds, double weight) {
    if (speeds.empty() || weight == 0.0) return;
    double mean = 0.0;
    for (const double v : speeds) mean += v;
    mean /= static_cast<double>(speeds.size());
    if (!(mean > 0.0)) return;
    if (weight < 0.0) {
        const double keep = 1.0 - kLightEvenness * std::min(1.0, -weight);
        for (double& v : speeds) v = mean + (v - mean) * keep;
        return;
    }
    const double power = 1.0 + kStrongSharpness * std::min(1.0, weight);
    double sum = 0.0;
    for (double& v : speeds) {
        v = std::pow(std::max(v, 0.0) / mean, power);
        sum += v;
    }
    const double scale = mean * static_cast<double>(speeds.size()) / sum;
    for (double& v : speeds) v *= scale;
}

// The speed profile of one Effort-rendered stroke of n samples emitting `emissions` tokens (synth.hpp,
// "Effort"). Sustained … neutral: the Time warp over the whole stroke, floor 0.6 … 0.4, one smooth
// bell. Neutral … Sudden: blended with a front-loaded impulse at every token's window (floor 0.35):
// a sudden hand moves in quick beats, whatever the stroke's length. Then × the action's Weight
// factors, clamped to [kEffortMinSpeed, 4].
std::vector<double> effort_stroke_profile(const EffortRendering& r, std::size_t n, std::size_t emissions,
                                          double amplitude, const std::vector<double>& bursts, std::size_t offset) {
    std::vector<double> out = warped_speeds(std::min(r.time, 0.0), n, 0.4 - 0.2 * std::min(r.time, 0.0));
    apply_weight_uniformity(out, r.weight);
    if (r.time > 0.0) {
        const std::size_t beats = std::max<std::size_t>(1, std::min(emissions, n));
        std::size_t start = 0;
        for (std::size_t b = 0; b < beats; ++b) {
            const std::size_t end = n * (b + 1) / beats;
            const std::vector<double> beat = warped_speeds(1.0, end - start, 0.35);
            for (std::size_t j = start; j < end; ++j) out[j] = (1.0 - r.time) * out[j] + r.time * beat[j - start];
            start = end;
        }
    }
    for (std::size_t j = 0; j < n; ++j) out[j] = std::clamp(out[j] * amplitude * bursts[offset + j], kEffortMinSpeed, 4.0);
    return out;
}

std::vector<Increment> generate(const ActionPlan& plan, const SynthParams& params, TrackState& state,
                                std::size_t first_index, const Effort& effort = {}) {
    const double dt = 1.0 / params.rate_hz;
    const double step = params.speed * dt;
    const double angular_step = params.angular_speed * dt;
    const HumanParams& h = params.human_params;
    std::vector<Increment> out;
    out.reserve(plan.samples);

    enum class Role { translation_core, rotation_core, still, corner };
    struct Limits {
        double position;
        double angular;
    };
    std::vector<Limits> limits;  // human only: tremor bounds per sample

    // Effort: Weight's factors over the whole action (bursts about every 0.5 s), Time's per stroke.
    const bool rendered = !effort.neutral();
    const EffortRendering rendering = effort_rendering(effort);
    const double amplitude = std::sqrt(rendering.amplitude_scale);
    std::vector<double> bursts(plan.samples, 1.0);
    if (rendered && rendering.speed_nonuniformity > 0.0 && plan.samples > 0) {
        const double n = static_cast<double>(plan.samples);
        const double k = std::max(1.0, std::round(n * dt / 0.5));
        for (std::size_t i = 0; i < plan.samples; ++i)
            bursts[i] = 1.0 - 0.5 * rendering.speed_nonuniformity *
                                  std::cos(2.0 * std::numbers::pi * k * (static_cast<double>(i) + 0.5) / n);
    }
    std::size_t offset = 0;  // the stroke's first sample in the action

    std::uniform_real_distribution<double> unit(-1.0, 1.0), coin(0.0, 1.0);
    for (std::size_t s = 0; s < plan.strokes.size(); ++s) {
        const Stroke& stroke = plan.strokes[s];
        const TokenKind kind = kind_of(stroke.token);
        const glm::dvec3 dir = unit_direction(stroke.token);
        const double factor = params.human ? 1.0 + h.speed_jitter * unit(state.rng) : 1.0;
        // Raised minimum-jerk bell, mean 1 over the stroke (same length as the constant-speed stroke).
        std::vector<double> profile(stroke.samples, 1.0);
        if (rendered && stroke.samples > 0) {
            profile = effort_stroke_profile(rendering, stroke.samples, stroke.emissions, amplitude, bursts, offset);
        } else if (params.human && stroke.samples > 0) {
            double sum = 0.0;
            for (std::size_t j = 0; j < stroke.samples; ++j) {
                const double tau = (static_cast<double>(j) + 0.5) / static_cast<double>(stroke.samples);
                profile[j] = h.speed_floor + (1.0 - h.speed_floor) * 16.0 * tau * tau * (1.0 - tau) * (1.0 - tau);
                sum += profile[j];
            }
            for (double& p : profile) p *= static_cast<double>(stroke.samples) / sum;
        }
        const double kappa = std::sin(bin_margin(stroke.token, h.axis_cos) / 2.0);
        for (std::size_t j = 0; j < stroke.samples; ++j) {
            Increment inc;
            Limits lim{0.5 * h.still_floor_speed * dt, 0.5 * h.still_floor_angular * dt};
            if (kind == TokenKind::translation) {
                const double m = step * factor * profile[j];
                inc.d = m * dir;
                inc.turnable = true;
                lim = {kappa * m, 0.25 * m / h.rho};
            } else if (kind == TokenKind::rotation) {
                const double m = angular_step * factor * profile[j];
                inc.theta = m * dir;
                lim = {0.25 * h.rho * m, kappa * m};
            }
            out.push_back(inc);
            limits.push_back(lim);
        }
        offset += stroke.samples + stroke.corner;
        if (stroke.corner > 0 && s + 1 < plan.strokes.size()) {
            const Stroke& next = plan.strokes[s + 1];
            const bool pause = coin(state.rng) < h.pause_probability;
            const glm::dvec3 a = unit_direction(stroke.token), b = unit_direction(next.token);
            const bool at = kind_of(stroke.token) == TokenKind::translation;
            const bool bt = kind_of(next.token) == TokenKind::translation;
            const bool ar = kind_of(stroke.token) == TokenKind::rotation;
            const bool br = kind_of(next.token) == TokenKind::rotation;
            for (std::size_t j = 0; j < stroke.corner; ++j) {
                Increment inc;
                if (!pause) {
                    const double w = (static_cast<double>(j) + 1.0) / (static_cast<double>(stroke.corner) + 1.0);
                    const glm::dvec3 dv = (at ? (1.0 - w) * a : glm::dvec3{0.0}) + (bt ? w * b : glm::dvec3{0.0});
                    const glm::dvec3 dw = (ar ? (1.0 - w) * a : glm::dvec3{0.0}) + (br ? w * b : glm::dvec3{0.0});
                    const double scale = h.speed_floor * factor * (rendered ? amplitude : 1.0);
                    inc.d = scale * step * dv;
                    inc.theta = scale * angular_step * dw;
                }
                out.push_back(inc);
                limits.push_back({0.5 * h.still_floor_speed * dt, 0.5 * h.still_floor_angular * dt});
            }
        }
    }

    if (params.human) {
        const double pos_bound = state.position_tremor.max_rate() * dt;
        const double ang_bound = state.angular_tremor.max_rate() * dt;
        for (std::size_t i = 0; i < out.size(); ++i) {
            const double t1 = static_cast<double>(first_index + i) * dt;
            const double t0 = t1 - dt;
            const glm::dvec3 de = state.position_tremor.at(t1) - state.position_tremor.at(t0);
            const glm::dvec3 dr = state.angular_tremor.at(t1) - state.angular_tremor.at(t0);
            out[i].d += safe_ratio(limits[i].position, pos_bound) * de;
            out[i].theta += safe_ratio(limits[i].angular, ang_bound) * dr;
        }
    }
    return out;
}

// Rotation taking direction `from` onto `to`: first about the vertical (headings), then the least
// rotation for what remains (elevation), so level targets never tilt the prop.
glm::dquat align(const glm::dvec3& from, const glm::dvec3& to) {
    glm::dquat yaw{1.0, 0.0, 0.0, 0.0};
    const glm::dvec3 fh{from.x, 0.0, from.z}, th{to.x, 0.0, to.z};
    if (glm::length(fh) > 1e-9 * glm::length(from) && glm::length(th) > 1e-9 * glm::length(to)) {
        const double angle = std::atan2(glm::dot(glm::cross(fh, th), kUp), glm::dot(fh, th));
        yaw = glm::angleAxis(angle, kUp);
    }
    const glm::dvec3 f = glm::normalize(yaw * from), t = glm::normalize(to);
    const glm::dvec3 c = glm::cross(f, t);
    const double sin_angle = glm::length(c), cos_angle = glm::dot(f, t);
    glm::dquat rest{1.0, 0.0, 0.0, 0.0};
    if (sin_angle > 1e-15) {
        rest = glm::angleAxis(std::atan2(sin_angle, cos_angle), c / sin_angle);
    } else if (cos_angle < 0.0) {
        glm::dvec3 axis = glm::cross(f, kUp);
        if (glm::length(axis) < 1e-9) axis = glm::cross(f, glm::dvec3{1.0, 0.0, 0.0});
        rest = glm::angleAxis(std::numbers::pi, glm::normalize(axis));
    }
    return glm::normalize(rest * yaw);
}

// Appends the samples of one action to the track: plain integration, or target reaching (eq. 6.8)
// with the turn spread by eq. 6.9.
void append(TrackState& state, std::vector<Increment> incs, const std::optional<glm::dvec3>& target,
            const SynthParams& params, const std::string& where) {
    const bool first_of_track = state.track.samples.empty();
    if (first_of_track && !incs.empty()) incs.front() = Increment{};  // sample 0 is the start pose
    const std::size_t n = incs.size();
    const double dt = 1.0 / params.rate_hz;
    const glm::dvec3 c1 = state.pose.p;

    // Unturned orientations and world steps of the minimal doodle.
    std::vector<glm::dquat> q0(n);
    std::vector<glm::dvec3> e(n);
    glm::dquat q = state.pose.q;
    for (std::size_t i = 0; i < n; ++i) {
        q = glm::normalize(q * quat_from_rotation_vector(incs[i].theta));
        q0[i] = q;
        e[i] = q * incs[i].d;
    }

    std::vector<double> u(n, 0.0);
    glm::dquat rotation{1.0, 0.0, 0.0, 0.0};
    double scale = 1.0;
    if (target) {
        const glm::dvec3 w = *target - c1;
        if (glm::length(w) < 1e-12) fail(where, "the target is the action's start point");
        // eq. 6.9 in closed form: minimizing Σ w_j (u_j − u_{j−1})² + γ1 (u_0 − 0)² + γ2 (u_{n−1} − 1)²
        // (u_j = the fraction of the target rotation sample j carries; the initial increments are 0, as
        // the rigid result has all u = 1; γ1 = γ2 = n/2) is a chain of springs in series: each drop is
        // proportional to its compliance 1/w_j. w_j = mean|d| / |d_j| on translation samples (1 when the
        // speed is constant, as in the thesis) and ∞ elsewhere: rotation and still samples must keep
        // their own rotation or they would read as other tokens.
        double mean_d = 0.0, count = 0.0;
        for (const Increment& inc : incs)
            if (inc.turnable) {
                mean_d += glm::length(inc.d);
                count += 1.0;
            }
        std::vector<double> compliance(n + 1, 0.0);  // [j] before sample j, [n] the end term
        const double gamma = static_cast<double>(n) / 2.0;
        double total = 0.0;
        if (params.smooth_orientation && count > 0.0) {
            mean_d /= count;
            for (std::size_t j = 0; j < n; ++j)
                if (incs[j].turnable) compliance[j] = j == 0 ? 1.0 / gamma : glm::length(incs[j].d) / mean_d;
            compliance[n] = 1.0 / gamma;
            for (const double c : compliance) total += c;
            double acc = 0.0;
            for (std::size_t j = 0; j < n; ++j) {
                acc += compliance[j] / total;
                u[j] = acc;
            }
        } else {
            std::fill(u.begin(), u.end(), 1.0);  // rigid: the whole turn at the first sample
        }
        const auto end_of = [&](const glm::dquat& r) {
            const glm::dvec3 rv = rotation_vector(r);
            glm::dvec3 sum{0.0};
            for (std::size_t j = 0; j < n; ++j) sum += quat_from_rotation_vector(u[j] * rv) * e[j];
            return sum;
        };
        // Aiming a doodle that ends (nearly) where it started would blow it up out of all proportion.
        double path = 0.0;
        for (const glm::dvec3& step : e) path += glm::length(step);
        glm::dvec3 net{0.0};
        for (const glm::dvec3& step : e) net += step;
        if (!(glm::length(net) >= kMinNetTravel * path))
            fail(where, "the doodle returns to its start, so it cannot aim at a target (net travel " +
                            std::to_string(path > 0.0 ? glm::length(net) / path : 0.0) + " of its path length)");
        // The end displacement depends on the rotation through the partial turns: fixed-point
        // iteration, then the (tiny) residual is applied rigidly so the end lands exactly.
        for (int iteration = 0; iteration < 200; ++iteration) {
            const glm::dvec3 end = end_of(rotation);
            if (glm::length(end) < 1e-12) fail(where, "the doodle returns to its start, so it cannot aim at a target");
            const glm::dquat residual = align(end, w);
            if (angle_between(residual, glm::dquat{1.0, 0.0, 0.0, 0.0}) < 1e-13) break;
            rotation = glm::normalize(residual * rotation);
        }
        const glm::dvec3 rv = rotation_vector(rotation);
        glm::dvec3 end = end_of(rotation);
        if (glm::length(end) < 1e-12) fail(where, "the doodle returns to its start, so it cannot aim at a target");
        const glm::dquat residual = align(end, w);
        end = residual * end;
        scale = glm::length(w) / glm::length(end);
        // Turning faster than |v| / ρ would read the translation samples as rotations.
        const double budget = params.human ? 0.25 : 0.5;
        double previous = 0.0;
        for (std::size_t j = 0; j < n; ++j) {
            const double turn = (u[j] - previous) * glm::length(rv);
            previous = u[j];
            if (!incs[j].turnable || !params.smooth_orientation) continue;
            if (turn > budget * scale * glm::length(incs[j].d) / params.human_params.rho)
                fail(where, "reaching the target needs a turn of " + std::to_string(glm::length(rv)) +
                                " rad, too sharp for a translation of this length (the prop may turn at most "
                                "|v| / rho while translating): lengthen the action or aim nearer its heading");
        }
        for (std::size_t j = 0; j < n; ++j) q0[j] = glm::normalize(residual * quat_from_rotation_vector(u[j] * rv) * q0[j]);
    }

    glm::dvec3 p = c1;
    const std::size_t base = state.track.samples.size();
    for (std::size_t i = 0; i < n; ++i) {
        p += scale * (q0[i] * incs[i].d);
        Sample sample;
        sample.t = state.t0 + static_cast<double>(base + i) * dt;
        sample.p = p;
        sample.q = q0[i];
        state.track.samples.push_back(sample);
    }
    if (target && n > 0) state.track.samples.back().p = *target;  // rounding only
    if (n > 0) state.pose = {state.track.samples.back().p, state.track.samples.back().q};
}

TrackState start_track(const SynthParams& params, std::uint64_t seed, const Pose& start) {
    TrackState state;
    state.rng.seed(seed);
    const HumanParams& h = params.human_params;
    state.position_tremor = Tremor(state.rng, h.tremor_amplitude, h.tremor_min_hz, h.tremor_max_hz);
    state.angular_tremor = Tremor(state.rng, h.tremor_angular_amplitude, h.tremor_min_hz, h.tremor_max_hz);
    state.pose = start;
    return state;
}

void check_finite(double value, const std::string& field, const std::string& expected, bool ok) {
    if (!std::isfinite(value) || !ok)
        throw Error(Location{{}, {}, {}, "synthesis parameter '" + field + "'"},
                    "must be " + expected + " (got " + std::to_string(value) + ")");
}

} // namespace

void SynthParams::validate() const {
    check_finite(rate_hz, "rate_hz", "positive", rate_hz > 0.0);
    check_finite(speed, "speed", "positive", speed > 0.0);
    check_finite(angular_speed, "angular_speed", "positive", angular_speed > 0.0);
    check_finite(alpha_seconds, "alpha_seconds", "positive", alpha_seconds > 0.0);
    const HumanParams& h = human_params;
    check_finite(h.speed_floor, "speed_floor", "in (0, 1]", h.speed_floor > 0.0 && h.speed_floor <= 1.0);
    check_finite(h.speed_jitter, "speed_jitter", "in [0, 0.5]", h.speed_jitter >= 0.0 && h.speed_jitter <= 0.5);
    check_finite(h.tremor_amplitude, "tremor_amplitude", "non-negative", h.tremor_amplitude >= 0.0);
    check_finite(h.tremor_angular_amplitude, "tremor_angular_amplitude", "non-negative", h.tremor_angular_amplitude >= 0.0);
    check_finite(h.tremor_min_hz, "tremor_min_hz", "positive", h.tremor_min_hz > 0.0);
    check_finite(h.tremor_max_hz, "tremor_max_hz", "at least tremor_min_hz", h.tremor_max_hz >= h.tremor_min_hz);
    check_finite(h.pause_probability, "pause_probability", "in [0, 1]", h.pause_probability >= 0.0 && h.pause_probability <= 1.0);
    check_finite(h.rho, "rho", "positive", h.rho > 0.0);
    check_finite(h.still_floor_speed, "still_floor_speed", "non-negative", h.still_floor_speed >= 0.0);
    check_finite(h.still_floor_angular, "still_floor_angular", "non-negative", h.still_floor_angular >= 0.0);
    check_finite(h.axis_cos, "axis_cos", "in (0, 1)", h.axis_cos > 0.0 && h.axis_cos < 1.0);
}

Pose pose_from_yaw(const glm::dvec3& p, double yaw) { return Pose{p, glm::angleAxis(yaw, kUp)}; }

std::vector<Token> levenshtein_word(const Pattern& pattern) {
    auto word = pattern.dfa().shortest_word();
    if (!word) fail(action_where(pattern.action()), "the pattern accepts no word");
    if (word->empty()) fail(action_where(pattern.action()), "the pattern's shortest word is empty (nothing to draw)");
    return *word;
}

ActionPlan plan_action(const Pattern& pattern, const ActionRequest& request, const SynthParams& params) {
    return make_plan(levenshtein_word(pattern), &pattern.dfa(), request, params, {});
}

Track synthesize_action(const Pattern& pattern, const ActionRequest& request, const SynthParams& params,
                        const Pose& start) {
    const ActionPlan plan = plan_action(pattern, request, params);
    TrackState state = start_track(params, params.seed, start);
    append(state, generate(plan, params, state, 0, request.effort), request.target, params, action_where(request.name));
    return std::move(state.track);
}

Track synthesize_word(std::span<const Token> word, double duration_s, const SynthParams& params, const Pose& start) {
    ActionRequest request;
    request.duration = duration_s;
    const ActionPlan plan = make_plan(std::vector<Token>(word.begin(), word.end()), nullptr, request, params, {});
    TrackState state = start_track(params, params.seed, start);
    append(state, generate(plan, params, state, 0), std::nullopt, params, {});
    return std::move(state.track);
}

// ---- scripts ------------------------------------------------------------------------------------

namespace {

std::string place(std::size_t track, std::optional<std::size_t> action = std::nullopt) {
    std::string where = "track " + std::to_string(track + 1);
    if (action) where += ", action " + std::to_string(*action + 1);
    return where;
}

// Errors at a value of the script: file, line and column of where the value starts, and `where`.
class ScriptReader {
public:
    explicit ScriptReader(const json::Document& document) : m_doc(document), m_ctx(document) {}

    // Where `value` is (file, line, column), for errors found later against the library.
    Location locate(const Json& value, const std::string& where) const {
        const auto it = m_doc.offsets.of.find(&value);
        Location at = it == m_doc.offsets.of.end() ? Location{m_doc.source, {}, {}, {}}
                                                   : text_location(m_doc.source, m_doc.text, it->second);
        at.where = where;
        return at;
    }

    [[noreturn]] void fail(const Json& value, const std::string& where, const std::string& message) const {
        m_ctx.fail_at(value, where, message);
    }
    // A script is a contract, not a place for user data: a member it does not know is a typo
    // ("efort" would drop the effort silently), refused at its place (docs/reading.md).
    void only(const Json& object, std::initializer_list<std::string_view> known, const std::string& where) const {
        for (auto it = object.begin(); it != object.end(); ++it) {
            if (std::find(known.begin(), known.end(), it.key()) != known.end()) continue;
            std::string names;
            for (const std::string_view name : known) names += (names.empty() ? "" : ", ") + std::string(name);
            fail(*it, where, "unknown member '" + it.key() + "' (expected " + names + ")");
        }
    }
    // Numbers from the reading layer are finite: 1e999 is refused where it is written.
    glm::dvec3 vec3(const Json& value, const std::string& where, const std::string& what) const {
        if (!value.is_array() || value.size() != 3) fail(value, where, what + " must be an array of 3 numbers");
        glm::dvec3 out{0.0};
        for (std::size_t i = 0; i < 3; ++i) {
            if (!value[i].is_number()) fail(value[i], where, what + " must be an array of 3 finite numbers");
            out[static_cast<glm::length_t>(i)] = value[i].get<double>();
        }
        return out;
    }
    const Json& member(const Json& object, const char* key, const std::string& where) const {
        const auto it = object.find(key);
        if (it == object.end()) fail(object, where, std::string("missing '") + key + "'");
        return *it;
    }
    double number(const Json& value, const char* key, const std::string& where) const {
        if (!value.is_number()) fail(value, where, std::string("'") + key + "' must be a finite number");
        return value.get<double>();
    }
    std::string string(const Json& object, const char* key, const std::string& where, bool required) const {
        const auto it = object.find(key);
        if (it == object.end()) {
            if (required) fail(object, where, std::string("missing '") + key + "'");
            return {};
        }
        if (!it->is_string()) fail(*it, where, std::string("'") + key + "' must be a string");
        return it->get<std::string>();
    }
    // "effort": {"space", "time", "weight", "flow"}, each optional, a number in [-1, 1].
    Effort effort(const Json& value, const std::string& where) const {
        if (!value.is_object())
            fail(value, where, "'effort' must be an object with \"space\", \"time\", \"weight\" or \"flow\"");
        Effort out;
        for (auto it = value.begin(); it != value.end(); ++it) {
            std::optional<double>* slot = it.key() == "space"    ? &out.space
                                          : it.key() == "time"   ? &out.time
                                          : it.key() == "weight" ? &out.weight
                                          : it.key() == "flow"   ? &out.flow
                                                                 : nullptr;
            if (slot == nullptr)
                fail(*it, where, "'effort' has an unknown member '" + it.key() + "' (space, time, weight or flow)");
            if (!it->is_number() || it->get<double>() < -1.0 || it->get<double>() > 1.0)
                fail(*it, where, "effort '" + it.key() + "' must be a number in [-1, 1] (got " + it->dump() + ")");
            *slot = it->get<double>();
        }
        return out;
    }

private:
    const json::Document& m_doc;
    json::Context m_ctx;
};

std::string seconds_text(double s) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%g s", s);
    return buffer;
}

} // namespace

Script parse_script(std::string_view text, const std::string& source) {
    const json::Document parsed = json::parse_located(text, source);
    const ScriptReader r(parsed);
    const Json& doc = parsed.root;
    if (!doc.is_object()) r.fail(doc, "", "a script must be a JSON object");
    r.only(doc, {"format", "rate_hz", "library", "tracks"}, "");
    if (r.string(doc, "format", "", true) != "smd-script/1")
        r.fail(doc["format"], "", "format must be \"smd-script/1\"");
    Script script;
    if (const auto rate = doc.find("rate_hz"); rate != doc.end()) {
        script.rate_hz = r.number(*rate, "rate_hz", "rate_hz");
        if (!(script.rate_hz > 0.0)) r.fail(*rate, "rate_hz", "must be positive");
        if (script.rate_hz > kMaxScriptRateHz)
            r.fail(*rate, "rate_hz", "must be at most " + hertz(kMaxScriptRateHz) + " (got " + hertz(script.rate_hz) + ")");
    }
    script.library = r.string(doc, "library", "", false);
    const auto tracks = doc.find("tracks");
    if (tracks == doc.end() || !tracks->is_array() || tracks->empty())
        r.fail(tracks == doc.end() ? doc : *tracks, "", "'tracks' must be a non-empty array");
    // Samples the whole script asks for, counted as the actions are read (see kMaxScriptSamples).
    double script_samples = 0.0;
    // start.face values, resolved once every track's start is known (a track may face a later one).
    struct Face {
        std::size_t track;
        const Json* value;
    };
    std::vector<Face> faces;
    for (std::size_t ti = 0; ti < tracks->size(); ++ti) {
        const Json& jt = (*tracks)[ti];
        const std::string at = place(ti);
        if (!jt.is_object()) r.fail(jt, at, "a track must be an object");
        r.only(jt, {"id", "character", "start", "actions"}, at);
        ScriptTrack track;
        track.id = r.string(jt, "id", at, true);
        if (track.id.empty()) r.fail(jt["id"], at, "'id' must not be empty");
        for (const ScriptTrack& other : script.tracks)
            if (other.id == track.id) r.fail(jt["id"], at, "duplicate track id '" + track.id + "'");
        track.character = r.string(jt, "character", at, false);
        if (const auto start = jt.find("start"); start != jt.end()) {
            const std::string sat = place(ti) + ", start";
            if (!start->is_object()) r.fail(*start, sat, "'start' must be an object");
            r.only(*start, {"p", "yaw", "face", "t"}, sat);
            glm::dvec3 p{0.0};
            double yaw = 0.0;
            if (const auto jp = start->find("p"); jp != start->end()) p = r.vec3(*jp, sat, "'p'");
            const auto jy = start->find("yaw");
            if (jy != start->end()) yaw = r.number(*jy, "yaw", sat);
            if (const auto jf = start->find("face"); jf != start->end()) {
                if (jy != start->end()) r.fail(*jf, sat, "give either 'yaw' or 'face', not both");
                if (!jf->is_string() || jf->get<std::string>().empty())
                    r.fail(*jf, sat, "'face' must be the id of another track");
                faces.push_back({ti, &*jf});
            }
            if (const auto jt0 = start->find("t"); jt0 != start->end()) {
                track.start_time = r.number(*jt0, "t", sat);
                if (track.start_time < 0.0 || track.start_time > kMaxTrackSeconds)
                    r.fail(*jt0, sat, "'t' must lie in [0, " + seconds_text(kMaxTrackSeconds) + "] (got " +
                                          seconds_text(track.start_time) + ")");
            }
            track.start = pose_from_yaw(p, yaw);
        }
        const auto actions = jt.find("actions");
        if (actions == jt.end() || !actions->is_array() || actions->empty())
            r.fail(actions == jt.end() ? jt : *actions, at, "'actions' must be a non-empty array");
        double track_seconds = 0.0;
        for (std::size_t ai = 0; ai < actions->size(); ++ai) {
            const Json& ja = (*actions)[ai];
            const std::string aat = place(ti, ai);
            if (!ja.is_object()) r.fail(ja, aat, "an action must be an object");
            r.only(ja, {"action", "interaction", "role", "duration", "target", "effort", "repeat"}, aat);
            ScriptAction action;
            const auto jaction = ja.find("action");
            const auto jinteraction = ja.find("interaction");
            const auto jrole = ja.find("role");
            if (jinteraction == ja.end()) {
                if (jrole != ja.end()) r.fail(*jrole, aat, "'role' belongs with an 'interaction'");
                if (jaction == ja.end()) r.fail(ja, aat, "missing 'action' (or 'interaction' and its 'role')");
                action.action = r.string(ja, "action", aat, true);
                action.at = r.locate(*jaction, aat);
            } else {
                if (jaction != ja.end())
                    r.fail(*jinteraction, aat, "give either 'action' or 'interaction' (with its 'role'), not both");
                action.interaction = r.string(ja, "interaction", aat, true);
                if (action.interaction.empty()) r.fail(*jinteraction, aat, "'interaction' must not be empty");
                action.at = r.locate(*jinteraction, aat);
                if (jrole == ja.end()) r.fail(ja, aat, "missing 'role' (the index of the role this track performs)");
                // The reading layer stores every non-negative integer as unsigned.
                if (!jrole->is_number_unsigned())
                    r.fail(*jrole, aat, "'role' must be a role index (an integer from 0)");
                action.role = static_cast<std::size_t>(jrole->get<std::uint64_t>());
                action.role_at = r.locate(*jrole, aat);
            }
            const Json& duration = r.member(ja, "duration", aat);
            action.duration = r.number(duration, "duration", aat);
            if (!(action.duration > 0.0))
                r.fail(duration, aat, "'duration' must be positive (got " + std::to_string(action.duration) + ")");
            track_seconds += action.duration;
            if (track_seconds > kMaxTrackSeconds)
                r.fail(duration, aat,
                       "the track lasts more than " + seconds_text(kMaxTrackSeconds) + " with this action (" +
                           seconds_text(track_seconds) + "): split the story into several scripts");
            script_samples += action.duration * script.rate_hz;
            if (script_samples > static_cast<double>(kMaxScriptSamples))
                r.fail(duration, aat,
                       "the script asks for more than " + std::to_string(kMaxScriptSamples) + " samples with this action (" +
                           std::to_string(static_cast<long long>(script_samples)) + " at " + hertz(script.rate_hz) +
                           ")");
            if (const auto target = ja.find("target"); target != ja.end())
                action.target = r.vec3(*target, aat, "'target'");
            if (const auto effort = ja.find("effort"); effort != ja.end()) action.effort = r.effort(*effort, aat);
            if (const auto repeat = ja.find("repeat"); repeat != ja.end()) {
                // The reading layer stores every non-negative integer as unsigned.
                if (!repeat->is_number_unsigned() || repeat->get<std::uint64_t>() < 1)
                    r.fail(*repeat, aat, "'repeat' must be a positive integer");
                if (repeat->get<std::uint64_t>() > kMaxRepeat)
                    r.fail(*repeat, aat,
                           "'repeat' must be at most " + std::to_string(kMaxRepeat) + " (got " + repeat->dump() +
                               ")");
                action.repeat = static_cast<std::size_t>(repeat->get<std::uint64_t>());
            }
            track.actions.push_back(std::move(action));
        }
        script.tracks.push_back(std::move(track));
    }
    for (const Face& face : faces) {
        const std::string sat = place(face.track) + ", start";
        const std::string id = face.value->get<std::string>();
        ScriptTrack& track = script.tracks[face.track];
        const auto other = std::find_if(script.tracks.begin(), script.tracks.end(),
                                        [&](const ScriptTrack& t) { return t.id == id; });
        if (other == script.tracks.end()) {
            std::string ids;
            for (const ScriptTrack& t : script.tracks)
                if (t.id != track.id) ids += (ids.empty() ? "'" : ", '") + t.id + "'";
            r.fail(*face.value, sat,
                   "'face' names no track: '" + id + "' (" + (ids.empty() ? "no other track" : "tracks " + ids) + ")");
        }
        if (other->id == track.id) r.fail(*face.value, sat, "a track cannot face itself");
        const glm::dvec3 d = other->start.p - track.start.p;
        if (std::hypot(d.x, d.z) < 1e-9)
            r.fail(*face.value, sat, "track '" + id + "' starts right above or below this one: no direction to face");
        track.start = pose_from_yaw(track.start.p, std::atan2(d.x, d.z));
    }
    return script;
}

namespace {

// "the library has 'Kiss', 'Slap'" (or "no interactions"), and "0 (Slap), 1 (Slapped)": for errors.
// "did you mean 'Kiss'? the library has 'Kiss', 'Slap'": the near misses of `wanted`, then every name.
std::string known_names(const std::string& wanted, const std::vector<std::string>& names, const char* none) {
    if (names.empty()) return none;
    const std::string near = did_you_mean(wanted, names);
    return (near.empty() ? "" : near + " ") + "the library has " + quoted_list(names);
}

std::string interaction_names(const Library& library, const std::string& wanted) {
    std::vector<std::string> names;
    names.reserve(library.interactions.size());
    for (const InteractionSpec& i : library.interactions) names.push_back(i.name);
    return known_names(wanted, names, "the library has no interactions");
}

std::string action_names(const Library& library, const std::string& wanted) {
    std::vector<std::string> names;
    names.reserve(library.actions.size());
    for (const ActionSpec& a : library.actions) names.push_back(a.name);
    return known_names(wanted, names, "the library has no actions");
}

std::string role_names(const InteractionSpec& interaction) {
    std::string names;
    for (std::size_t k = 0; k < interaction.roles.size(); ++k)
        names += (k == 0 ? "" : ", ") + std::to_string(k) + " (" + interaction.roles[k].action + ")";
    return names;
}

} // namespace

Take synthesize_script(const Script& script, const Library& library, const SynthParams& base,
                       std::vector<SynthesizedAction>* placed) {
    SynthParams params = base;
    params.rate_hz = script.rate_hz;
    params.validate();
    Take take;
    take.rate_hz = script.rate_hz;
    take.device = "smd-synth";
    // Compiled patterns by action name, and by (interaction, role) for roles.
    std::map<std::string, Pattern> patterns;
    std::map<std::pair<std::string, std::size_t>, Pattern> role_patterns;
    for (std::size_t ti = 0; ti < script.tracks.size(); ++ti) {
        const ScriptTrack& st = script.tracks[ti];
        // Resolve every action first: what it performs, its compiled pattern and minimal word.
        struct Resolved {
            std::string performs;  // the action's name, or the role's action
            bool cyclic;
            const Pattern* pattern;
            std::vector<Token> word;
        };
        std::vector<Resolved> resolved;
        for (std::size_t ai = 0; ai < st.actions.size(); ++ai) {
            const ScriptAction& sa = st.actions[ai];
            // Located at the script's value when parse_script read it; else "track 1, action 2 ('id')".
            const auto located = [&](const Location& given) {
                Location at = given;
                at.where = place(ti, ai) + " ('" + st.id + "')";
                return at;
            };
            if (sa.interaction.empty()) {
                const std::string& name = sa.action;
                const ActionSpec* spec = library.find_action(name);
                if (spec == nullptr)
                    throw Error(located(sa.at), "unknown action '" + name + "' (" + action_names(library, name) + ")");
                auto it = patterns.find(name);
                if (it == patterns.end()) it = patterns.emplace(name, Pattern::compile(spec->pattern, name)).first;
                resolved.push_back({name, spec->cyclic, &it->second, levenshtein_word(it->second)});
                continue;
            }
            const auto interaction = std::find_if(library.interactions.begin(), library.interactions.end(),
                                                  [&](const InteractionSpec& i) { return i.name == sa.interaction; });
            if (interaction == library.interactions.end())
                throw Error(located(sa.at),
                            "unknown interaction '" + sa.interaction + "' (" +
                                interaction_names(library, sa.interaction) + ")");
            if (sa.role >= interaction->roles.size())
                throw Error(located(sa.role_at), "interaction '" + sa.interaction + "' has no role " +
                                                     std::to_string(sa.role) + " (its roles: " +
                                                     role_names(*interaction) + ")");
            const RoleSpec& role = interaction->roles[sa.role];
            const std::string name = sa.interaction + "/role " + std::to_string(sa.role);
            const auto key = std::make_pair(sa.interaction, sa.role);
            auto it = role_patterns.find(key);
            if (it == role_patterns.end()) it = role_patterns.emplace(key, Pattern::compile(role.pattern, name)).first;
            resolved.push_back({role.action, false, &it->second, levenshtein_word(it->second)});
        }
        TrackState state = start_track(params, params.seed + ti, st.start);
        state.t0 = st.start_time;
        for (std::size_t ai = 0; ai < st.actions.size(); ++ai) {
            const ScriptAction& sa = st.actions[ai];
            const Resolved& r = resolved[ai];
            const std::string where =
                place(ti, ai) + " ('" + st.id + "'), " +
                (sa.interaction.empty() ? "action '" + sa.action + "'"
                                        : "interaction '" + sa.interaction + "' role " + std::to_string(sa.role));
            ActionRequest request;
            request.duration = sa.duration;
            request.target = sa.target;
            request.repeat = sa.repeat;
            request.cyclic = r.cyclic;
            request.effort = sa.effort;
            PlanContext context;
            context.share_left = ai > 0 && resolved[ai - 1].word.back() == r.word.front();
            context.share_right = ai + 1 < resolved.size() && resolved[ai + 1].word.front() == r.word.back();
            ActionPlan plan;
            try {
                plan = make_plan(r.word, &r.pattern->dfa(), request, params, context);
            } catch (const Error& e) {
                throw Error(Location{{}, {}, {}, where}, e.message());
            }
            const std::size_t first = state.track.samples.size();
            try {
                append(state, generate(plan, params, state, first, request.effort), request.target, params, where);
            } catch (const Error& e) {
                throw Error(Location{{}, {}, {}, where}, e.message());
            }
            if (placed != nullptr)
                placed->push_back({ti, r.performs, first, state.track.samples.size() - 1, plan.emissions, sa.effort,
                                   sa.interaction, sa.role});
        }
        state.track.id = st.id;
        state.track.character = st.character;
        take.tracks.push_back(std::move(state.track));
    }
    return take;
}

ActionList truth_actions(const Take& take, const std::vector<SynthesizedAction>& placed, const Library& library) {
    ActionList list;
    for (const Track& track : take.tracks) list.tracks.push_back({track.id, {}, {}});
    struct RoleSegment {
        std::size_t track;
        double t0, t1;
        bool used;
    };
    std::map<std::string, std::vector<std::vector<RoleSegment>>> roles;  // interaction → role → segments
    for (const SynthesizedAction& a : placed) {
        if (a.track >= take.tracks.size() || a.last >= take.tracks[a.track].size() || a.first > a.last)
            throw Error("truth_actions: a placed action lies outside its take");
        const std::vector<Sample>& samples = take.tracks[a.track].samples;
        ActionSegment segment;
        segment.action = a.action;
        segment.first = a.first;
        segment.last = a.last;
        segment.t0 = samples[a.first].t;
        segment.t1 = samples[a.last].t;
        if (!a.effort.neutral()) segment.effort = a.effort;
        list.tracks[a.track].actions.push_back(segment);
        if (a.interaction.empty()) continue;
        auto& by_role = roles[a.interaction];
        if (by_role.size() <= a.role) by_role.resize(a.role + 1);
        by_role[a.role].push_back({a.track, segment.t0, segment.t1, false});
    }
    for (const InteractionSpec& interaction : library.interactions) {
        const auto found = roles.find(interaction.name);
        if (found == roles.end()) continue;
        auto& by_role = found->second;
        if (by_role.size() < interaction.roles.size()) continue;  // a role nobody performs
        for (auto& segments : by_role)
            std::stable_sort(segments.begin(), segments.end(),
                             [](const RoleSegment& x, const RoleSegment& y) { return x.t0 < y.t0; });
        for (RoleSegment& lead : by_role[0]) {
            InteractionOccurrence occurrence{interaction.name, {take.tracks[lead.track].id}, lead.t0, lead.t1};
            double common0 = lead.t0, common1 = lead.t1; // where all chosen roles are performed together
            std::vector<RoleSegment*> chosen{&lead};
            for (std::size_t k = 1; k < interaction.roles.size(); ++k) {
                RoleSegment* pick = nullptr;
                for (RoleSegment& s : by_role[k]) {
                    const bool taken = std::any_of(chosen.begin(), chosen.end(),
                                                   [&](const RoleSegment* c) { return c->track == s.track; });
                    if (s.used || taken || s.t0 > common1 || s.t1 < common0) continue;
                    pick = &s;
                    break;
                }
                if (pick == nullptr) break;
                chosen.push_back(pick);
                occurrence.tracks.push_back(take.tracks[pick->track].id);
                common0 = std::max(common0, pick->t0);
                common1 = std::min(common1, pick->t1);
                occurrence.t0 = std::min(occurrence.t0, pick->t0); // the span, as the Contexter writes it
                occurrence.t1 = std::max(occurrence.t1, pick->t1);
            }
            if (chosen.size() < interaction.roles.size()) continue;
            for (RoleSegment* c : chosen) c->used = true;
            list.interactions.push_back(std::move(occurrence));
        }
    }
    std::stable_sort(list.interactions.begin(), list.interactions.end(),
                     [](const InteractionOccurrence& x, const InteractionOccurrence& y) { return x.t0 < y.t0; });
    return list;
}

} // namespace smd::recognition
