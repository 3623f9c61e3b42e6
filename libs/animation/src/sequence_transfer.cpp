#include <smd/animation/sequence_transfer.hpp>

#include "operators_internal.hpp"

#include <smd/animation/attachments.hpp>
#include <smd/animation/pose.hpp>
#include <smd/error.hpp>
#include <smd/validate.hpp>

#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <string>

namespace smd::animation {

namespace {

glm::dquat yaw_rotation(double yaw) { return glm::angleAxis(yaw, glm::dvec3(0.0, 1.0, 0.0)); }

// The chain from the skeleton's root to `joint`, root first.
std::vector<std::size_t> chain_to(const Skeleton& skeleton, std::size_t joint) {
    std::vector<std::size_t> chain;
    for (int j = static_cast<int>(joint); j >= 0; j = skeleton.joints[static_cast<std::size_t>(j)].parent)
        chain.push_back(static_cast<std::size_t>(j));
    std::reverse(chain.begin(), chain.end());
    return chain;
}

// World matrix of the chain's last joint for a local pose (placement applied).
glm::dmat4 chain_world(const std::vector<std::size_t>& chain, std::span<const Transform> local,
                       const glm::dmat4& placement) {
    glm::dmat4 m = placement;
    for (const std::size_t j : chain)
        m = m * to_matrix(local[j]);
    return m;
}

// Linear interpolation of per-sample values at take time t.
template <class T>
T at_time(const Track& track, const std::vector<T>& values, double t) {
    const auto& s = track.samples;
    if (t <= s.front().t) return values.front();
    if (t >= s.back().t) return values.back();
    const auto it = std::upper_bound(s.begin(), s.end(), t, [](double x, const Sample& a) { return x < a.t; });
    const std::size_t i = static_cast<std::size_t>(it - s.begin());
    const double span = s[i].t - s[i - 1].t;
    const double u = span > 0.0 ? (t - s[i - 1].t) / span : 0.0;
    return values[i - 1] + (values[i] - values[i - 1]) * u;
}

// The take time at which the cumulative arc length over samples [first, last] reaches `length`.
double time_at_length(const Track& track, const std::vector<double>& cumulative, std::size_t first, double length) {
    const auto begin = cumulative.begin();
    const auto it = std::lower_bound(begin, cumulative.end(), length);
    if (it == cumulative.end()) return track.samples[first + cumulative.size() - 1].t;
    const std::size_t i = static_cast<std::size_t>(it - begin);
    if (i == 0) return track.samples[first].t;
    const double a = cumulative[i - 1], b = cumulative[i];
    const double u = b > a ? (length - a) / (b - a) : 0.0;
    const double ta = track.samples[first + i - 1].t, tb = track.samples[first + i].t;
    return ta + (tb - ta) * u;
}

// The character's root in the world (character frame, placement applied) for a clip's pose.
class RootProbe {
public:
    explicit RootProbe(const SequenceCharacter& character)
        : m_chain(chain_to(character.skeleton, character.partition.pelvis)),
          m_placement(to_matrix(character.placement)), m_pose(character.skeleton.size()) {}
    glm::dvec3 at(const Clip& clip, double t) {
        sample(clip, t, m_pose);
        return glm::dvec3(chain_world(m_chain, m_pose, m_placement)[3]);
    }
    const std::vector<std::size_t>& chain() const { return m_chain; }
    const glm::dmat4& placement() const { return m_placement; }

private:
    std::vector<std::size_t> m_chain;
    glm::dmat4 m_placement;
    std::vector<Transform> m_pose;
};

std::string segment_where(const std::string& where, std::size_t k) {
    return where + ", segment " + std::to_string(k + 1);
} // counted from 1, as validate_segments does

// 1. Each segment's clip, checked against the track and the character.
void resolve_clips(SequencePlan& plan, const Track& track, std::span<const ActionSegment> given,
                   const std::map<std::string, ActionClip>& clips, const SequenceCharacter& character,
                   const std::string& where) {
    const std::size_t joints = character.skeleton.size();
    validate_segments(given, track, Location{{}, {}, {}, where});
    plan.actions.assign(given.begin(), given.end());
    plan.clips.reserve(plan.actions.size());
    for (std::size_t k = 0; k < plan.actions.size(); ++k) {
        const ActionSegment& a = plan.actions[k];
        const auto it = clips.find(a.action);
        if (it == clips.end())
            throw Error(segment_where(where, k) + " (samples " + std::to_string(a.first) + "–" +
                        std::to_string(a.last) + "): no clip for action '" + a.action + "'");
        const ActionClip& c = it->second;
        if (c.clip.joint_count() != joints)
            throw Error("clip '" + c.clip_name + "' of action '" + c.action + "' has " +
                        std::to_string(c.clip.joint_count()) + " joints, the character " + std::to_string(joints));
        if (c.clip.frame_count() < 2)
            throw Error("clip '" + c.clip_name + "' of action '" + c.action + "' has fewer than 2 frames");
        plan.clips.push_back(&c);
    }
}

// 2. Enforced positioning (§5.2's variant): an in-place action the doodle moved through ends with a
// walk to where it went. Returns which segments are such added walks.
std::vector<bool> enforce_positioning(SequencePlan& plan, const Track& track,
                                      const std::map<std::string, ActionClip>& clips, const SequenceParams& params) {
    std::vector<bool> added_travel(plan.actions.size(), false);
    if (!params.enforce_positioning) return added_travel;
    const auto it = clips.find(params.enforce_travel);
    if (it == clips.end() || !it->second.cyclic || it->second.in_place || !(it->second.stride_m > 0.0))
        throw Error("enforced positioning needs a travelling cyclic action '" + params.enforce_travel +
                    "' with a clip");
    const ActionClip& walk = it->second;
    const double pace = walk.stride_m / walk.clip.duration(); // m/s at the clip's own speed
    std::vector<ActionSegment> split;
    std::vector<const ActionClip*> split_clips;
    for (std::size_t k = 0; k < plan.actions.size(); ++k) {
        const ActionSegment& a = plan.actions[k];
        split.push_back(a);
        split_clips.push_back(plan.clips[k]);
        added_travel.resize(split.size(), false);
        if (!plan.clips[k]->in_place || a.last < a.first + 4) continue;
        const glm::dvec3 d = track.samples[a.last].p - track.samples[a.first].p;
        const double distance = std::hypot(d.x, d.z);
        if (distance < params.enforce_min_distance) continue;
        const double t_first = track.samples[a.first].t, t_last = track.samples[a.last].t;
        const double needed = std::min(distance / pace, 0.5 * (t_last - t_first));
        const auto m_it = std::lower_bound(track.samples.begin() + static_cast<std::ptrdiff_t>(a.first),
                                           track.samples.begin() + static_cast<std::ptrdiff_t>(a.last) + 1,
                                           t_last - needed, [](const Sample& s, double t) { return s.t < t; });
        const auto m = static_cast<std::size_t>(m_it - track.samples.begin());
        if (m <= a.first + 1 || m >= a.last) continue;
        split.back().last = m - 1;
        split.back().t1 = track.samples[m - 1].t;
        ActionSegment travel = a;
        travel.action = walk.action;
        travel.first = m;
        travel.t0 = track.samples[m].t;
        travel.effort.reset();
        split.push_back(travel);
        split_clips.push_back(&walk);
        added_travel.push_back(true);
    }
    plan.actions = std::move(split);
    plan.clips = std::move(split_clips);
    return added_travel;
}

// 3. The path segments, and the trajectory's first pass (jump timing not known yet): the paths
// cyclic segments are cut along.
void plan_path(SequencePlan& plan, const std::vector<bool>& added_travel, const Track& track, const Ground& ground,
               const SequenceParams& params) {
    plan.path.resize(plan.actions.size());
    for (std::size_t k = 0; k < plan.actions.size(); ++k) {
        PathSegment& path = plan.path[k];
        const ActionClip& c = *plan.clips[k];
        path.first = plan.actions[k].first;
        path.last = plan.actions[k].last;
        path.in_place = c.in_place;
        path.jumping = c.jumping && !c.in_place;
        path.travel = c.travel;
        // Followed by an added walk: the doodle is not shifted back, the walk goes where it went.
        path.keep_offset = !(k + 1 < plan.actions.size() && added_travel[k + 1]);
        path.straight = added_travel[k];
    }
    plan.trajectory = transfer_trajectory(track, plan.path, ground, params.trajectory);
}

// Stylized clips, one per action and effort, owned by the plan.
class StylizedClips {
public:
    StylizedClips(SequencePlan& plan, const SequenceCharacter& character, const SequenceParams& params)
        : m_plan(plan), m_character(character), m_params(params) {}
    std::pair<const Clip*, Stages> of(const ActionClip& c, const std::optional<Effort>& effort) {
        const std::optional<double> time = effort ? effort->time : std::nullopt;
        const std::optional<double> weight = effort ? effort->weight : std::nullopt;
        const bool neutral = (!time || *time == 0.0) && (!weight || *weight == 0.0);
        if (!m_params.stylize || neutral) return {&c.clip, c.stages};
        const std::string key =
            c.action + '\n' + std::to_string(time.value_or(0.0)) + '\n' + std::to_string(weight.value_or(0.0));
        if (const auto it = m_known.find(key); it != m_known.end()) return it->second;
        StylizeParams sp = m_params.stylize_params;
        sp.rate_hz = m_params.fps;
        if (c.full_weight_scale) sp.weight_scale = ScaleMode::full;
        StylizedClip s = stylize(c.clip, m_character.skeleton, m_character.partition, c.stages, time, weight, sp);
        m_plan.owned.push_back(std::make_unique<Clip>(std::move(s.clip)));
        return m_known[key] = {m_plan.owned.back().get(), s.stages};
    }

private:
    SequencePlan& m_plan;
    const SequenceCharacter& m_character;
    const SequenceParams& m_params;
    std::map<std::string, std::pair<const Clip*, Stages>> m_known;
};

// Cycle boundaries (take seconds) of segment k over [o0, o1], and the last cycle's fraction: a
// travelling cycle covers a stride of path, an in-place one the clip's duration.
std::vector<double> cycle_bounds(const SequencePlan& plan, const Track& track, std::size_t k, const Clip& clip,
                                 double o0, double o1, const SequenceParams& params, double& fraction) {
    const ActionSegment& a = plan.actions[k];
    const ActionClip& c = *plan.clips[k];
    std::vector<double> bounds{o0};
    fraction = 1.0;
    if (c.cyclic) {
        const bool travelling = !c.in_place && c.stride_m > 0.0;
        const double unit = travelling ? c.stride_m : clip.duration();
        double total = 0.0;
        std::vector<double> cumulative;
        if (travelling) {
            cumulative.assign(1, 0.0);
            for (std::size_t i = a.first + 1; i <= a.last; ++i) {
                const glm::dvec3 d = plan.trajectory.points[i] - plan.trajectory.points[i - 1];
                cumulative.push_back(cumulative.back() + std::hypot(d.x, d.z));
            }
            total = cumulative.back();
        } else {
            total = o1 - o0;
        }
        const double cycles = unit > 0.0 ? total / unit : 1.0;
        auto full = static_cast<std::size_t>(std::floor(cycles));
        fraction = cycles - double(full);
        if (full > 0 && fraction < params.min_cycle_fraction) fraction = 1.0; // merged into the last cycle
        for (std::size_t i = 1; i < full + (fraction < 1.0 ? 1 : 0); ++i) {
            const double t =
                travelling ? time_at_length(track, cumulative, a.first, double(i) * unit) : o0 + double(i) * unit;
            bounds.push_back(std::clamp(t, bounds.back(), o1));
        }
    }
    bounds.push_back(o1);
    return bounds;
}

// 4. Pieces: segment k plays over [t(first_k), t(first_{k+1})), stylized by its effort, cut into
// cycles; the last partial cycle motion-scaled by its fraction.
void plan_pieces(SequencePlan& plan, const Track& track, const SequenceCharacter& character,
                 const SequenceParams& params, RootProbe& root, const std::string& where) {
    StylizedClips stylized(plan, character, params);
    for (std::size_t k = 0; k < plan.actions.size(); ++k) {
        const ActionSegment& a = plan.actions[k];
        const ActionClip& c = *plan.clips[k];
        const double o0 = k == 0 ? plan.start_time : track.samples[a.first].t;
        const double o1 = k + 1 < plan.actions.size() ? track.samples[plan.actions[k + 1].first].t : plan.end_time;
        SegmentRecord seg;
        seg.action = a.action;
        seg.clip = c.clip_name;
        seg.t0 = o0 - plan.start_time;
        seg.t1 = o1 - plan.start_time;
        seg.effort = a.effort;
        const auto [clip, stages] = stylized.of(c, a.effort);
        SequencePiece base;
        base.action = &c;
        base.clip = clip;
        base.stages = stages;
        base.s0 = 0.0;
        base.s1 = clip->duration();
        base.segment = k;
        if (!(o1 > o0)) {
            plan.warnings.push_back(segment_where(where, k) + " ('" + a.action + "') lasts no time and is skipped");
            seg.cycles = 0;
            plan.segments.push_back(seg);
            continue;
        }
        double fraction = 1.0;
        const std::vector<double> bounds = cycle_bounds(plan, track, k, *clip, o0, o1, params, fraction);
        const Clip* last_clip = clip;
        if (fraction < 1.0) {
            auto scaled = std::make_unique<Clip>(*clip);
            motion_scale(*scaled, character.partition, 0, scaled->frame_count() - 1, fraction, ScaleMode::full);
            last_clip = scaled.get();
            plan.owned.push_back(std::move(scaled));
        }
        seg.cycles = bounds.size() - 1;
        seg.last_cycle_fraction = fraction;
        plan.segments.push_back(seg);
        for (std::size_t i = 0; i + 1 < bounds.size(); ++i) {
            SequencePiece p = base;
            p.o0 = bounds[i];
            p.o1 = bounds[i + 1];
            if (i + 2 == bounds.size()) {
                p.clip = last_clip;
                p.travel_scale = fraction;
            }
            if (!(p.o1 > p.o0)) continue;
            p.root0 = root.at(*p.clip, 0.0);
            p.root1 = root.at(*p.clip, p.clip->duration());
            plan.pieces.push_back(p);
        }
    }
    if (plan.pieces.empty()) throw Error(where + ": no segment lasts any time");
}

// 5. Transitions between pieces of different segments (§5.3.1). The same clips meet again and again
// in a long take (Idle between everything): their features and transitions are computed once. A
// clip's features (about as large as the clip) are dropped after the last boundary that needs them,
// so that the per-segment clips (a stylized or shortened cycle) do not all keep theirs: they were a
// third of a long transfer's memory.
void choose_transitions(SequencePlan& plan, const SequenceCharacter& character, const SequenceParams& params) {
    std::vector<SequencePiece>& pieces = plan.pieces;
    const double rate = params.fps;
    std::map<const Clip*, FrameFeatures> features;
    std::map<const Clip*, std::size_t> last_boundary; // the last i whose boundary (i, i + 1) uses the clip
    for (std::size_t i = 0; i + 1 < pieces.size(); ++i) {
        if (pieces[i].segment == pieces[i + 1].segment) continue;
        last_boundary[pieces[i].clip] = i;
        last_boundary[pieces[i + 1].clip] = i;
    }
    std::map<std::pair<const Clip*, const Clip*>, Transition> known;
    auto features_of = [&](const Clip* clip) -> const FrameFeatures& {
        auto it = features.find(clip);
        if (it == features.end())
            it = features
                     .emplace(clip, frame_features(*clip, character.skeleton, character.partition.pelvis,
                                                   params.transitions.weights))
                     .first;
        return it->second;
    };
    for (std::size_t i = 0; i + 1 < pieces.size(); ++i) {
        SequencePiece& a = pieces[i];
        SequencePiece& b = pieces[i + 1];
        if (a.segment == b.segment) continue;
        auto found = known.find({a.clip, b.clip});
        if (found == known.end())
            found = known
                        .emplace(std::pair{a.clip, b.clip}, find_transition(*a.clip, a.stages, features_of(a.clip),
                                                                            *b.clip, b.stages, features_of(b.clip)))
                        .first;
        for (const Clip* used : {a.clip, b.clip})
            if (last_boundary[used] == i) features.erase(used);
        const Transition& t = found->second;
        const double s1 = double(t.source_frame) / a.clip->rate_hz, s0 = double(t.target_frame) / b.clip->rate_hz;
        if (s1 > a.s0 + 1.0 / rate) a.s1 = std::min(s1, a.clip->duration());
        if (s0 + 1.0 / rate < b.s1) b.s0 = std::max(0.0, s0);
        plan.transitions.push_back({a.segment, t});
    }
}

// 6. Jumps: the trajectory's second pass, the root travelling during each jump's execution as the
// pieces now play it, and each jump's lift scaled to the apex wanted.
void place_jumps(SequencePlan& plan, const Track& track, const Ground& ground, const SequenceParams& params,
                 RootProbe& root) {
    bool any_jump = false;
    for (const SequencePiece& p : plan.pieces) {
        PathSegment& s = plan.path[p.segment];
        if (!s.jumping) continue;
        any_jump = true;
        auto output_of = [&](double source) {
            return p.o0 + (std::clamp(source, p.s0, p.s1) - p.s0) * (p.o1 - p.o0) / (p.s1 - p.s0);
        };
        s.travel_t0 = output_of(p.stages.start(ActionStage::execution));
        s.travel_t1 = output_of(p.stages.end(ActionStage::execution));
    }
    if (any_jump) plan.trajectory = transfer_trajectory(track, plan.path, ground, params.trajectory);
    for (SequencePiece& p : plan.pieces) {
        if (!plan.path[p.segment].jumping) continue;
        const Clip& clip = *p.clip;
        const auto f0 = static_cast<std::size_t>(std::floor(p.stages.start(ActionStage::execution) * clip.rate_hz));
        const auto f1 =
            std::min(clip.frame_count() - 1,
                     static_cast<std::size_t>(std::ceil(p.stages.end(ActionStage::execution) * clip.rate_hz)));
        for (std::size_t f = f0; f <= f1; ++f)
            p.clip_apex = std::max(p.clip_apex, root.at(clip, double(f) / clip.rate_hz).y - p.root0.y);
        const double apex = plan.trajectory.apex[p.segment];
        const bool doodle = params.trajectory.apex == JumpApex::doodle;
        if (p.clip_apex > 0.02) p.lift_scale = std::clamp(apex / p.clip_apex, doodle ? 0.5 : 1.0, 3.0);
    }
}

// 7. Facing per output frame: the trajectory's heading, smoothed over the transition window.
std::vector<double> facing(const SequencePlan& plan, const Track& track, const std::vector<double>& times,
                           double rate_hz, const SequenceParams& params) {
    const std::size_t frames = times.size();
    std::vector<double> yaw(frames);
    for (std::size_t f = 0; f < frames; ++f)
        yaw[f] = at_time(track, plan.trajectory.yaw, times[f]);
    const auto half = static_cast<std::ptrdiff_t>(std::round(params.transition_window / 2.0 * rate_hz));
    std::vector<double> smooth(frames);
    for (std::size_t f = 0; f < frames; ++f) {
        double sum = 0.0;
        std::ptrdiff_t count = 0;
        for (std::ptrdiff_t d = -half; d <= half; ++d) {
            const std::ptrdiff_t g = static_cast<std::ptrdiff_t>(f) + d;
            sum += yaw[static_cast<std::size_t>(
                std::clamp<std::ptrdiff_t>(g, 0, static_cast<std::ptrdiff_t>(frames) - 1))];
            ++count;
        }
        smooth[f] = sum / double(count);
    }
    // Steps (frame-to-frame changes over twice max_turn_rate, a run of them taken as one, as where a
    // take sample's step falls between frames) that the box filter above turns faster than
    // max_turn_rate are turned over a longer ramp ending where the box's ends: the box's ramp (width
    // 2·half+1 frames) is swapped for the longer one, the rest of the facing unchanged (the filter
    // is linear). The ramp starts earlier: the character turns on the spot, then goes.
    if (params.max_turn_rate > 0.0 && frames > 1) {
        const double box = double(2 * half + 1);
        const double fast = 2.0 * params.max_turn_rate / rate_hz;
        const auto frame_count = static_cast<std::ptrdiff_t>(frames);
        for (std::size_t f = 1; f < frames;) {
            std::size_t g = f;
            double step = 0.0;
            while (g < frames && std::abs(yaw[g] - yaw[g - 1]) > fast &&
                   (step == 0.0 || (yaw[g] - yaw[g - 1] > 0.0) == (step > 0.0))) {
                step += yaw[g] - yaw[g - 1];
                ++g;
            }
            if (g == f) {
                ++f;
                continue;
            }
            const std::size_t run0 = f, run1 = g; // the deltas yaw[j] − yaw[j−1], j in [run0, run1)
            f = g;
            const double wide = std::ceil(std::abs(step) / params.max_turn_rate * rate_hz);
            if (wide <= box) continue;
            // The box's ramp of the delta at frame j reaches it at j + half; the wide ramp of the whole
            // step ends with the last one's.
            const double end = double(run1 - 1) + double(half);
            const auto first = static_cast<std::ptrdiff_t>(std::floor(end - wide)) - 1;
            const auto last = static_cast<std::ptrdiff_t>(std::ceil(end)) + 1;
            for (std::ptrdiff_t k = std::max<std::ptrdiff_t>(first, 0); k <= std::min(last, frame_count - 1); ++k) {
                double boxed = 0.0;
                for (std::size_t j = run0; j < run1; ++j)
                    boxed += (yaw[j] - yaw[j - 1]) *
                             std::clamp((double(k) - double(j) + double(half) + 1.0) / box, 0.0, 1.0);
                smooth[static_cast<std::size_t>(k)] +=
                    step * std::clamp((double(k) - (end - wide)) / wide, 0.0, 1.0) - boxed;
            }
        }
    }
    return smooth;
}

// The pieces contributing at take time t around piece `current`, and the second one's weight (a
// blend over 2h centred on a boundary between segments).
struct Blend {
    const SequencePiece* a = nullptr;
    const SequencePiece* b = nullptr;
    double w = 0.0;
};

Blend blend_at(const std::vector<SequencePiece>& pieces, std::size_t current, double t, const SequenceParams& params) {
    Blend out{&pieces[current], nullptr, 0.0};
    auto half_window = [&](const SequencePiece& x, const SequencePiece& y) {
        return std::min({params.transition_window / 2.0, (x.o1 - x.o0) / 3.0, (y.o1 - y.o0) / 3.0});
    };
    if (current + 1 < pieces.size() && pieces[current + 1].segment != out.a->segment) {
        const SequencePiece& next = pieces[current + 1];
        const double h = half_window(*out.a, next);
        if (h > 0.0 && t > out.a->o1 - h) {
            out.b = &next;
            out.w = detail::smoothstep((t - (out.a->o1 - h)) / (2.0 * h));
        }
    }
    if (!out.b && current > 0 && pieces[current - 1].segment != out.a->segment) {
        const SequencePiece& previous = pieces[current - 1];
        const double h = half_window(previous, *out.a);
        if (h > 0.0 && t < out.a->o0 + h) {
            out.b = out.a;
            out.a = &previous;
            out.w = detail::smoothstep((t - (out.b->o0 - h)) / (2.0 * h));
        }
    }
    return out;
}

// A piece's pose at take time t and its root offset (character frame, relative to the ground): the
// clip's sway about its own travel, its height, a jump's scaled lift.
glm::dvec3 evaluate_piece(const SequencePlan& plan, const Track& track, const SequencePiece& p, double t,
                          const RootProbe& root, std::vector<Transform>& local) {
    const double u = p.source_time(t);
    sample(*p.clip, u, local);
    const glm::dvec3 r = glm::dvec3(chain_world(root.chain(), local, root.placement())[3]);
    const ActionClip& c = *p.action;
    const bool jumping = plan.path[p.segment].jumping;
    glm::dvec3 horizontal = r - p.root0;
    if (jumping) {
        horizontal = glm::dvec3(0.0);
    } else if (!c.in_place) {
        const double progress = p.clip->duration() > 0.0 ? u / p.clip->duration() : 0.0;
        if (c.cyclic && c.stride_m > 0.0)
            horizontal -= c.travel * (c.stride_m * progress * p.travel_scale);
        else
            horizontal -= (p.root1 - p.root0) * progress;
    }
    double height = r.y;
    if (jumping) {
        const double lifted = std::max(0.0, r.y - p.root0.y);
        height += (p.lift_scale - 1.0) * lifted;
        if (p.clip_apex <= 0.02) height += at_time(track, plan.trajectory.lift, t);
    }
    return {horizontal.x, height, horizontal.z};
}

} // namespace

double SequencePiece::source_time(double t) const {
    const double u = o1 > o0 ? s0 + (t - o0) * (s1 - s0) / (o1 - o0) : s0;
    return std::clamp(u, 0.0, clip->duration());
}

SequencePlan plan_sequence(const Track& track, std::span<const ActionSegment> actions,
                           const std::map<std::string, ActionClip>& clips, const SequenceCharacter& character,
                           const Ground& ground, const SequenceParams& params) {
    const std::string where = "track '" + track.id + "'";
    if (track.size() < 2) throw Error(where + ": needs at least 2 samples to be transferred");
    if (actions.empty()) throw Error(where + ": has no action segment to transfer");
    if (!(params.fps > 0.0) || !std::isfinite(params.fps)) throw Error("output rate must be positive");
    if (character.partition.pelvis >= character.skeleton.size())
        throw Error(where + ": the character's pelvis is not one of its joints");
    SequencePlan plan;
    plan.start_time = track.samples.front().t;
    plan.end_time = track.samples.back().t;
    resolve_clips(plan, track, actions, clips, character, where);
    const std::vector<bool> added_travel = enforce_positioning(plan, track, clips, params);
    plan_path(plan, added_travel, track, ground, params);
    RootProbe root(character);
    plan_pieces(plan, track, character, params, root, where);
    choose_transitions(plan, character, params);
    place_jumps(plan, track, ground, params, root);
    return plan;
}

Sequence render_sequence(SequencePlan plan, const Track& track, const SequenceCharacter& character,
                         const SequenceParams& params) {
    const std::size_t joints = character.skeleton.size();
    const std::size_t root_joint = character.partition.pelvis;
    const RootProbe root(character);
    const std::vector<std::size_t>& root_chain = root.chain();
    Sequence out;
    // The span rendered: the scene's when given (one clock for every track), else the track's own.
    const bool in_scene = std::isfinite(params.scene_start) || std::isfinite(params.scene_end);
    out.start_time = std::isfinite(params.scene_start) ? params.scene_start : plan.start_time;
    const double end_time = std::isfinite(params.scene_end) ? params.scene_end : plan.end_time;
    if (in_scene && !(out.start_time <= plan.start_time + 1e-9 && end_time >= plan.end_time - 1e-9))
        throw Error("track '" + track.id + "': the scene's span [" + std::to_string(out.start_time) + ", " +
                    std::to_string(end_time) + "] s does not contain the track's [" +
                    std::to_string(plan.start_time) + ", " + std::to_string(plan.end_time) + "] s");
    const double duration = end_time - out.start_time;
    out.clip = uniform_clip("sequence", joints, duration, params.fps);
    Clip& result = out.clip;
    const std::size_t frames = result.frame_count();
    // Take times of the frames, held at the track's ends outside its samples (first and last pose).
    std::vector<double> times(frames);
    for (std::size_t f = 0; f < frames; ++f)
        times[f] = std::clamp(out.start_time + (frames < 2 ? 0.0 : duration * double(f) / double(frames - 1)),
                              plan.start_time, plan.end_time);
    const double shift = plan.start_time - out.start_time; // the plan's output seconds → the clip's
    if (shift != 0.0)
        for (SegmentRecord& s : plan.segments) {
            s.t0 += shift;
            s.t1 += shift;
        }
    const std::vector<double> yaw = facing(plan, track, times, result.rate_hz, params);

    std::vector<Transform> pose(joints), pose_b(joints);
    out.root_path.resize(frames);
    std::size_t current = 0;
    for (std::size_t f = 0; f < frames; ++f) {
        const double t = times[f];
        while (current + 1 < plan.pieces.size() && t >= plan.pieces[current].o1)
            ++current;
        const Blend blend = blend_at(plan.pieces, current, t, params);
        const glm::dvec3 offset_a = evaluate_piece(plan, track, *blend.a, t, root, pose);
        glm::dvec3 offset = offset_a;
        if (blend.b && blend.w > 0.0) {
            const glm::dvec3 offset_b = evaluate_piece(plan, track, *blend.b, t, root, pose_b);
            for (std::size_t j = 0; j < joints; ++j)
                pose[j] = interpolate(pose[j], pose_b[j], blend.w);
            offset = offset_a + (offset_b - offset_a) * blend.w;
        }
        // Root motion replaced: the ground point, the facing, the clip's own offset turned with it.
        const glm::dvec3 ground_point = at_time(track, plan.trajectory.points, t);
        out.root_path[f] = ground_point + glm::dvec3(0.0, at_time(track, plan.trajectory.lift, t), 0.0);
        const glm::dquat facing_rotation = yaw_rotation(yaw[f]);
        const glm::dvec3 horizontal = facing_rotation * glm::dvec3(offset.x, 0.0, offset.z);
        // The root's world rotation in the clip (character frame), turned by the facing.
        const glm::dmat4 clip_root = chain_world(root_chain, pose, root.placement());
        const glm::dquat clip_rotation = glm::quat_cast(glm::dmat3(clip_root));
        const glm::dmat4 desired =
            glm::translate(glm::dmat4(1.0), glm::dvec3(ground_point.x + horizontal.x, ground_point.y + offset.y,
                                                       ground_point.z + horizontal.z)) *
            glm::mat4_cast(facing_rotation * glm::normalize(clip_rotation));
        // The whole skeleton moves rigidly so that the pelvis lands there: the move (a turn about +Y
        // and a translation) goes on the topmost joint above the pelvis, so that helpers hanging
        // from it beside the body (root-level IK feet, pole targets) move with the body. For a
        // skeleton whose root is the pelvis that is the pelvis's own local transform.
        const double clip_scale = glm::length(glm::dvec3(clip_root[0])); // the placement's, and the chain's
        const glm::dmat4 move = desired * glm::scale(glm::dmat4(1.0), glm::dvec3(clip_scale)) * glm::inverse(clip_root);
        const std::size_t top = root_chain.front();
        if (top == root_joint) {
            Transform local = from_matrix(glm::inverse(root.placement()) * desired);
            local.scale = pose[root_joint].scale;
            pose[root_joint] = local;
        } else {
            Transform local =
                from_matrix(glm::inverse(root.placement()) * move * root.placement() * to_matrix(pose[top]));
            local.scale = pose[top].scale;
            pose[top] = local;
        }
        keep_attached(character.skeleton, character.partition.attachments, pose);
        std::span<Transform> frame = result.frame(f);
        std::copy(pose.begin(), pose.end(), frame.begin());
    }
    out.segments = std::move(plan.segments);
    out.transitions = std::move(plan.transitions);
    out.trajectory = std::move(plan.trajectory);
    out.warnings = std::move(plan.warnings);
    return out;
}

Sequence transfer_sequence(const Track& track, std::span<const ActionSegment> actions,
                           const std::map<std::string, ActionClip>& clips, const SequenceCharacter& character,
                           const Ground& ground, const SequenceParams& params) {
    return render_sequence(plan_sequence(track, actions, clips, character, ground, params), track, character, params);
}

} // namespace smd::animation
