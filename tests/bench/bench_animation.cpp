// Animation speed (issue targets): sampling a 43-joint clip (poses per second, with and without
// forward kinematics), and the combined Time + Weight Laban modifiers (§5.4.3) on a 2 s, 43-joint
// clip at 30 fps, target < 1 ms (BM_StylizeTimeWeight, in ms). The skeleton is a humanoid with fingers (43 joints, Mixamo-like names so
// that the partition finds its spine), keyed every 0.1 s with random rotations.
#include <smd/animation/clip.hpp>
#include <smd/animation/contact_deform.hpp>
#include <smd/animation/interaction_contacts.hpp>
#include <smd/animation/laban_modifiers.hpp>
#include <smd/animation/partition.hpp>
#include <smd/animation/pose.hpp>

#include <benchmark/benchmark.h>
#include <glm/gtc/quaternion.hpp>

#include <array>
#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace {

using namespace smd::animation;

Skeleton skeleton43() {
    Skeleton s;
    s.name = "bench";
    const auto add = [&](const std::string& name, int parent, glm::dvec3 t) {
        Joint j;
        j.name = name;
        j.parent = parent;
        j.rest.translation = t;
        s.joints.push_back(j);
        return static_cast<int>(s.joints.size() - 1);
    };
    const int hips = add("Hips", -1, {0, 0.95, 0});
    const int spine = add("Spine", hips, {0, 0.1, 0});
    const int spine1 = add("Spine1", spine, {0, 0.12, 0});
    const int chest = add("Spine2", spine1, {0, 0.12, 0});
    const int neck = add("Neck", chest, {0, 0.12, 0});
    add("Head", neck, {0, 0.1, 0});
    for (const char* side : {"Left", "Right"}) {
        const double x = std::string(side) == "Left" ? 1.0 : -1.0;
        const int shoulder = add(std::string(side) + "Shoulder", chest, {0.08 * x, 0.1, 0});
        const int arm = add(std::string(side) + "Arm", shoulder, {0.12 * x, 0, 0});
        const int fore = add(std::string(side) + "ForeArm", arm, {0.27 * x, 0, 0});
        const int hand = add(std::string(side) + "Hand", fore, {0.25 * x, 0, 0});
        for (int finger = 0; finger < 4; ++finger) {
            int parent = hand;
            for (int k = 0; k < 2; ++k)
                parent = add(std::string(side) + "Finger" + std::to_string(finger) + "_" + std::to_string(k), parent,
                             {0.04 * x, 0, 0.02 * (finger - 1.5)});
        }
        const int up = add(std::string(side) + "UpLeg", hips, {0.1 * x, -0.05, 0});
        const int leg = add(std::string(side) + "Leg", up, {0, -0.42, 0});
        add(std::string(side) + "Foot", leg, {0, -0.42, 0.02});
    }
    s.joints.resize(43, s.joints.back()); // pad to 43 with toe-like leaves of the last foot
    for (std::size_t j = 36; j < 43; ++j) {
        s.joints[j].name = "Extra" + std::to_string(j);
        s.joints[j].parent = static_cast<int>(j - 1);
        s.joints[j].rest.translation = {0, 0, 0.02};
    }
    s.validate();
    return s;
}

Clip clip43(const Skeleton& s, double duration) {
    std::mt19937_64 rng(43);
    std::normal_distribution<double> angle(0.0, 0.3);
    RawClip raw;
    raw.name = "bench";
    for (std::size_t j = 0; j < s.size(); ++j) {
        RawJointTrack track;
        track.joint = j;
        for (double t = 0.0; t <= duration + 1e-9; t += 0.1) {
            track.rotation.times.push_back(t);
            track.rotation.values.push_back(glm::normalize(glm::dquat(1.0, angle(rng), angle(rng), angle(rng))));
        }
        if (j == 0) {
            track.translation.times = track.rotation.times;
            for (double t : track.translation.times)
                track.translation.values.emplace_back(0.0, 0.95 - 0.05 * t, 0.3 * t);
        }
        raw.tracks.push_back(std::move(track));
    }
    return build_clip(raw, s, 30.0);
}

void BM_SamplePose43(benchmark::State& state) {
    const Skeleton s = skeleton43();
    const Clip clip = clip43(s, 2.0);
    std::vector<Transform> pose(s.size());
    double t = 0.0;
    for (auto _ : state) {
        sample(clip, t, pose);
        benchmark::DoNotOptimize(pose.data());
        t += 0.0137;
        if (t > clip.duration()) t = 0.0;
    }
    state.SetItemsProcessed(state.iterations()); // poses
    state.counters["joints"] = static_cast<double>(s.size());
}
BENCHMARK(BM_SamplePose43);

void BM_SamplePoseAndFk43(benchmark::State& state) {
    const Skeleton s = skeleton43();
    const Clip clip = clip43(s, 2.0);
    std::vector<Transform> pose(s.size());
    std::vector<glm::dmat4> world(s.size());
    double t = 0.0;
    for (auto _ : state) {
        sample(clip, t, pose);
        forward_kinematics(s, pose, world);
        benchmark::DoNotOptimize(world.data());
        t += 0.0137;
        if (t > clip.duration()) t = 0.0;
    }
    state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SamplePoseAndFk43);

// The combined Time + Weight call (Time 0.8, Weight 0.7: the output has 62 frames), with and without
// contact IK, through the plain stylize() (each call allocates its output) and through a
// StylizeWorkspace that the output is handed back to, as a batch would (nothing allocated).
void BM_StylizeTimeWeight(benchmark::State& state) {
    const Skeleton s = skeleton43();
    const Clip clip = clip43(s, 2.0);
    const SkeletonPartition p = partition_skeleton(s);
    const Stages stages{{0.3, 0.7, 1.2, 1.6, clip.duration()}};
    StylizeParams params;
    params.preserve_contacts = state.range(0) != 0;
    const bool workspace = state.range(1) != 0;
    StylizeWorkspace ws;
    for (auto _ : state) {
        if (workspace) {
            StylizedClip out = stylize(clip, s, p, stages, 0.8, 0.7, params, ws);
            benchmark::DoNotOptimize(out.clip.frames().data());
            ws.recycle(std::move(out.clip));
        } else {
            StylizedClip out = stylize(clip, s, p, stages, 0.8, 0.7, params);
            benchmark::DoNotOptimize(out.clip.frames().data());
        }
    }
    state.counters["frames"] = static_cast<double>(clip.frame_count());
    state.counters["out_frames"] =
        static_cast<double>(stylize(clip, s, p, stages, 0.8, 0.7, params).clip.frame_count());
}
BENCHMARK(BM_StylizeTimeWeight)
    ->ArgsProduct({{0, 1}, {0, 1}})
    ->ArgNames({"contacts", "workspace"})
    ->Unit(benchmark::kMillisecond);

// The same through the two modifiers called one after the other (the clip passed by value).
void BM_ApplyTimeThenWeight(benchmark::State& state) {
    const Skeleton s = skeleton43();
    const Clip clip = clip43(s, 2.0);
    const SkeletonPartition p = partition_skeleton(s);
    const Stages stages{{0.3, 0.7, 1.2, 1.6, clip.duration()}};
    const StylizeParams params;
    for (auto _ : state) {
        StylizedClip timed = apply_time(clip, s, p, stages, 0.8, params);
        StylizedClip out = apply_weight(std::move(timed.clip), s, p, timed.stages, 0.7, params);
        benchmark::DoNotOptimize(out.clip.frames().data());
    }
}
BENCHMARK(BM_ApplyTimeThenWeight)->Unit(benchmark::kMillisecond);

} // namespace

// Contact deformation (thesis §6.2.2, eq. 6.7) of a 61-frame hand swing pulled 8 cm onto a cheek:
// damped Gauss–Newton with a sparse solve against the thesis's fixed-step gradient descent at its
// largest stable step. Counters: iterations, the cost reached and the contact error (m).
namespace {
std::vector<glm::dvec3> hand_swing() {
    std::vector<glm::dvec3> p;
    for (int i = 0; i <= 60; ++i) {
        const double a = -1.2 + 2.4 * i / 60.0;
        p.emplace_back(0.6 * std::sin(a), 1.4 + 0.1 * std::sin(2.0 * a), 0.6 * std::cos(a) - 0.3);
    }
    return p;
}

void report(benchmark::State& state, const smd::animation::ContactDeformResult& r) {
    state.counters["iterations"] = static_cast<double>(r.iterations);
    state.counters["cost"] = r.cost;
    state.counters["contact_m"] = r.contact_error;
}
} // namespace

void BM_ContactDeformGaussNewton(benchmark::State& state) {
    const std::vector<glm::dvec3> p = hand_swing();
    const std::vector<smd::animation::ContactTarget> contact = {{36, p[36] + glm::dvec3(0.03, 0.05, 0.06)}};
    smd::animation::ContactDeformResult r;
    for (auto _ : state) {
        r = smd::animation::deform_to_contacts(p, contact);
        benchmark::DoNotOptimize(r.points.data());
    }
    report(state, r);
}
BENCHMARK(BM_ContactDeformGaussNewton)->Unit(benchmark::kMillisecond);

void BM_ContactDeformDescent(benchmark::State& state) {
    const std::vector<glm::dvec3> p = hand_swing();
    const std::vector<smd::animation::ContactTarget> contact = {{36, p[36] + glm::dvec3(0.03, 0.05, 0.06)}};
    smd::animation::ContactDeformParams params;
    params.max_iterations = static_cast<std::size_t>(state.range(0));
    params.step = 0.002;
    smd::animation::ContactDeformResult r;
    for (auto _ : state) {
        r = smd::animation::deform_to_contacts_descent(p, contact, params);
        benchmark::DoNotOptimize(r.points.data());
    }
    report(state, r);
}
BENCHMARK(BM_ContactDeformDescent)->Arg(200)->Arg(2000)->Unit(benchmark::kMillisecond);

// A contact held between two characters (thesis §6.2.2 method 2, apply_contact): two spines of
// seven joints (hips to lips) 0.45 m apart, facing, swaying over a 3 s clip at 30 fps; the lips meet
// at 1.5 s, each mover's path over its 3 s window deformed and followed by FABRIK frame by frame.
// Counter: the distance left at the contact (m).
namespace {
smd::animation::Skeleton spine_skeleton() {
    smd::animation::Skeleton s;
    const char* names[] = {"Hips", "Spine", "Spine1", "Spine2", "Neck", "Head", "Lips"};
    const double up[] = {0.98, 0.10, 0.12, 0.13, 0.15, 0.10, 0.03};
    for (int j = 0; j < 7; ++j) {
        smd::animation::Joint joint;
        joint.name = names[j];
        joint.parent = j - 1;
        joint.rest.translation = glm::dvec3(0.0, up[j], j == 6 ? 0.105 : 0.0);
        s.joints.push_back(joint);
    }
    return s;
}
} // namespace

void BM_ApplyContact(benchmark::State& state) {
    const smd::animation::Skeleton skeleton = spine_skeleton();
    smd::animation::Clip sway("sway", skeleton.size(), 91, 30.0);
    for (std::size_t f = 0; f < sway.frame_count(); ++f)
        for (std::size_t j = 0; j < skeleton.size(); ++j) {
            smd::animation::Transform t = skeleton.joints[j].rest;
            if (j > 0 && j < 6) t.rotation = glm::angleAxis(0.05 * std::sin(0.2 * double(f)), glm::dvec3(1, 0, 0));
            sway.frame(f)[j] = t;
        }
    const glm::dmat4 face_back =
        glm::dmat4(glm::dmat3(-1, 0, 0, 0, 1, 0, 0, 0, -1)) * glm::dmat4(1.0);
    glm::dmat4 b_place = face_back;
    b_place[3] = glm::dvec4(0.0, 0.0, 0.45, 1.0);
    smd::animation::ContactOutcome out;
    for (auto _ : state) {
        state.PauseTiming();
        smd::animation::Clip a = sway, b = sway;
        const std::array<smd::animation::ContactActor, 2> actors{
            smd::animation::ContactActor{&skeleton, glm::dmat4(1.0), &a},
            smd::animation::ContactActor{&skeleton, b_place, &b}};
        smd::animation::ContactRequest r;
        r.a = {0, 6, 0.0, 3.0};
        r.b = {1, 6, 0.0, 3.0};
        r.t = 1.5;
        state.ResumeTiming();
        out = smd::animation::apply_contact(actors, r);
        benchmark::DoNotOptimize(a.frames().data());
    }
    state.counters["distance_m"] = out.distance_after;
}
BENCHMARK(BM_ApplyContact)->Unit(benchmark::kMillisecond);
