#include <smd/animation/sequence_transfer.hpp>

#include <smd/animation/pose.hpp>
#include <smd/error.hpp>

#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>

#include <algorithm>
#include <cmath>
#include <deque>
#include <numbers>
#include <string>

namespace smd::animation {

namespace {

// One stretch of the output played by one clip: source seconds [s0, s1] shown over output [o0, o1].
struct Piece {
    const ActionClip* action = nullptr;
    const Clip* clip = nullptr;
    Stages stages{};
    double s0 = 0.0, s1 = 0.0;
    double o0 = 0.0, o1 = 0.0;
    std::size_t segment = 0;
    glm::dvec3 root0{0.0}; // the clip's root world position at its first frame (character frame)
    glm::dvec3 root1{0.0}; // ... and at its last
    double travel_scale = 1.0; // the clip's stride as played (a motion-scaled last cycle travels less)
    double clip_apex = 0.0; // jumps: the clip's highest root lift over its first frame
    double lift_scale = 1.0;

    double source_time(double t) const {
        const double u = o1 > o0 ? s0 + (t - o0) * (s1 - s0) / (o1 - o0) : s0;
        return std::clamp(u, 0.0, clip->duration());
    }
};

double smoothstep(double x) {
    x = std::clamp(x, 0.0, 1.0);
    return x * x * (3.0 - 2.0 * x);
}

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

} // namespace

Sequence transfer_sequence(const Track& track, std::span<const ActionSegment> given,
                           const std::map<std::string, ActionClip>& clips, const SequenceCharacter& character,
                           const Ground& ground, const SequenceParams& params) {
    std::vector<ActionSegment> actions(given.begin(), given.end());
    const std::string where = "track '" + track.id + "'";
    if (track.size() < 2) throw Error(where + ": needs at least 2 samples to be transferred");
    if (actions.empty()) throw Error(where + ": has no action segment to transfer");
    if (!(params.fps > 0.0) || !std::isfinite(params.fps)) throw Error("output rate must be positive");
    const Skeleton& skeleton = character.skeleton;
    const std::size_t joints = skeleton.size();
    const std::size_t root = character.partition.pelvis;
    if (root >= joints) throw Error(where + ": the character's pelvis is not one of its joints");

    // Resolve each segment's clip.
    std::vector<const ActionClip*> resolved;
    resolved.reserve(actions.size());
    for (std::size_t k = 0; k < actions.size(); ++k) {
        const ActionSegment& a = actions[k];
        const auto it = clips.find(a.action);
        if (it == clips.end())
            throw Error(where + ", segment " + std::to_string(k) + " (samples " + std::to_string(a.first) + "–" +
                        std::to_string(a.last) + "): no clip for action '" + a.action + "'");
        const ActionClip& c = it->second;
        if (c.clip.joint_count != joints)
            throw Error("clip '" + c.clip_name + "' of action '" + c.action + "' has " +
                        std::to_string(c.clip.joint_count) + " joints, the character " + std::to_string(joints));
        if (c.clip.frame_count < 2)
            throw Error("clip '" + c.clip_name + "' of action '" + c.action + "' has fewer than 2 frames");
        if (a.first > a.last || a.last >= track.size())
            throw Error(where + ", segment " + std::to_string(k) + " ('" + a.action + "'): samples " +
                        std::to_string(a.first) + "–" + std::to_string(a.last) + " outside the track's " +
                        std::to_string(track.size()));
        if (k > 0 && a.first < actions[k - 1].last)
            throw Error(where + ", segment " + std::to_string(k) + " ('" + a.action + "'): starts at sample " +
                        std::to_string(a.first) + ", before the previous segment ends (" +
                        std::to_string(actions[k - 1].last) + ")");
        resolved.push_back(&c);
    }

    Sequence out;
    out.start_time = track.samples.front().t;
    const double take_end = track.samples.back().t;

    // Enforced positioning: an in-place action that the doodle moved through ends with a walk there.
    std::vector<bool> added_travel(actions.size(), false);
    if (params.enforce_positioning) {
        const auto it = clips.find(params.enforce_travel);
        if (it == clips.end() || !it->second.cyclic || it->second.in_place || !(it->second.stride_m > 0.0))
            throw Error("enforced positioning needs a travelling cyclic action '" + params.enforce_travel +
                        "' with a clip");
        const ActionClip& walk = it->second;
        const double pace = walk.stride_m / walk.clip.duration(); // m/s at the clip's own speed
        std::vector<ActionSegment> split;
        std::vector<const ActionClip*> split_clips;
        for (std::size_t k = 0; k < actions.size(); ++k) {
            const ActionSegment& a = actions[k];
            split.push_back(a);
            split_clips.push_back(resolved[k]);
            added_travel.resize(split.size(), false);
            if (!resolved[k]->in_place || a.last < a.first + 4) continue;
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
        actions = std::move(split);
        resolved = std::move(split_clips);
    }

    // Trajectory, first pass (jump timing not known yet): the paths cyclic segments are cut along.
    std::vector<PathSegment> path(actions.size());
    for (std::size_t k = 0; k < actions.size(); ++k) {
        path[k].first = actions[k].first;
        path[k].last = actions[k].last;
        path[k].in_place = resolved[k]->in_place;
        path[k].jumping = resolved[k]->jumping && !resolved[k]->in_place;
        path[k].travel = resolved[k]->travel;
        // Followed by an added walk: the doodle is not shifted back, the walk goes where it went.
        path[k].keep_offset = !(k + 1 < actions.size() && added_travel[k + 1]);
        path[k].straight = added_travel[k];
    }
    TransferredTrajectory trajectory = transfer_trajectory(track, path, ground, params.trajectory);

    const glm::dmat4 placement = to_matrix(character.placement);
    const std::vector<std::size_t> root_chain = chain_to(skeleton, root);
    std::vector<Transform> pose(joints);

    // Stylized clips (one per action and effort) and scaled last cycles live here.
    std::deque<Clip> storage;
    std::map<std::string, std::pair<const Clip*, Stages>> stylized;
    auto stylized_clip = [&](const ActionClip& c, const std::optional<Effort>& effort) -> std::pair<const Clip*, Stages> {
        const std::optional<double> time = effort ? effort->time : std::nullopt;
        const std::optional<double> weight = effort ? effort->weight : std::nullopt;
        const bool neutral = (!time || *time == 0.0) && (!weight || *weight == 0.0);
        if (!params.stylize || neutral) return {&c.clip, c.stages};
        const std::string key = c.action + '\n' + std::to_string(time.value_or(0.0)) + '\n' +
                                std::to_string(weight.value_or(0.0));
        if (const auto it = stylized.find(key); it != stylized.end()) return it->second;
        StylizeParams sp = params.stylize_params;
        sp.rate_hz = params.fps;
        StylizedClip s = stylize(c.clip, skeleton, character.partition, c.stages, time, weight, sp);
        storage.push_back(std::move(s.clip));
        return stylized[key] = {&storage.back(), s.stages};
    };
    auto root_position = [&](const Clip& clip, double t) {
        sample(clip, t, pose);
        return glm::dvec3(chain_world(root_chain, pose, placement)[3]);
    };

    // Pieces.
    std::vector<Piece> pieces;
    for (std::size_t k = 0; k < actions.size(); ++k) {
        const ActionSegment& a = actions[k];
        const ActionClip& c = *resolved[k];
        const double o0 = k == 0 ? out.start_time : track.samples[a.first].t;
        const double o1 = k + 1 < actions.size() ? track.samples[actions[k + 1].first].t : take_end;
        SegmentRecord seg;
        seg.action = a.action;
        seg.clip = c.clip_name;
        seg.t0 = o0 - out.start_time;
        seg.t1 = o1 - out.start_time;
        seg.effort = a.effort;
        const auto [clip, stages] = stylized_clip(c, a.effort);
        Piece base;
        base.action = &c;
        base.clip = clip;
        base.stages = stages;
        base.s0 = 0.0;
        base.s1 = clip->duration();
        base.segment = k;
        if (!(o1 > o0)) {
            out.warnings.push_back(where + ", segment " + std::to_string(k) + " ('" + a.action +
                                   "') lasts no time and is skipped");
            seg.cycles = 0;
            out.segments.push_back(seg);
            continue;
        }
        // Cycle boundaries in output time.
        std::vector<double> bounds{o0};
        double fraction = 1.0;
        if (c.cyclic) {
            const bool travelling = !c.in_place && c.stride_m > 0.0;
            const double unit = travelling ? c.stride_m : clip->duration();
            double total = 0.0;
            std::vector<double> cumulative;
            if (travelling) {
                cumulative.assign(1, 0.0);
                for (std::size_t i = a.first + 1; i <= a.last; ++i) {
                    const glm::dvec3 d = trajectory.points[i] - trajectory.points[i - 1];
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
                const double t = travelling ? time_at_length(track, cumulative, a.first, double(i) * unit)
                                            : o0 + double(i) * unit;
                bounds.push_back(std::clamp(t, bounds.back(), o1));
            }
        }
        bounds.push_back(o1);
        const Clip* last_clip = clip;
        if (fraction < 1.0) {
            Clip scaled = *clip;
            motion_scale(scaled, character.partition, 0, scaled.frame_count - 1, fraction, ScaleMode::full);
            storage.push_back(std::move(scaled));
            last_clip = &storage.back();
        }
        seg.cycles = bounds.size() - 1;
        seg.last_cycle_fraction = fraction;
        out.segments.push_back(seg);
        for (std::size_t i = 0; i + 1 < bounds.size(); ++i) {
            Piece p = base;
            p.o0 = bounds[i];
            p.o1 = bounds[i + 1];
            if (i + 2 == bounds.size()) {
                p.clip = last_clip;
                p.travel_scale = fraction;
            }
            if (!(p.o1 > p.o0)) continue;
            p.root0 = root_position(*p.clip, 0.0);
            p.root1 = root_position(*p.clip, p.clip->duration());
            pieces.push_back(p);
        }
    }
    if (pieces.empty()) throw Error(where + ": no segment lasts any time");

    // Transitions between pieces of different segments. The same clips meet again and again in a
    // long take (Idle between everything): their features and transitions are computed once. A
    // clip's features (about as large as the clip) are dropped after the last boundary that needs
    // them, so that the per-segment clips (a stylized or shortened cycle) do not all keep theirs:
    // they were a third of a long transfer's memory.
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
            it = features.emplace(clip, frame_features(*clip, skeleton, root, params.transitions.weights)).first;
        return it->second;
    };
    for (std::size_t i = 0; i + 1 < pieces.size(); ++i) {
        Piece& a = pieces[i];
        Piece& b = pieces[i + 1];
        if (a.segment == b.segment) continue;
        auto found = known.find({a.clip, b.clip});
        if (found == known.end())
            found = known
                        .emplace(std::pair{a.clip, b.clip},
                                 find_transition(*a.clip, a.stages, features_of(a.clip), *b.clip, b.stages,
                                                 features_of(b.clip)))
                        .first;
        for (const Clip* used : {a.clip, b.clip})
            if (last_boundary[used] == i) features.erase(used);
        const Transition& t = found->second;
        const double s1 = double(t.source_frame) / a.clip->rate_hz, s0 = double(t.target_frame) / b.clip->rate_hz;
        if (s1 > a.s0 + 1.0 / rate) a.s1 = std::min(s1, a.clip->duration());
        if (s0 + 1.0 / rate < b.s1) b.s0 = std::max(0.0, s0);
        out.transitions.push_back({a.segment, t});
    }

    // Trajectory, second pass: jumps travel during their execution as the sequence now plays it.
    bool any_jump = false;
    for (const Piece& p : pieces) {
        PathSegment& s = path[p.segment];
        if (!s.jumping) continue;
        any_jump = true;
        auto output_of = [&](double source) {
            return p.o0 + (std::clamp(source, p.s0, p.s1) - p.s0) * (p.o1 - p.o0) / (p.s1 - p.s0);
        };
        s.travel_t0 = output_of(p.stages.start(ActionStage::execution));
        s.travel_t1 = output_of(p.stages.end(ActionStage::execution));
    }
    if (any_jump) trajectory = transfer_trajectory(track, path, ground, params.trajectory);
    for (Piece& p : pieces) {
        if (!path[p.segment].jumping) continue;
        const Clip& clip = *p.clip;
        const auto f0 = static_cast<std::size_t>(std::floor(p.stages.start(ActionStage::execution) * clip.rate_hz));
        const auto f1 = std::min(clip.frame_count - 1,
                                 static_cast<std::size_t>(std::ceil(p.stages.end(ActionStage::execution) * clip.rate_hz)));
        for (std::size_t f = f0; f <= f1; ++f)
            p.clip_apex = std::max(p.clip_apex, root_position(clip, double(f) / clip.rate_hz).y - p.root0.y);
        const double apex = trajectory.apex[p.segment];
        const bool doodle = params.trajectory.apex == JumpApex::doodle;
        if (p.clip_apex > 0.02)
            p.lift_scale = std::clamp(apex / p.clip_apex, doodle ? 0.5 : 1.0, 3.0);
    }

    // Facing per output frame, smoothed over the transition window.
    const double duration = take_end - out.start_time;
    out.clip = uniform_clip("sequence", joints, duration, params.fps);
    Clip& result = out.clip;
    const std::size_t frames = result.frame_count;
    auto frame_time = [&](std::size_t f) {
        return out.start_time + (frames < 2 ? 0.0 : duration * double(f) / double(frames - 1));
    };
    std::vector<double> yaw(frames);
    for (std::size_t f = 0; f < frames; ++f)
        yaw[f] = at_time(track, trajectory.yaw, frame_time(f));
    {
        const auto half = static_cast<std::ptrdiff_t>(std::round(params.transition_window / 2.0 * result.rate_hz));
        std::vector<double> smooth(frames);
        for (std::size_t f = 0; f < frames; ++f) {
            double sum = 0.0;
            std::ptrdiff_t count = 0;
            for (std::ptrdiff_t d = -half; d <= half; ++d) {
                const std::ptrdiff_t g = static_cast<std::ptrdiff_t>(f) + d;
                sum += yaw[static_cast<std::size_t>(std::clamp<std::ptrdiff_t>(g, 0, static_cast<std::ptrdiff_t>(frames) - 1))];
                ++count;
            }
            smooth[f] = sum / double(count);
        }
        yaw.swap(smooth);
    }

    // Render.
    std::vector<Transform> pose_b(joints);
    out.root_path.resize(frames);
    std::size_t current = 0;
    for (std::size_t f = 0; f < frames; ++f) {
        const double t = frame_time(f);
        while (current + 1 < pieces.size() && t >= pieces[current].o1)
            ++current;
        // The pieces contributing at t and their weights (a blend near a boundary between segments).
        const Piece* a = &pieces[current];
        const Piece* b = nullptr;
        double w = 0.0;
        auto half_window = [&](const Piece& x, const Piece& y) {
            return std::min({params.transition_window / 2.0, (x.o1 - x.o0) / 3.0, (y.o1 - y.o0) / 3.0});
        };
        if (current + 1 < pieces.size() && pieces[current + 1].segment != a->segment) {
            const Piece& next = pieces[current + 1];
            const double h = half_window(*a, next);
            if (h > 0.0 && t > a->o1 - h) {
                b = &next;
                w = smoothstep((t - (a->o1 - h)) / (2.0 * h));
            }
        }
        if (!b && current > 0 && pieces[current - 1].segment != a->segment) {
            const Piece& previous = pieces[current - 1];
            const double h = half_window(previous, *a);
            if (h > 0.0 && t < a->o0 + h) {
                b = a;
                a = &previous;
                w = smoothstep((t - (b->o0 - h)) / (2.0 * h));
            }
        }
        // Each contributing piece's pose and root offset (character frame, relative to the ground).
        auto evaluate_piece = [&](const Piece& p, std::vector<Transform>& local, glm::dvec3& offset) {
            const double u = p.source_time(t);
            sample(*p.clip, u, local);
            const glm::dvec3 r = glm::dvec3(chain_world(root_chain, local, placement)[3]);
            const ActionClip& c = *p.action;
            glm::dvec3 horizontal = r - p.root0;
            if (path[p.segment].jumping) {
                horizontal = glm::dvec3(0.0);
            } else if (!c.in_place) {
                const double progress = p.clip->duration() > 0.0 ? u / p.clip->duration() : 0.0;
                if (c.cyclic && c.stride_m > 0.0)
                    horizontal -= c.travel * (c.stride_m * progress * p.travel_scale);
                else
                    horizontal -= (p.root1 - p.root0) * progress;
            }
            double height = r.y;
            if (path[p.segment].jumping) {
                const double lifted = std::max(0.0, r.y - p.root0.y);
                height += (p.lift_scale - 1.0) * lifted;
                if (p.clip_apex <= 0.02) height += at_time(track, trajectory.lift, t);
            }
            offset = glm::dvec3(horizontal.x, height, horizontal.z);
        };
        glm::dvec3 offset_a(0.0), offset_b(0.0);
        std::span<Transform> frame = result.frame(f);
        evaluate_piece(*a, pose, offset_a);
        glm::dvec3 offset = offset_a;
        if (b && w > 0.0) {
            evaluate_piece(*b, pose_b, offset_b);
            for (std::size_t j = 0; j < joints; ++j)
                pose[j] = interpolate(pose[j], pose_b[j], w);
            offset = offset_a + (offset_b - offset_a) * w;
        }
        // Root motion replaced: the ground point, the facing, the clip's own offset turned with it.
        const glm::dvec3 ground_point = at_time(track, trajectory.points, t);
        out.root_path[f] = ground_point + glm::dvec3(0.0, at_time(track, trajectory.lift, t), 0.0);
        const glm::dquat facing = yaw_rotation(yaw[f]);
        const glm::dvec3 horizontal = facing * glm::dvec3(offset.x, 0.0, offset.z);
        // The root's world rotation in the clip (character frame), turned by the facing.
        const glm::dmat4 clip_root = chain_world(root_chain, pose, placement);
        const glm::dquat clip_rotation = glm::quat_cast(glm::dmat3(clip_root));
        glm::dmat4 desired = glm::translate(glm::dmat4(1.0), glm::dvec3(ground_point.x + horizontal.x,
                                                                       ground_point.y + offset.y,
                                                                       ground_point.z + horizontal.z)) *
                             glm::mat4_cast(facing * glm::normalize(clip_rotation));
        // Back to the root's local transform: undo the placement and the root's ancestors.
        glm::dmat4 parent = placement;
        for (std::size_t i = 0; i + 1 < root_chain.size(); ++i)
            parent = parent * to_matrix(pose[root_chain[i]]);
        Transform local = from_matrix(glm::inverse(parent) * desired);
        local.scale = pose[root].scale;
        pose[root] = local;
        std::copy(pose.begin(), pose.end(), frame.begin());
    }
    out.trajectory = std::move(trajectory);
    return out;
}

} // namespace smd::animation
