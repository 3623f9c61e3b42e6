// Animation modifier operators, thesis §5.4.2 (motion scale eq. 5.1, cohesion eq. 5.2, contact
// preservation with FABRIK, the retiming family eq. 5.3, reshaping) and gesture-based retiming
// §5.3.3. Every operator works on the local joint transforms of a uniformly sampled Clip.

#include "operators_internal.hpp"

#include <smd/animation/ik.hpp>
#include <smd/animation/operators.hpp>
#include <smd/animation/pose.hpp>

#include <smd/arc_length.hpp>
#include <smd/error.hpp>

#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace smd::animation {

glm::dquat scale_rotation(const glm::dquat& q, double s) { return detail::ScaledRotation(q).at(s); }

namespace {

double bone_scale(const SkeletonPartition& partition, std::size_t joint, double c, ScaleMode mode) {
    if (mode == ScaleMode::full) return c;
    return partition.classes[joint] == BoneClass::secondary ? 1.0 : c;
}

void check_frames(const Clip& clip, std::size_t first, std::size_t last, const char* what) {
    if (first > last || last >= clip.frame_count())
        throw Error(Location{{}, {}, {}, "animation '" + clip.name + "'"},
                    std::string(what) + ": frames " + std::to_string(first) + "–" + std::to_string(last) +
                        " are not inside the clip's " + std::to_string(clip.frame_count()) + " frames");
}

} // namespace

void motion_scale(Clip& clip, const SkeletonPartition& partition, std::size_t first, std::size_t last, double c,
                  ScaleMode mode) {
    std::vector<Transform> start, old_end;
    detail::motion_scale(clip, partition, first, last, c, mode, start, old_end);
}

void detail::motion_scale(Clip& clip, const SkeletonPartition& partition, std::size_t first, std::size_t last,
                          double c, ScaleMode mode, std::vector<Transform>& start, std::vector<Transform>& old_end) {
    check_frames(clip, first, last, "motion scale");
    if (partition.classes.size() != clip.joint_count())
        throw Error(Location{{}, {}, {}, "animation '" + clip.name + "'"}, "the partition is of another skeleton");
    start.assign(clip.frame(first).begin(), clip.frame(first).end());
    old_end.assign(clip.frame(last).begin(), clip.frame(last).end());
    for (std::size_t f = first; f <= last; ++f)
        for (std::size_t j = 0; j < clip.joint_count(); ++j) {
            const double s = bone_scale(partition, j, c, mode);
            Transform& t = clip.at(f, j);
            const glm::dquat d = start[j].rotation * glm::inverse(t.rotation);
            t.rotation = glm::normalize(glm::inverse(scale_rotation(d, s)) * start[j].rotation);
            t.translation = start[j].translation + s * (t.translation - start[j].translation);
        }
    // Eq. 5.2: cohesion of the frames after `last` (the delta's angle and axis found once per joint).
    if (last + 1 >= clip.frame_count()) return;
    const double t_e = double(last) / clip.rate_hz, t_n = double(clip.frame_count() - 1) / clip.rate_hz;
    for (std::size_t j = 0; j < clip.joint_count(); ++j) {
        const Transform& now = clip.at(last, j);
        const ScaledRotation delta(now.rotation * glm::inverse(old_end[j].rotation));
        const glm::dvec3 shift = now.translation - old_end[j].translation;
        for (std::size_t f = last + 1; f < clip.frame_count(); ++f) {
            const double w = 1.0 - (double(f) / clip.rate_hz - t_e) / (t_n - t_e);
            Transform& t = clip.at(f, j);
            t.rotation = glm::normalize(delta.at(w) * t.rotation);
            t.translation += shift * w;
        }
    }
}

std::vector<FootChain> find_legs(const Skeleton& skeleton, const SkeletonPartition& partition) {
    const std::vector<glm::dvec3> rest = joint_positions(skeleton, rest_pose(skeleton));
    std::vector<FootChain> legs;
    for (const std::size_t p : joints_of(partition, BoneClass::primary)) {
        if (rest[p].y >= rest[partition.pelvis].y) continue;
        FootChain leg;
        leg.joints[0] = p;
        bool ok = true;
        for (std::size_t k = 1; k < 3 && ok; ++k) {
            const auto children = skeleton.children(leg.joints[k - 1]);
            ok = !children.empty();
            if (ok) leg.joints[k] = children.front();
        }
        if (ok) legs.push_back(leg);
    }
    return legs;
}

bool detail::legs_are_paths(const Skeleton& skeleton, std::span<const FootChain> legs) {
    for (const FootChain& leg : legs)
        for (std::size_t k = 0; k < 3; ++k) {
            if (leg.joints[k] >= skeleton.size()) return false;
            if (k > 0 && !is_ancestor(skeleton, leg.joints[k - 1], leg.joints[k])) return false;
        }
    return true;
}

void detail::foot_positions(const Clip& clip, const Skeleton& skeleton, std::span<const FootChain> legs,
                            std::vector<glm::dvec3>& feet, FootScratch& scratch) {
    feet.resize(clip.frame_count() * legs.size());
    const glm::dmat4 root(1.0);
    for (std::size_t l = 0; l < legs.size(); ++l) {
        ancestor_path(skeleton, legs[l].joints[2], scratch.path);
        scratch.world.resize(scratch.path.size());
        for (std::size_t f = 0; f < clip.frame_count(); ++f) {
            path_kinematics(scratch.path, clip.frame(f), scratch.world, root);
            feet[f * legs.size() + l] = glm::dvec3(scratch.world.back()[3]);
        }
    }
}

void detail::contacts_from_feet(std::span<const glm::dvec3> feet, std::size_t frame_count, std::size_t leg_count,
                                double rate_hz, const ContactParams& params, std::vector<char>& contacts) {
    double lowest = std::numeric_limits<double>::infinity();
    for (const glm::dvec3& p : feet)
        lowest = std::min(lowest, p.y);
    contacts.assign(frame_count * leg_count, 0);
    for (std::size_t f = 0; f < frame_count; ++f)
        for (std::size_t l = 0; l < leg_count; ++l) {
            const std::size_t g = f + 1 < frame_count ? f + 1 : (f > 0 ? f - 1 : f);
            const glm::dvec3& here = feet[f * leg_count + l];
            const double speed = glm::length(feet[g * leg_count + l] - here) * rate_hz;
            contacts[f * leg_count + l] = here.y <= lowest + params.height && speed <= params.speed;
        }
}

namespace {

// The general route for legs that are not ancestor paths (solve_chain_ik reports the error).
std::vector<std::vector<glm::dvec3>> full_foot_positions(const Clip& clip, const Skeleton& skeleton,
                                                         const std::vector<FootChain>& legs) {
    std::vector<std::vector<glm::dvec3>> out(clip.frame_count());
    std::vector<glm::dmat4> world(skeleton.size());
    for (std::size_t f = 0; f < clip.frame_count(); ++f) {
        forward_kinematics(skeleton, clip.frame(f), world);
        for (const FootChain& leg : legs)
            out[f].emplace_back(world[leg.joints[2]][3]);
    }
    return out;
}

} // namespace

std::vector<std::vector<bool>> detect_contacts(const Clip& clip, const Skeleton& skeleton,
                                               const std::vector<FootChain>& legs, const ContactParams& params) {
    std::vector<glm::dvec3> feet;
    if (detail::legs_are_paths(skeleton, legs)) {
        detail::FootScratch scratch;
        detail::foot_positions(clip, skeleton, legs, feet, scratch);
    } else {
        for (const auto& frame : full_foot_positions(clip, skeleton, legs))
            feet.insert(feet.end(), frame.begin(), frame.end());
    }
    std::vector<char> flags;
    detail::contacts_from_feet(feet, clip.frame_count(), legs.size(), clip.rate_hz, params, flags);
    std::vector<std::vector<bool>> contacts(clip.frame_count(), std::vector<bool>(legs.size(), false));
    for (std::size_t f = 0; f < clip.frame_count(); ++f)
        for (std::size_t l = 0; l < legs.size(); ++l)
            contacts[f][l] = flags[f * legs.size() + l] != 0;
    return contacts;
}

std::size_t detail::preserve_contacts(Clip& clip, std::span<const glm::dvec3> old_feet, const Skeleton& skeleton,
                                      std::span<const FootChain> legs, std::span<const char> contacts,
                                      FootScratch& scratch) {
    const glm::dmat4 root(1.0);
    std::size_t corrected = 0;
    for (std::size_t l = 0; l < legs.size(); ++l) {
        const FootChain& leg = legs[l];
        ancestor_path(skeleton, leg.joints[2], scratch.path);
        scratch.world.resize(scratch.path.size());
        const auto knee_at = static_cast<std::size_t>(
            std::find(scratch.path.begin(), scratch.path.end(), leg.joints[1]) - scratch.path.begin());
        const auto hip_at = static_cast<std::size_t>(
            std::find(scratch.path.begin(), scratch.path.end(), leg.joints[0]) - scratch.path.begin());
        for (std::size_t f = 0; f < clip.frame_count(); ++f) {
            if (contacts[f * legs.size() + l] == 0) continue;
            // Leg by leg: IK changes only this frame's pose, and every frame still sees its legs in
            // order, so the result is that of a frame-by-frame loop.
            path_kinematics(scratch.path, clip.frame(f), scratch.world, root);
            const glm::dvec3 foot(scratch.world.back()[3]);
            const glm::dvec3 target{foot.x, old_feet[f * legs.size() + l].y, foot.z};
            if (std::abs(foot.y - target.y) < 1e-9) continue;
            FabrikOptions options;
            options.pole = glm::dvec3(scratch.world[knee_at][3]);
            std::array<glm::dvec3, 3> positions{glm::dvec3(scratch.world[hip_at][3]), *options.pole, foot};
            solve_fabrik(positions, target, options);
            apply_chain_positions(skeleton, clip.frame(f), leg.joints, positions, true);
            ++corrected;
        }
    }
    return corrected;
}

std::size_t preserve_contacts(Clip& clip, const Clip& before, const Skeleton& skeleton,
                              const std::vector<FootChain>& legs, const std::vector<std::vector<bool>>& contacts) {
    if (before.frame_count() != clip.frame_count() || contacts.size() != clip.frame_count())
        throw Error(Location{{}, {}, {}, "animation '" + clip.name + "'"},
                    "contact preservation needs the clip before and after the operator, frame for frame");
    if (!detail::legs_are_paths(skeleton, legs)) {
        const auto old_feet = full_foot_positions(before, skeleton, legs);
        std::vector<glm::dmat4> world(skeleton.size());
        std::size_t corrected = 0;
        for (std::size_t f = 0; f < clip.frame_count(); ++f)
            for (std::size_t l = 0; l < legs.size(); ++l) {
                if (!contacts[f][l]) continue;
                forward_kinematics(skeleton, clip.frame(f), world);
                const FootChain& leg = legs[l];
                const glm::dvec3 foot(world[leg.joints[2]][3]);
                const glm::dvec3 target{foot.x, old_feet[f][l].y, foot.z};
                if (std::abs(foot.y - target.y) < 1e-9) continue;
                ChainIkOptions options;
                options.fabrik.pole = glm::dvec3(world[leg.joints[1]][3]);
                const std::array<std::size_t, 3> chain = leg.joints;
                solve_chain_ik(skeleton, clip.frame(f), chain, target, options);
                ++corrected;
            }
        return corrected;
    }
    detail::FootScratch scratch;
    std::vector<glm::dvec3> old_feet;
    detail::foot_positions(before, skeleton, legs, old_feet, scratch);
    std::vector<char> flags(clip.frame_count() * legs.size());
    for (std::size_t f = 0; f < clip.frame_count(); ++f)
        for (std::size_t l = 0; l < legs.size(); ++l)
            flags[f * legs.size() + l] = f < contacts.size() && l < contacts[f].size() && contacts[f][l] ? 1 : 0;
    return detail::preserve_contacts(clip, old_feet, skeleton, legs, flags, scratch);
}

double StageRetiming::forward(double t) const {
    double out = 0.0;
    for (std::size_t i = 0; i < 5; ++i) {
        const double start = source.start(static_cast<ActionStage>(i)), end = source.ends[i];
        if (t <= start) break;
        const double d = std::min(t, end) - start;
        out += timing[i].a * std::pow(d, timing[i].b);
        if (t <= end) break;
    }
    return out;
}

double StageRetiming::inverse(double tau) const {
    double before = 0.0;
    for (std::size_t i = 0; i < 5; ++i) {
        const double start = source.start(static_cast<ActionStage>(i)), end = source.ends[i];
        const double span = timing[i].a * std::pow(end - start, timing[i].b);
        if (tau <= before + span || i == 4) {
            if (end <= start || timing[i].a <= 0.0) return start;
            const double u = std::max(0.0, tau - before) / timing[i].a;
            return std::min(end, start + std::pow(u, 1.0 / timing[i].b));
        }
        before += span;
    }
    return source.duration();
}

Stages StageRetiming::output_ends() const {
    Stages out = source; // the same origin, retimed
    for (double& end : out.ends)
        end = forward(end);
    return out;
}

namespace {

template <class SourceTime>
Clip retime_with(const Clip& clip, const SourceTime& source_time, double output_duration, double rate_hz) {
    if (!(rate_hz > 0.0) || !(output_duration >= 0.0) || !std::isfinite(output_duration))
        throw Error(Location{{}, {}, {}, "animation '" + clip.name + "'"}, "retiming needs a rate and a duration");
    Clip out = uniform_clip(clip.name, clip.joint_count(), output_duration, rate_hz);
    out.weights = clip.weights;
    for (std::size_t f = 0; f < out.frame_count(); ++f) {
        const double tau = f + 1 == out.frame_count() ? output_duration : double(f) / out.rate_hz;
        sample(clip, std::clamp(source_time(tau), 0.0, clip.duration()), out.frame(f));
    }
    return out;
}

} // namespace

Clip retime(const Clip& clip, const std::function<double(double)>& source_time, double output_duration,
            double rate_hz) {
    return retime_with(clip, source_time, output_duration, rate_hz);
}

Clip retime(const Clip& clip, const StageRetiming& retiming, double rate_hz) {
    return retime_with(
        clip, [&](double tau) { return retiming.inverse(tau); }, retiming.forward(retiming.source.duration()), rate_hz);
}

Clip retime_to_gesture(const Clip& clip, const Track& gesture, ArcLength kind, double rate_hz) {
    if (gesture.size() < 2)
        throw Error(Location{{}, {}, {}, "track '" + gesture.id + "'"}, "a gesture needs two samples");
    const std::vector<double> beta =
        kind == ArcLength::translation ? arc_length_translation(gesture) : arc_length_rotation(gesture);
    const double length = beta.back();
    const double t0 = gesture.samples.front().t;
    const double duration = gesture.duration();
    const double source_duration = clip.duration();
    return retime(
        clip,
        [&](double tau) {
            if (length <= 0.0) return duration > 0.0 ? source_duration * tau / duration : 0.0;
            return source_duration * arc_length_at(gesture, beta, t0 + tau) / length;
        },
        duration, rate_hz);
}

void reshape(Clip& clip, const SkeletonPartition& partition, const Stages& stages, ReshapeFeature feature,
             double delta_theta) {
    const BoneClass target = feature == ReshapeFeature::horizontal ? BoneClass::spine : BoneClass::primary;
    const glm::dvec3 axis = feature == ReshapeFeature::horizontal ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 0, 1);
    const double a0 = stages.start(ActionStage::anticipation), a1 = stages.end(ActionStage::anticipation);
    const double e1 = stages.end(ActionStage::execution), f1 = stages.end(ActionStage::follow_through);
    const auto weight = [&](double t) {
        if (t < a0 || t > f1) return 0.0;
        if (t < a1) return a1 > a0 ? (t - a0) / (a1 - a0) : 1.0;
        if (t <= e1) return 1.0;
        return f1 > e1 ? (f1 - t) / (f1 - e1) : 0.0;
    };
    // Bounded by the rig's spine: the thesis's δθ per bone is for its six-joint spine (pelvis to
    // head, as the mannequin's); a longer spine shares the same total bend instead of adding to it.
    const auto spine_joints = static_cast<double>(std::count(partition.classes.begin(), partition.classes.end(), BoneClass::spine));
    const double per_bone = target == BoneClass::spine && spine_joints > 6.0 ? delta_theta * 6.0 / spine_joints : delta_theta;
    for (std::size_t f = 0; f < clip.frame_count(); ++f) {
        const double w = weight(double(f) / clip.rate_hz);
        if (w <= 0.0) continue;
        const glm::dquat shift = glm::angleAxis(per_bone * w, axis);
        for (std::size_t j = 0; j < clip.joint_count(); ++j)
            if (partition.classes[j] == target) clip.at(f, j).rotation = glm::normalize(clip.at(f, j).rotation * shift);
    }
}

std::vector<double> mean_joint_speeds(const Clip& clip, const Skeleton& skeleton) {
    std::vector<double> out;
    detail::SpeedScratch scratch;
    detail::mean_joint_speeds(clip, skeleton, out, scratch);
    return out;
}

namespace {

// World positions of a frame (root at the origin), as forward_kinematics places them.
void world_positions(const Skeleton& skeleton, std::span<const Transform> local, std::vector<detail::Affine>& world,
                     std::vector<glm::dvec3>& positions) {
    for (std::size_t j = 0; j < skeleton.joints.size(); ++j) {
        const Transform& t = local[j];
        glm::dmat3 m = glm::mat3_cast(t.rotation);
        m[0] *= t.scale.x;
        m[1] *= t.scale.y;
        m[2] *= t.scale.z;
        const int parent = skeleton.joints[j].parent;
        if (parent < 0) {
            world[j] = {m, t.translation};
        } else {
            const detail::Affine& up = world[static_cast<std::size_t>(parent)];
            world[j] = {up.linear * m, up.linear * t.translation + up.translation};
        }
        positions[j] = world[j].translation;
    }
}

} // namespace

void detail::mean_joint_speeds(const Clip& clip, const Skeleton& skeleton, std::vector<double>& out,
                               SpeedScratch& scratch, std::optional<std::size_t> body) {
    out.assign(clip.frame_count(), 0.0);
    if (clip.frame_count() < 2 || skeleton.size() == 0) return;
    // The joints averaged: all, or the body's (the pelvis and its descendants, parents first).
    std::vector<bool>& counted = scratch.counted;
    std::size_t count = skeleton.size();
    if (body && *body < skeleton.size()) {
        counted = subtree_of(skeleton, *body);
        count = std::size_t(std::count(counted.begin(), counted.end(), true));
    } else {
        counted.assign(skeleton.size(), true);
    }
    scratch.world.resize(skeleton.size());
    scratch.before.resize(skeleton.size());
    scratch.now.resize(skeleton.size());
    world_positions(skeleton, clip.frame(0), scratch.world, scratch.before);
    for (std::size_t f = 0; f + 1 < clip.frame_count(); ++f) {
        world_positions(skeleton, clip.frame(f + 1), scratch.world, scratch.now);
        double sum = 0.0;
        for (std::size_t j = 0; j < skeleton.size(); ++j)
            if (counted[j]) sum += glm::length(scratch.now[j] - scratch.before[j]);
        out[f] = sum / double(count) * clip.rate_hz;
        std::swap(scratch.before, scratch.now);
    }
    out.back() = out[clip.frame_count() - 2];
}

} // namespace smd::animation
