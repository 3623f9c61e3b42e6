// Operators of §5.4.2 / §5.3.3 and the Laban modifiers of §5.4.3 on a small humanoid: motion scale
// (identity at c = 1, start pose at c = 0, partial leaves secondary bones alone, cohesion keeps the
// clip continuous), contact preservation by IK, the retiming family (inverse, order and end times),
// gesture retiming, reshaping, and the modifiers' documented properties (neutral = identity, Weight
// keeps the duration, Time changes it, Sudden shortens the execution, Strong widens the motion), the
// fused modifiers being bit for bit the composition of the operators, with or without a workspace.
#include <smd/animation/laban_modifiers.hpp>
#include <smd/animation/operators.hpp>
#include <smd/animation/partition.hpp>
#include <smd/animation/pose.hpp>
#include <smd/animation/rig.hpp>
#include <smd/error.hpp>

#include <catch2/catch.hpp>
#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

using namespace smd::animation;

namespace {

Skeleton humanoid() {
    Skeleton s;
    s.name = "test humanoid";
    const auto add = [&](const char* name, int parent, glm::dvec3 t) {
        Joint j;
        j.name = name;
        j.parent = parent;
        j.rest.translation = t;
        s.joints.push_back(j);
        return static_cast<int>(s.joints.size() - 1);
    };
    const int hips = add("Hips", -1, {0, 0.95, 0});
    const int spine = add("Spine", hips, {0, 0.12, 0});
    const int chest = add("Spine2", spine, {0, 0.25, 0});
    const int neck = add("Neck", chest, {0, 0.15, 0});
    add("Head", neck, {0, 0.1, 0});
    const int larm = add("LeftArm", chest, {0.2, 0.1, 0});
    const int lfore = add("LeftForeArm", larm, {0.28, 0, 0});
    add("LeftHand", lfore, {0.25, 0, 0});
    const int rarm = add("RightArm", chest, {-0.2, 0.1, 0});
    const int rfore = add("RightForeArm", rarm, {-0.28, 0, 0});
    add("RightHand", rfore, {-0.25, 0, 0});
    const int lup = add("LeftUpLeg", hips, {0.1, -0.05, 0});
    const int lleg = add("LeftLeg", lup, {0, -0.42, 0});
    add("LeftFoot", lleg, {0, -0.42, 0.02});
    const int rup = add("RightUpLeg", hips, {-0.1, -0.05, 0});
    const int rleg = add("RightLeg", rup, {0, -0.42, 0});
    add("RightFoot", rleg, {0, -0.42, 0.02});
    s.validate();
    return s;
}

glm::dquat rot(double angle, glm::dvec3 axis) { return glm::angleAxis(angle, glm::normalize(axis)); }

double smooth(double u) { return u <= 0 ? 0 : u >= 1 ? 1 : u * u * (3 - 2 * u); }

// A punch: rest (prep) → wind back (anticipation) → strike (execution) → recoil → back to rest.
// Stage ends 0.2, 0.5, 0.7, 1.0, 1.3; the body twists with it; the knees flex a little.
Clip punch(const Skeleton& s, double rate = 60.0) {
    RawClip raw;
    raw.name = "Punch";
    const std::vector<double> keys = {0.0, 0.2, 0.5, 0.7, 1.0, 1.3};
    const std::vector<double> arm = {0.0, 0.1, -0.9, 1.2, 0.9, 0.0}; // about y: back then forward
    const std::vector<double> twist = {0.0, 0.0, -0.3, 0.35, 0.2, 0.0};
    const std::vector<double> crouch = {0.0, 0.0, -0.04, -0.02, -0.01, 0.0};
    RawJointTrack a;
    a.joint = *s.find("RightArm");
    RawJointTrack sp;
    sp.joint = *s.find("Spine");
    RawJointTrack hips;
    hips.joint = *s.find("Hips");
    RawJointTrack fore;
    fore.joint = *s.find("RightForeArm");
    for (double t = 0.0; t <= 1.3 + 1e-9; t += 0.02) {
        std::size_t k = 0;
        while (k + 2 < keys.size() && t > keys[k + 1])
            ++k;
        const double u = smooth((t - keys[k]) / (keys[k + 1] - keys[k]));
        const auto lerp = [&](const std::vector<double>& v) { return v[k] + (v[k + 1] - v[k]) * u; };
        a.rotation.times.push_back(t);
        a.rotation.values.push_back(rot(lerp(arm), {0, 1, 0}));
        fore.rotation.times.push_back(t);
        fore.rotation.values.push_back(rot(0.8 - 0.6 * std::abs(lerp(arm)) / 1.2, {0, 1, 0}));
        sp.rotation.times.push_back(t);
        sp.rotation.values.push_back(rot(lerp(twist), {0, 1, 0}));
        hips.translation.times.push_back(t);
        hips.translation.values.push_back({0, 0.95 + lerp(crouch), 0});
    }
    raw.tracks = {a, fore, sp, hips};
    return build_clip(raw, s, rate);
}

const Stages kPunchStages{{0.2, 0.5, 0.7, 1.0, 1.3}};

double rotation_range(const Clip& clip, const SkeletonPartition& p) {
    double range = 0.0;
    for (std::size_t j = 0; j < clip.joint_count(); ++j) {
        if (p.classes[j] == BoneClass::secondary) continue;
        for (std::size_t f = 0; f < clip.frame_count(); ++f)
            range = std::max(range, glm::angle(clip.at(f, j).rotation * glm::inverse(clip.at(0, j).rotation)));
    }
    return range;
}

double max_pose_difference(const Clip& a, const Clip& b) {
    double d = 0.0;
    for (std::size_t i = 0; i < a.frames().size(); ++i) {
        d = std::max(d, glm::length(a.frames()[i].translation - b.frames()[i].translation));
        d = std::max(d, 1.0 - std::abs(glm::dot(a.frames()[i].rotation, b.frames()[i].rotation)));
    }
    return d;
}

} // namespace

TEST_CASE("scale_rotation scales the angle about the same axis", "[operators]") {
    const glm::dquat q = rot(0.8, {1, 2, 3});
    CHECK(glm::angle(scale_rotation(q, 1.0) * glm::inverse(q)) == Approx(0.0).margin(1e-9));
    CHECK(glm::angle(scale_rotation(q, 0.0)) == Approx(0.0).margin(1e-12));
    CHECK(glm::angle(scale_rotation(q, 2.0)) == Approx(1.6));
    CHECK(glm::angle(scale_rotation(-q, 0.5)) == Approx(0.4)); // the shorter arc of a sign-flipped q
}

TEST_CASE("Time then Weight on clips whose transition is empty: the stages stay in order", "[operators][stages]") {
    // The transition's end is set to the output clip's duration, (n − 1) / rate, which can fall an
    // ulp below the follow-through's retimed end when the transition is empty (Boxing_Toes.bvh's
    // windows did): Weight then refused Time's stages.
    const Skeleton s = humanoid();
    const SkeletonPartition partition = partition_skeleton(s);
    std::mt19937_64 rng(20);
    std::uniform_real_distribution<double> u(0.05, 0.3);
    for (int trial = 0; trial < 300; ++trial) {
        const double rate = 24.0 + double(trial % 17);
        const Clip neutral = punch(s, rate);
        const double d = neutral.duration();
        Stages stages;
        stages.ends = {u(rng) * d, 0.0, 0.0, d, d};
        stages.ends[1] = stages.ends[0] + u(rng) * d;
        stages.ends[2] = std::min(d, stages.ends[1] + u(rng) * d);
        StylizeParams params;
        params.rate_hz = rate;
        for (const double time : {-1.0, -0.5, 0.5, 1.0}) {
            INFO("trial " << trial << ", Time " << time);
            StylizedClip out;
            REQUIRE_NOTHROW(out = stylize(neutral, s, partition, stages, time, 1.0, params));
            for (std::size_t k = 1; k < action_stage_count; ++k)
                CHECK(out.stages.ends[k] >= out.stages.ends[k - 1]);
        }
    }
}

TEST_CASE("motion scale: c = 1 is the identity, c = 0 holds the start pose, cohesion keeps continuity", "[operators]") {
    const Skeleton s = humanoid();
    const SkeletonPartition p = partition_skeleton(s);
    const Clip neutral = punch(s);
    Clip same = neutral;
    motion_scale(same, p, 12, 42, 1.0, ScaleMode::full);
    CHECK(max_pose_difference(same, neutral) < 1e-12);

    Clip held = neutral;
    motion_scale(held, p, 12, 30, 0.0, ScaleMode::full);
    for (std::size_t f = 12; f <= 30; ++f)
        for (std::size_t j = 0; j < s.size(); ++j) {
            CHECK(glm::length(held.at(f, j).translation - neutral.at(12, j).translation) < 1e-12);
            CHECK(std::abs(glm::dot(held.at(f, j).rotation, neutral.at(12, j).rotation)) == Approx(1.0).margin(1e-12));
        }
    // Eq. 5.2: no jump after the scaled stage, and the clip's last frame is untouched.
    for (std::size_t j = 0; j < s.size(); ++j) {
        const double step = glm::angle(held.at(31, j).rotation * glm::inverse(held.at(30, j).rotation));
        const double neutral_step = glm::angle(neutral.at(31, j).rotation * glm::inverse(neutral.at(30, j).rotation));
        CHECK(step < neutral_step + 0.08);
        CHECK(glm::angle(held.at(held.frame_count() - 1, j).rotation *
                         glm::inverse(neutral.at(neutral.frame_count() - 1, j).rotation)) < 1e-9);
    }
    // Partial: only spine and primary bones change.
    Clip partial = neutral;
    motion_scale(partial, p, 0, neutral.frame_count() - 1, 2.0, ScaleMode::partial);
    const std::size_t forearm = *s.find("RightForeArm"), arm = *s.find("RightArm");
    CHECK(p.classes[forearm] == BoneClass::secondary);
    for (std::size_t f = 0; f < neutral.frame_count(); ++f)
        CHECK(glm::dot(partial.at(f, forearm).rotation, neutral.at(f, forearm).rotation) == Approx(1.0).margin(1e-12));
    CHECK(rotation_range(partial, p) > 1.5 * rotation_range(neutral, p));
    CHECK_THROWS_AS(motion_scale(partial, p, 5, neutral.frame_count(), 1.0, ScaleMode::full), smd::Error);
    CHECK(glm::angle(partial.at(40, arm).rotation) > glm::angle(neutral.at(40, arm).rotation));
}

TEST_CASE("contact preservation puts planted feet back on the ground after a motion scale", "[operators][ik]") {
    const Skeleton s = humanoid();
    const SkeletonPartition p = partition_skeleton(s);
    const Clip neutral = punch(s);
    const auto legs = find_legs(s, p);
    REQUIRE(legs.size() == 2);
    CHECK(s.joints[legs[0].joints[2]].name.find("Foot") != std::string::npos);
    const auto contacts = detect_contacts(neutral, s, legs);
    std::size_t planted = 0;
    for (const auto& frame : contacts)
        planted += std::count(frame.begin(), frame.end(), true);
    CHECK(planted > neutral.frame_count()); // both feet stand for most of the punch

    Clip scaled = neutral;
    motion_scale(scaled, p, 0, neutral.frame_count() - 1, 2.0, ScaleMode::full); // the crouch doubles: feet sink
    const std::size_t corrected = preserve_contacts(scaled, neutral, s, legs, contacts);
    CHECK(corrected > 0);
    for (std::size_t f = 0; f < neutral.frame_count(); ++f) {
        const auto before = joint_positions(s, neutral.frame(f));
        const auto after = joint_positions(s, scaled.frame(f));
        for (std::size_t l = 0; l < legs.size(); ++l)
            if (contacts[f][l]) CHECK(after[legs[l].joints[2]].y == Approx(before[legs[l].joints[2]].y).margin(1e-4));
    }
}

TEST_CASE("stage retiming: forward and inverse agree, keep order and map the stage ends", "[operators]") {
    StageRetiming r;
    r.source = kPunchStages;
    CHECK(r.forward(0.9) == Approx(0.9));
    r.timing_of(ActionStage::anticipation) = {2.0, 1.0};
    r.timing_of(ActionStage::execution) = {1.0 / 3.0, 0.6};
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(0.0, 1.3);
    double previous = -1.0;
    for (double t = 0.0; t <= 1.3; t += 0.01) {
        const double tau = r.forward(t);
        CHECK(tau >= previous);
        previous = tau;
        CHECK(r.inverse(tau) == Approx(t).margin(1e-9));
    }
    const Stages out = r.output_ends();
    CHECK(out.end(ActionStage::preparation) == Approx(0.2));
    CHECK(out.end(ActionStage::anticipation) - out.end(ActionStage::preparation) == Approx(0.6));
    CHECK(out.end(ActionStage::execution) - out.end(ActionStage::anticipation) == Approx(std::pow(0.2, 0.6) / 3.0));
    CHECK(out.end(ActionStage::transition) - out.end(ActionStage::follow_through) == Approx(0.3));
    const Skeleton s = humanoid();
    const Clip neutral = punch(s);
    const Clip retimed = retime(neutral, r, 60.0);
    CHECK(retimed.duration() == Approx(out.end(ActionStage::transition)).margin(1e-9));
    for (std::size_t j = 0; j < s.size(); ++j) {
        CHECK(glm::dot(retimed.at(retimed.frame_count() - 1, j).rotation,
                       neutral.at(neutral.frame_count() - 1, j).rotation) == Approx(1.0).margin(1e-12));
    }
}

TEST_CASE("gesture retiming follows the gesture's arc length", "[operators]") {
    const Skeleton s = humanoid();
    const Clip neutral = punch(s);
    smd::Track gesture;
    gesture.id = "g";
    // Moves for 1 s, pauses 1 s, moves 1 s: the clip advances only while the gesture moves.
    for (int k = 0; k <= 90; ++k) {
        smd::Sample x;
        x.t = k / 30.0;
        const double moved = k <= 30 ? k : (k <= 60 ? 30 : k - 30);
        x.p = {0.01 * moved, 1.0, 0.0};
        gesture.samples.push_back(x);
    }
    const Clip r = retime_to_gesture(neutral, gesture, ArcLength::translation, 30.0);
    CHECK(r.duration() == Approx(3.0));
    const std::size_t arm = *s.find("RightArm");
    std::vector<Transform> mid(s.size());
    sample(neutral, neutral.duration() / 2.0, mid);
    for (std::size_t f = 30; f <= 60; ++f)
        CHECK(std::abs(glm::dot(r.at(f, arm).rotation, mid[arm].rotation)) == Approx(1.0).margin(1e-9));
}

TEST_CASE("reshape shifts spine bones during execution only", "[operators]") {
    const Skeleton s = humanoid();
    const SkeletonPartition p = partition_skeleton(s);
    const Clip neutral = punch(s);
    Clip shaped = neutral;
    reshape(shaped, p, kPunchStages, ReshapeFeature::horizontal, 0.1);
    const std::size_t spine = *s.find("Spine");
    const auto frame = [&](double t) { return static_cast<std::size_t>(std::round(t * neutral.rate_hz)); };
    CHECK(glm::angle(glm::inverse(neutral.at(frame(0.6), spine).rotation) * shaped.at(frame(0.6), spine).rotation) ==
          Approx(0.1));
    CHECK(glm::dot(neutral.at(frame(0.1), spine).rotation, shaped.at(frame(0.1), spine).rotation) == Approx(1.0));
    CHECK(glm::dot(neutral.at(frame(1.2), spine).rotation, shaped.at(frame(1.2), spine).rotation) == Approx(1.0));
}

TEST_CASE("Laban modifiers: neutral is the identity; Weight keeps the duration, Time changes it", "[laban-modifiers]") {
    const Skeleton s = humanoid();
    const SkeletonPartition p = partition_skeleton(s);
    const Clip neutral = punch(s, 30.0);
    const StylizedClip same = stylize(neutral, s, p, kPunchStages, 0.0, 0.0);
    CHECK(max_pose_difference(same.clip, neutral) < 1e-9);
    for (double w : {-1.0, -0.5, 0.5, 1.0}) {
        const StylizedClip out = apply_weight(neutral, s, p, kPunchStages, w);
        CHECK(out.clip.duration() == Approx(neutral.duration()).margin(1e-9));
    }
    const StylizedClip sudden = apply_time(neutral, s, p, kPunchStages, 1.0);
    const StylizedClip sustained = apply_time(neutral, s, p, kPunchStages, -1.0);
    CHECK(std::abs(sudden.clip.duration() - neutral.duration()) > 0.05);
    CHECK(std::abs(sustained.clip.duration() - neutral.duration()) > 0.02); // anticipation −0.15 s, execution +0.115 s
    const auto execution = [](const Stages& e) { return e.end(ActionStage::execution) - e.end(ActionStage::anticipation); };
    CHECK(execution(sudden.stages) < execution(kPunchStages));
    CHECK(execution(sustained.stages) > execution(kPunchStages));
    CHECK(sudden.stages.end(ActionStage::transition) == Approx(sudden.clip.duration()));
    CHECK_THROWS_WITH(apply_time(neutral, s, p, kPunchStages, 1.5), Catch::Contains("[-1, 1]"));
    Stages bad = kPunchStages;
    bad.ends[stage_index(ActionStage::execution)] = 0.1;
    CHECK_THROWS_WITH(apply_weight(neutral, s, p, bad, 0.5), Catch::Contains("comes before the end of"));
}

TEST_CASE("Laban modifiers: Strong widens and Light narrows the spine and primary rotation range",
          "[laban-modifiers]") {
    const Skeleton s = humanoid();
    const SkeletonPartition p = partition_skeleton(s);
    const Clip neutral = punch(s, 30.0);
    const double range = rotation_range(neutral, p);
    CHECK(rotation_range(apply_weight(neutral, s, p, kPunchStages, 1.0).clip, p) > 1.3 * range);
    CHECK(rotation_range(apply_weight(neutral, s, p, kPunchStages, -1.0).clip, p) < 0.8 * range);
    // Sudden and Sustained down-scale the anticipation: the wind-back is smaller.
    const std::size_t arm = *s.find("RightArm");
    const auto wind_back = [&](const StylizedClip& c) {
        double most = 0.0;
        for (std::size_t f = 0;
             c.clip.frame_count() > 0 && double(f) / c.clip.rate_hz <= c.stages.end(ActionStage::anticipation); ++f)
            most = std::max(most, glm::angle(c.clip.at(f, arm).rotation));
        return most;
    };
    const StylizedClip none{neutral, kPunchStages};
    CHECK(wind_back(apply_time(neutral, s, p, kPunchStages, 1.0)) < 0.5 * wind_back(none));
}

TEST_CASE("Laban modifiers on the mannequin: a Sudden Punch executes faster, a Strong Stomp moves more",
          "[laban-modifiers][mannequin]") {
    const auto path = [](const std::string& name) {
        return (std::filesystem::path(SMD_TEST_DATA_DIR) / ".." / ".." / "data" / "characters" / "mannequin" / name)
            .lexically_normal()
            .string();
    };
    const RigFile rig = read_rig(path("rig.json"));
    const SkeletonPartition p = partition_skeleton(rig.skeleton);
    const KeyframeClip punch = read_keyframe_clip(path("clips/punch.clip.json"), rig.skeleton);
    const KeyframeClip stomp = read_keyframe_clip(path("clips/stomp.clip.json"), rig.skeleton);
    const Clip punch_clip = build_clip(punch.raw, rig.skeleton, 30.0);
    const Clip stomp_clip = build_clip(stomp.raw, rig.skeleton, 30.0);
    const auto execution = [](const Stages& e) { return e.end(ActionStage::execution) - e.end(ActionStage::anticipation); };
    const StylizedClip sudden = apply_time(punch_clip, rig.skeleton, p, punch.stages, 1.0);
    INFO("neutral execution " << execution(punch.stages) << " s, sudden " << execution(sudden.stages) << " s");
    CHECK(execution(sudden.stages) < 0.8 * execution(punch.stages));
    const double neutral_range = rotation_range(stomp_clip, p);
    const StylizedClip strong = apply_weight(stomp_clip, rig.skeleton, p, stomp.stages, 1.0);
    INFO("stomp spine/primary range neutral " << neutral_range << " rad, strong " << rotation_range(strong.clip, p));
    CHECK(rotation_range(strong.clip, p) > 1.2 * neutral_range);
    CHECK(strong.clip.duration() == Approx(stomp_clip.duration()).margin(1e-9));
    // Feet stay on the ground through the Strong version (contacts restored by IK).
    const auto legs = find_legs(rig.skeleton, p);
    REQUIRE(legs.size() == 2);
    double lowest = 1e9;
    for (std::size_t f = 0; f < strong.clip.frame_count(); ++f)
        for (const FootChain& leg : legs)
            lowest = std::min(lowest, joint_positions(rig.skeleton, strong.clip.frame(f))[leg.joints[2]].y);
    CHECK(lowest > 0.08 - 0.025); // ankles at 0.08 m standing; the strongest impact sinks them up to 2.5 cm
}

namespace {

// The modifiers as the composition of the public operators (their definition in §5.4.3): the fused
// implementation must give exactly these frames.
StylizedClip reference_time(const Clip& clip, const SkeletonPartition& p, const Stages& stages, double time,
                            const StylizeParams& params) {
    Clip scaled = clip;
    const auto last = static_cast<std::size_t>(std::clamp(
        std::round(stages.end(ActionStage::anticipation) * clip.rate_hz), 0.0, double(clip.frame_count() - 1)));
    if (last > 0) motion_scale(scaled, p, 0, last, 1.0 / (3.0 * std::abs(time) + 1.0), ScaleMode::full);
    StageRetiming r;
    r.source = stages;
    r.timing_of(ActionStage::anticipation).a = time >= 0.0 ? 1.0 / (1.0 - 0.5 * time) : 1.0 + 0.5 * time;
    r.timing_of(ActionStage::execution).a = time >= 0.0 ? 1.0 / (1.0 + 2.0 * time) : 1.0 - 2.0 * time;
    r.timing_of(ActionStage::execution).b = 1.0 - 0.4 * time;
    StylizedClip out{retime(scaled, r, params.rate_hz), r.output_ends()};
    out.stages.ends[stage_index(ActionStage::transition)] = out.clip.duration();
    return out;
}

StylizedClip reference_weight(const Clip& clip, const Skeleton& s, const SkeletonPartition& p,
                              const Stages& stages, double weight, const StylizeParams& params) {
    const std::vector<FootChain> legs = params.preserve_contacts ? find_legs(s, p) : std::vector<FootChain>{};
    Clip scaled = clip;
    const double c = weight < 0.0 ? 1.0 / (1.0 - weight) : 1.0 + weight;
    if (scaled.frame_count() > 1) motion_scale(scaled, p, 0, scaled.frame_count() - 1, c, params.weight_scale);
    if (!legs.empty()) preserve_contacts(scaled, clip, s, legs, detect_contacts(clip, s, legs, params.contacts));
    const std::vector<double> speed = mean_joint_speeds(scaled, s);
    const double top = *std::max_element(speed.begin(), speed.end());
    std::vector<double> gamma(scaled.frame_count(), 0.0);
    if (top > 0.0)
        for (std::size_t i = 1; i < scaled.frame_count(); ++i) {
            double v = speed[i - 1] / top;
            if (weight < 0.0) v = std::max(v, params.light_speed_floor);
            gamma[i] = gamma[i - 1] + std::pow(v, params.weight_alpha * weight) / scaled.rate_hz;
        }
    const double length = gamma.back(), duration = scaled.duration();
    const auto source_time = [&](double t) {
        if (length <= 0.0 || scaled.frame_count() < 2) return t;
        const double x = std::clamp(t * scaled.rate_hz, 0.0, double(scaled.frame_count() - 1));
        const auto i = std::min(static_cast<std::size_t>(x), scaled.frame_count() - 2);
        const double w = x - double(i);
        return ((1.0 - w) * gamma[i] + w * gamma[i + 1]) * duration / length;
    };
    StylizedClip out{retime(scaled, source_time, duration, params.rate_hz), {}};
    for (std::size_t k = 0; k < 5; ++k) {
        double lo = 0.0, hi = duration;
        for (int it = 0; it < 60; ++it) {
            const double mid = 0.5 * (lo + hi);
            (source_time(mid) < stages.ends[k] ? lo : hi) = mid;
        }
        out.stages.ends[k] = k == stage_index(ActionStage::transition) ? out.clip.duration() : hi;
    }
    reshape(out.clip, p, out.stages, ReshapeFeature::horizontal, params.reshape_factor * weight);
    return out;
}

// Bit for bit: same shape, same stage ends, every frame's every number equal.
bool same_bits(const StylizedClip& a, const StylizedClip& b) {
    if (a.clip.frame_count() != b.clip.frame_count() || a.clip.joint_count() != b.clip.joint_count() ||
        a.clip.rate_hz != b.clip.rate_hz || a.stages != b.stages || a.clip.frames().size() != b.clip.frames().size())
        return false;
    for (std::size_t i = 0; i < a.clip.frames().size(); ++i) {
        const Transform &x = a.clip.frames()[i], &y = b.clip.frames()[i];
        if (x.translation != y.translation || x.rotation != y.rotation || x.scale != y.scale) return false;
    }
    return true;
}

std::string mannequin_path(const std::string& name) {
    return (std::filesystem::path(SMD_TEST_DATA_DIR) / ".." / ".." / "data" / "characters" / "mannequin" / name)
        .lexically_normal()
        .string();
}

} // namespace

TEST_CASE("Laban modifiers are exactly the composition of the operators", "[laban-modifiers]") {
    const Skeleton s = humanoid();
    const SkeletonPartition p = partition_skeleton(s);
    for (const double rate : {30.0, 60.0}) {
        const Clip neutral = punch(s, rate);
        for (const bool contacts : {true, false}) {
            StylizeParams params;
            params.preserve_contacts = contacts;
            params.rate_hz = contacts ? 30.0 : 48.0; // a retiming that adds frames as well
            for (const double v : {-1.0, -0.4, 0.6, 1.0}) {
                INFO("rate " << rate << ", contacts " << contacts << ", value " << v);
                const StylizedClip timed = apply_time(neutral, s, p, kPunchStages, v, params);
                CHECK(same_bits(timed, reference_time(neutral, p, kPunchStages, v, params)));
                CHECK(same_bits(apply_weight(neutral, s, p, kPunchStages, v, params),
                                reference_weight(neutral, s, p, kPunchStages, v, params)));
                const StylizedClip both = reference_weight(timed.clip, s, p, timed.stages, -v, params);
                CHECK(same_bits(stylize(neutral, s, p, kPunchStages, v, -v, params), both));
            }
        }
    }
}

TEST_CASE("a StylizeWorkspace gives the plain calls' results on the mannequin clips; neutral is the identity",
          "[laban-modifiers][mannequin]") {
    const RigFile rig = read_rig(mannequin_path("rig.json"));
    const SkeletonPartition p = partition_skeleton(rig.skeleton);
    const std::vector<KeyframeClip> clips = read_keyframe_clips(mannequin_path("clips"), rig.skeleton);
    REQUIRE(clips.size() >= 20);
    StylizeWorkspace workspace; // one for the whole batch, clips of every length in turn
    std::size_t checked = 0;
    for (const KeyframeClip& k : clips) {
        const Clip clip = build_clip(k.raw, rig.skeleton, 30.0);
        const Stages& stages = k.stages;
        INFO(clip.name);
        for (const auto& [time, weight] : std::vector<std::pair<double, double>>{
                 {1.0, 1.0}, {-1.0, -1.0}, {0.7, -0.4}, {-0.3, 0.8}, {0.5, 0.0}, {0.0, -0.6}}) {
            INFO("time " << time << ", weight " << weight);
            const StylizedClip plain = stylize(clip, rig.skeleton, p, stages, time, weight);
            StylizedClip kept = stylize(clip, rig.skeleton, p, stages, time, weight, {}, workspace);
            CHECK(same_bits(plain, kept));
            workspace.recycle(std::move(kept.clip)); // the next output reuses these frames
            CHECK(same_bits(apply_time(clip, rig.skeleton, p, stages, time, {}, workspace),
                            apply_time(clip, rig.skeleton, p, stages, time)));
            CHECK(same_bits(apply_weight(clip, rig.skeleton, p, stages, weight, {}, workspace),
                            apply_weight(clip, rig.skeleton, p, stages, weight)));
            ++checked;
        }
        const StylizedClip same = stylize(clip, rig.skeleton, p, stages, 0.0, 0.0, {}, workspace);
        CHECK(same.clip.frame_count() == clip.frame_count());
        CHECK(max_pose_difference(same.clip, clip) < 1e-9);
        CHECK(max_pose_difference(stylize(clip, rig.skeleton, p, stages, std::nullopt, std::nullopt).clip, clip) <
              1e-9);
        CHECK(max_pose_difference(apply_time(clip, rig.skeleton, p, stages, 0.0, {}, workspace).clip, clip) < 1e-9);
        CHECK(max_pose_difference(apply_weight(clip, rig.skeleton, p, stages, 0.0, {}, workspace).clip, clip) < 1e-9);
    }
    CHECK(checked == 6 * clips.size());
}

TEST_CASE("reshape bends a spine of any length by the same total angle as a six-joint one", "[operators]") {
    // A straight spine of n joints (pelvis to head, 10 cm apart), all execution: the Horizontal
    // reshape turns the head's frame by 6δθ whatever n (n δθ before the bound, for n > 6).
    const double delta = 0.1;
    const auto head_turn = [&](std::size_t n) {
        Skeleton s;
        s.name = "spine";
        for (std::size_t j = 0; j < n; ++j) {
            Joint joint{j == 0 ? "Hips" : j + 1 == n ? "Head" : "Spine" + std::to_string(j), int(j) - 1, {}, glm::dmat4(1.0)};
            if (j > 0) joint.rest.translation = {0.0, 0.1, 0.0};
            s.joints.push_back(joint);
        }
        PartitionOverride spec;
        spec.source = "test";
        for (const Joint& j : s.joints)
            spec.spine.push_back(j.name);
        const SkeletonPartition partition = partition_skeleton(s, spec);
        Clip clip("still", n, 10, 30.0);
        Stages stages;
        stages.ends = {0.0, 0.0, clip.duration(), clip.duration(), clip.duration()};
        reshape(clip, partition, stages, ReshapeFeature::horizontal, delta);
        const std::vector<glm::dmat4> world = forward_kinematics(s, clip.frame(5));
        const glm::dquat q = glm::normalize(glm::quat_cast(glm::dmat3(world[n - 1])));
        return 2.0 * std::acos(std::min(1.0, std::abs(q.w)));
    };
    CHECK(head_turn(6) == Approx(6.0 * delta));
    CHECK(head_turn(9) == Approx(6.0 * delta));
    CHECK(head_turn(12) == Approx(6.0 * delta));
    CHECK(head_turn(4) == Approx(4.0 * delta)); // a shorter spine keeps the thesis's δθ a bone
}
