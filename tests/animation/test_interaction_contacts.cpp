// Method 2 of thesis §6.2.2 on characters (interaction_contacts.hpp): apply_contact brings two
// characters' joints together at the contact frame (within the IK's tolerance), edits only the
// movers' chains inside their windows (never the root or the legs: feet stay where they were), keeps
// bone lengths, adds no pops, moves the meeting point towards a character that cannot reach, and gets
// as close as it can when nobody can; and transfer_scene plays the library's contacts, recording
// them with the written node names.
#include <smd/animation/interaction_contacts.hpp>
#include <smd/animation/pose.hpp>
#include <smd/animation/scene_transfer.hpp>
#include <smd/animation/segment_extras.hpp>
#include <smd/io.hpp>

#include "transfer_fixture.hpp"
#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <glm/gtc/matrix_transform.hpp>

#include <random>

using namespace smd::animation;
using Catch::Matchers::Contains;

namespace {

using smd::test::mannequin_clips;
using smd::test::segment;

std::size_t joint(const Skeleton& s, const std::string& name) {
    const auto j = s.find(name);
    REQUIRE(j);
    return *j;
}

glm::dmat4 standing(const ActionClipSet& set, glm::dvec3 at, double heading) {
    return glm::translate(glm::dmat4(1.0), at) * glm::rotate(glm::dmat4(1.0), heading, glm::dvec3(0, 1, 0)) *
           to_matrix(set.rig.placement);
}

std::vector<glm::dvec3> world_at(const ContactActor& a, std::size_t frame) {
    std::vector<glm::dmat4> m(a.skeleton->size());
    forward_kinematics(*a.skeleton, a.clip->frame(frame), m, a.placement);
    std::vector<glm::dvec3> out;
    out.reserve(m.size());
    for (const glm::dmat4& x : m)
        out.emplace_back(x[3]);
    return out;
}

std::vector<double> turn_speeds(const ContactActor& a) {
    return smd::test::turn_speeds(*a.skeleton, a.placement, *a.clip);
}

// The largest change of the fastest joint turn (rad/s) from one frame to the next: a pop.
double largest_kink(const std::vector<double>& turn) {
    double kink = 0.0;
    for (std::size_t f = 2; f < turn.size(); ++f)
        kink = std::max(kink, std::abs(turn[f] - turn[f - 1]));
    return kink;
}
double largest_kink(const ContactActor& a) { return largest_kink(turn_speeds(a)); }

struct Pair {
    Clip a, b;
    std::array<ContactActor, 2> actors;
};

// Two mannequins playing `clip`, facing each other `gap` metres apart along Z (b lowered by `drop`).
std::unique_ptr<Pair> facing_pair(const std::string& clip, double gap, double drop = 0.0) {
    const ActionClipSet& set = mannequin_clips();
    auto p = std::make_unique<Pair>();
    p->a = set.clips.at(clip).clip;
    p->b = set.clips.at(clip).clip;
    p->actors[0] = {&set.rig.skeleton, standing(set, {0, 0, 0}, 0.0), &p->a};
    p->actors[1] = {&set.rig.skeleton, standing(set, {0, -drop, gap}, glm::pi<double>()), &p->b};
    return p;
}

} // namespace

TEST_CASE("apply_contact: lips meet at the contact frame, only the chains above the hips move", "[contacts]") {
    const Skeleton& sk = mannequin_clips().rig.skeleton;
    auto pair = facing_pair("Idle", 0.45);
    const Clip before_a = pair->a, before_b = pair->b;
    const double duration = double(pair->a.frame_count() - 1) / pair->a.rate_hz;
    const std::size_t lips = joint(sk, "Lips");
    ContactRequest r;
    r.a = {0, lips, 0.25 * duration, 0.75 * duration};
    r.b = {1, lips, 0.25 * duration, 0.75 * duration};
    r.t = 0.5 * duration;
    const ContactOutcome out = apply_contact(pair->actors, r);
    INFO("before " << out.distance_before << " m, after " << out.distance_after << " m, lambda " << out.lambda);
    CHECK(out.reachable);
    CHECK(out.distance_before > 0.15); // 0.45 m apart, lips 0.1 m in front of each head
    CHECK(out.distance_after < 1e-3);
    CHECK(out.lambda == 0.5); // two mannequins: the mean is within both's reach
    CHECK(out.t == Approx(double(out.frame) / pair->a.rate_hz));
    CHECK(out.chain_a >= 3);
    CHECK(out.chain_b >= 3);

    const std::size_t hips = joint(sk, "Hips");
    const std::size_t f0 = std::size_t(std::lround(0.25 * duration * pair->a.rate_hz));
    const std::size_t f1 = std::size_t(std::lround(0.75 * duration * pair->a.rate_hz));
    for (std::size_t f = 0; f < pair->a.frame_count(); ++f) {
        const std::span<const Transform> now = pair->a.frame(f), was = before_a.frame(f);
        for (std::size_t j = 0; j < sk.size(); ++j) {
            const bool may_move = f > f0 && f < f1; // the window's ends are anchored
            const bool leg = j == hips || sk.joints[j].name.find("Leg") != std::string::npos ||
                             sk.joints[j].name.find("Foot") != std::string::npos ||
                             sk.joints[j].name.find("Toe") != std::string::npos;
            if (!may_move || leg) {
                INFO("frame " << f << ", joint " << sk.joints[j].name);
                CHECK(glm::length(now[j].translation - was[j].translation) < 1e-9);
                CHECK(std::abs(glm::dot(now[j].rotation, was[j].rotation)) == Approx(1.0).margin(1e-6));
            }
        }
    }
    // Bone lengths kept (world distances between every joint and its parent).
    const std::vector<glm::dvec3> w = world_at(pair->actors[0], out.frame);
    const ContactActor rest{&sk, pair->actors[0].placement, const_cast<Clip*>(&before_a)};
    const std::vector<glm::dvec3> w0 = world_at(rest, out.frame);
    for (std::size_t j = 0; j < sk.size(); ++j)
        if (const int p = sk.joints[j].parent; p >= 0)
            CHECK(glm::length(w[j] - w[std::size_t(p)]) == Approx(glm::length(w0[j] - w0[std::size_t(p)])).margin(1e-6));
    // No pops: the change of the fastest joint turn between frames stays within 1 rad/s of the clip's.
    const ContactActor original{&sk, pair->actors[0].placement, const_cast<Clip*>(&before_a)};
    CHECK(largest_kink(pair->actors[0]) <= 1.5 * largest_kink(original) + 1.0);
    (void)before_b;
}

TEST_CASE("apply_contact: a one-sided target leaves the other character untouched", "[contacts]") {
    const Skeleton& sk = mannequin_clips().rig.skeleton;
    auto pair = facing_pair("Idle", 0.75);
    const Clip before_b = pair->b;
    const double duration = double(pair->a.frame_count() - 1) / pair->a.rate_hz;
    ContactRequest r;
    r.a = {0, joint(sk, "RightPalm"), 0.0, duration};
    r.b = {1, joint(sk, "LeftCheek"), 0.0, duration};
    r.t = 0.4 * duration;
    r.lambda = 1.0; // the palm goes to the cheek
    const ContactOutcome out = apply_contact(pair->actors, r);
    CHECK(out.reachable);
    CHECK(out.lambda == 1.0);
    CHECK(out.distance_after < 1e-3);
    CHECK(out.chain_b == 0);
    for (std::size_t k = 0; k < before_b.frames().size(); ++k)
        CHECK(pair->b.frames()[k].rotation == before_b.frames()[k].rotation);
    // The cheek is where it was: the palm came to it.
    const std::vector<glm::dvec3> wb = world_at(pair->actors[1], out.frame);
    const std::vector<glm::dvec3> wa = world_at(pair->actors[0], out.frame);
    CHECK(glm::length(wa[r.a.joint] - wb[r.b.joint]) < 1e-3);
}

TEST_CASE("apply_contact: the meeting point moves towards a character that cannot reach", "[contacts]") {
    const Skeleton& sk = mannequin_clips().rig.skeleton;
    // b stands 0.35 m lower: its lips cannot rise to the mean, a's can come down to b's.
    auto pair = facing_pair("Idle", 0.45, 0.35);
    const double duration = double(pair->a.frame_count() - 1) / pair->a.rate_hz;
    const std::size_t lips = joint(sk, "Lips");
    ContactRequest r;
    r.a = {0, lips, 0.0, duration};
    r.b = {1, lips, 0.0, duration};
    r.t = 0.5 * duration;
    const ContactOutcome out = apply_contact(pair->actors, r);
    INFO("lambda " << out.lambda << ", after " << out.distance_after);
    CHECK(out.reachable);
    CHECK(out.lambda > 0.5); // towards b's lips: a does more of the work
    CHECK(out.distance_after < 1e-3);
}

TEST_CASE("apply_contact: out of everyone's reach they get as close as they can", "[contacts]") {
    const Skeleton& sk = mannequin_clips().rig.skeleton;
    auto pair = facing_pair("Idle", 4.0);
    const double duration = double(pair->a.frame_count() - 1) / pair->a.rate_hz;
    ContactRequest r;
    r.a = {0, joint(sk, "RightPalm"), 0.0, duration};
    r.b = {1, joint(sk, "LeftCheek"), 0.0, duration};
    r.t = 0.5 * duration;
    const ContactOutcome out = apply_contact(pair->actors, r);
    CHECK_FALSE(out.reachable);
    CHECK(out.distance_after < out.distance_before - 0.3);
    for (const Transform& x : pair->a.frames())
        CHECK(std::isfinite(x.rotation.w));
}

TEST_CASE("apply_contact refuses what it cannot edit", "[contacts]") {
    const Skeleton& sk = mannequin_clips().rig.skeleton;
    auto pair = facing_pair("Idle", 0.5);
    ContactRequest r;
    r.a = {0, joint(sk, "Lips"), 0.0, 1.0};
    r.b = {0, joint(sk, "Lips"), 0.0, 1.0};
    CHECK_THAT(smd::test::error_of([&] { apply_contact(pair->actors, r); }), Contains("two different characters"));
    r.b = {1, sk.size(), 0.0, 1.0};
    CHECK_THAT(smd::test::error_of([&] { apply_contact(pair->actors, r); }), Contains("not in the character's skeleton"));
    r.b = {1, joint(sk, "Lips"), 0.0, 1.0};
    r.t = 1e3;
    CHECK_THAT(smd::test::error_of([&] { apply_contact(pair->actors, r); }), Contains("outside the scene"));
    r.t = 0.5;
    r.b.actor = 7;
    CHECK_THAT(smd::test::error_of([&] { apply_contact(pair->actors, r); }), Contains("no character 7"));
}

namespace {

// A prop at `at`, still for `still` s, then walking `walk` m along `dir` in 1.5 s, then still to `end` s; 60 Hz.
smd::Track approacher(const std::string& id, glm::dvec3 at, glm::dvec3 dir, double walk, double still, double end) {
    smd::Track t;
    t.id = id;
    const int n = int(end * 60.0);
    for (int i = 0; i <= n; ++i) {
        const double time = i / 60.0;
        const double u = std::clamp((time - still) / 1.5, 0.0, 1.0);
        const double s = u * u * (3.0 - 2.0 * u);
        t.samples.push_back({time, at + dir * (walk * s) + glm::dvec3(0, 1.0, 0), glm::dquat(1, 0, 0, 0)});
    }
    return t;
}

std::size_t sample_at(double time) { return std::size_t(std::lround(time * 60.0)); }

} // namespace

TEST_CASE("transfer_scene holds a Kiss's and a Slap's contacts on random two-character scenes, without pops",
          "[contacts][scene]") {
    const ActionClipSet& set = mannequin_clips();
    const smd::Library library = smd::read_library(smd::test::default_library_path());
    std::mt19937_64 rng(19);
    // Gaps as tests/tools/interaction_scenes.py performs them close: 0.35–0.6 m for a Kiss, 0.6–1 m
    // for a Slap (props' distance; closer Slaps fold the arm and swing it faster).
    std::uniform_real_distribution<double> unit(0.0, 1.0), heading(0.0, 6.283), wait(0.5, 1.2);
    int apart = 0; // scenes whose joints were apart before the adaptation
    for (int trial = 0; trial < 6; ++trial) {
        const bool kiss = trial % 2 == 0;
        const double g = kiss ? 0.35 + 0.25 * unit(rng) : 0.6 + 0.4 * unit(rng);
        const double h = heading(rng);
        const glm::dvec3 axis(std::sin(h), 0.0, std::cos(h));
        const double start = wait(rng), end = start + 1.5 + 4.0;
        smd::Take take;
        take.rate_hz = 60.0;
        take.tracks = {approacher("left", -axis * (g / 2 + 1.0), axis, 1.0, start, end),
                       approacher("right", axis * (g / 2 + 1.0), -axis, 1.0, start, end)};
        for (smd::Track& t : take.tracks) { // props face their partner
            const glm::dvec3 to = (t.id == "left" ? axis : -axis);
            const glm::dquat q = glm::angleAxis(std::atan2(to.x, to.z), glm::dvec3(0, 1, 0));
            for (smd::Sample& s : t.samples)
                s.q = q;
        }
        const double t_walked = start + 1.6, t_part = t_walked + 0.6, t_after = t_part + 1.8;
        smd::ActionList actions;
        for (const smd::Track& t : take.tracks) {
            const bool first = t.id == "left";
            const std::string part = kiss ? "Kiss" : first ? "Slap" : "Slapped";
            actions.tracks.push_back(
                {t.id,
                 {segment("Idle", 0, sample_at(start), t), segment("Walk", sample_at(start) + 1, sample_at(t_walked), t),
                  segment("Idle", sample_at(t_walked) + 1, sample_at(t_part), t),
                  segment(part, sample_at(t_part) + 1, sample_at(t_after), t),
                  segment("Idle", sample_at(t_after) + 1, t.samples.size() - 1, t)},
                 {}});
        }
        actions.interactions.push_back({kiss ? "Kiss" : "Slap", {"left", "right"}, t_part, t_after});
        SceneParams params;
        params.take_name = "pair.smd.json";
        params.actions_source = "pair.actions.json";
        params.interactions = library.interactions;
        const Scene with = transfer_scene(take, actions, set, Ground::plane(), params);
        params.interaction_method = InteractionMethod::synchronized;
        const Scene without = transfer_scene(take, actions, set, Ground::plane(), params);

        INFO("trial " << trial << (kiss ? " Kiss" : " Slap") << ", gap " << g << " m");
        for (const std::string& w : with.warnings)
            UNSCOPED_INFO("warning: " << w);
        const std::vector<InteractionRecord> played = read_interaction_extras(with.gltf.scene_extras_json, "", "");
        REQUIRE(played.size() == 1);
        CHECK(played[0].method == "contacts");
        REQUIRE(played[0].contacts.size() == 1);
        const ContactRecord& c = played[0].contacts[0];
        CHECK(c.a == (kiss ? "left_Lips" : "left_RightPalm")); // names as written: shared joint names prefixed
        CHECK(c.b == (kiss ? "right_Lips" : "right_LeftCheek"));
        CHECK(c.t >= played[0].t0);
        CHECK(c.t <= played[0].t1);
        CHECK(read_interaction_extras(without.gltf.scene_extras_json, "", "")[0].method == "synchronized");

        // The two joints meet at the contact time, in the written characters.
        const std::vector<std::vector<std::string>> names = written_joint_names(with.gltf);
        std::vector<ContactActor> actors;
        std::vector<ContactActor> plain;
        for (std::size_t k = 0; k < 2; ++k) {
            auto& ch = const_cast<GltfOutputCharacter&>(with.gltf.characters[k]);
            actors.push_back({&ch.skeleton, to_matrix(ch.placement), &ch.animations[0].clip});
            auto& ch0 = const_cast<GltfOutputCharacter&>(without.gltf.characters[k]);
            plain.push_back({&ch0.skeleton, to_matrix(ch0.placement), &ch0.animations[0].clip});
        }
        auto index = [&](std::size_t k, const std::string& node) {
            const auto it = std::find(names[k].begin(), names[k].end(), node);
            REQUIRE(it != names[k].end());
            return std::size_t(it - names[k].begin());
        };
        const std::size_t frame = std::size_t(std::lround(c.t * actors[0].clip->rate_hz));
        CHECK(glm::length(world_at(actors[0], frame)[index(0, c.a)] - world_at(actors[1], frame)[index(1, c.b)]) <
              0.005);
        apart += glm::length(world_at(plain[0], frame)[index(0, c.a)] - world_at(plain[1], frame)[index(1, c.b)]) > 0.05;
        // No pops (the transfer's bound, test_transfer.cpp): across every transition window of the
        // adapted characters, no joint turns much faster than in the two segments around it; and the
        // adaptation adds no kink: frame-to-frame changes of turn speed stay those of the clips.
        for (std::size_t k = 0; k < 2; ++k) {
            const std::vector<SegmentRecord> segments =
                read_segments_extras(with.gltf.characters[k].animations[0].extras_json, "", "");
            const double rate = actors[k].clip->rate_hz;
            const std::vector<double> turn = turn_speeds(actors[k]), turn0 = turn_speeds(plain[k]);
            for (std::size_t s = 0; s + 1 < segments.size(); ++s) {
                const smd::test::BoundaryTurn x = smd::test::boundary_turn(turn, rate, segments[s], segments[s + 1]);
                const smd::test::BoundaryTurn x0 = smd::test::boundary_turn(turn0, rate, segments[s], segments[s + 1]);
                INFO("character " << k << ", " << segments[s].action << " -> " << segments[s + 1].action << " at "
                                  << segments[s].t1 << " s: " << x.inside << " rad/s inside, " << x.around
                                  << " around (unadapted " << x0.inside << ", " << x0.around << ")");
                CHECK(x.inside <= 1.5 * x.around + 1.0);
            }
            const double kink = largest_kink(turn), kink0 = largest_kink(turn0);
            INFO("character " << k << ": largest change of turn speed between frames " << kink << " rad/s, unadapted "
                              << kink0);
            CHECK(kink <= 1.5 * kink0 + 1.0);
        }
    }
    CHECK(apart >= 3);
}
