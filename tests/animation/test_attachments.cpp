// Rigs stay whole (attachments.hpp, issue 21): a game-style rig — the mannequin under a new root
// joint, with IK foot targets under that root beside the body (their clips baking them onto the
// feet, as RobotExpressive's and the Quaternius characters' do) and a pole target swinging on its own —
// has its IK feet found attached to the feet and not the pole; every output of the sequence
// transfer (root motion, in-place offsets, stride cuts, transitions, Laban Time and Weight) keeps
// them on the feet; and the body moves exactly as the mannequin's own does.
#include <smd/animation/attachments.hpp>
#include <smd/animation/laban_modifiers.hpp>
#include <smd/animation/pose.hpp>
#include <smd/animation/sequence_transfer.hpp>

#include "transfer_fixture.hpp"

#include <catch2/catch.hpp>

#include <glm/gtc/quaternion.hpp>

#include <cmath>
#include <random>

using namespace smd::animation;

namespace {

struct GameRig {
    SequenceCharacter rig;
    std::map<std::string, ActionClip> clips;
    std::size_t ik_left = 0, ik_right = 0, pole = 0, left_foot = 0, right_foot = 0;
};

// The mannequin's skeleton shifted under "Root"; "IK_Foot.L", "IK_Foot.R" and "Pole" under Root.
// Every clip gets Root at rest, the IK feet at the feet's positions and rotations in Root's frame,
// the pole swinging 0.4 m sideways about its rest.
GameRig game_rig() {
    const ActionClipSet& set = smd::test::mannequin_clips();
    const Skeleton& body = set.rig.skeleton;
    GameRig g;
    Skeleton& s = g.rig.skeleton;
    s.name = "game rig";
    s.joints.push_back({"Root", -1, Transform{}, glm::dmat4(1.0)});
    for (const Joint& j : body.joints)
        s.joints.push_back({j.name, j.parent < 0 ? 0 : j.parent + 1, j.rest, glm::dmat4(1.0)});
    const auto find = [&](const char* name) {
        const auto j = s.find(name);
        REQUIRE(j);
        return *j;
    };
    g.left_foot = find("LeftFoot");
    g.right_foot = find("RightFoot");
    const std::size_t n = body.size() + 1;
    g.ik_left = n;
    g.ik_right = n + 1;
    g.pole = n + 2;
    Transform pole_rest;
    pole_rest.translation = glm::dvec3(0.1, 0.5, 0.4);
    s.joints.push_back({"IK_Foot.L", 0, Transform{}, glm::dmat4(1.0)});
    s.joints.push_back({"IK_Foot.R", 0, Transform{}, glm::dmat4(1.0)});
    s.joints.push_back({"Pole", 0, pole_rest, glm::dmat4(1.0)});
    s.validate();
    compute_inverse_bind_matrices(s);
    g.rig.partition = partition_skeleton(s);
    g.rig.placement = set.rig.placement;

    std::vector<Clip> own;
    std::vector<glm::dmat4> world(s.size());
    for (const auto& [name, c] : set.clips) {
        ActionClip a = c;
        a.clip = Clip(c.clip.name, s.size(), c.clip.frame_count(), c.clip.rate_hz);
        for (std::size_t f = 0; f < c.clip.frame_count(); ++f) {
            std::span<Transform> frame = a.clip.frame(f);
            frame[0] = Transform{};
            std::copy(c.clip.frame(f).begin(), c.clip.frame(f).end(), frame.begin() + 1);
            frame[g.pole] = pole_rest; // swinging on its own, near no joint
            frame[g.pole].translation.x += 0.4 * std::sin(6.283 * double(f) / double(c.clip.frame_count()));
            forward_kinematics(s, frame, world);
            for (const auto& [ik, foot] : {std::pair{g.ik_left, g.left_foot}, std::pair{g.ik_right, g.right_foot}}) {
                frame[ik].translation = glm::dvec3(world[foot][3]);
                frame[ik].rotation = glm::normalize(glm::quat_cast(glm::dmat3(world[foot])));
            }
        }
        own.push_back(a.clip);
        g.clips.emplace(name, std::move(a));
    }
    g.rig.partition.attachments = find_attachments(s, g.rig.partition, own, to_matrix(g.rig.placement));
    return g;
}

// A wandering 90 Hz track of random actions with random efforts (as test_transfer.cpp's no-pop test).
std::pair<smd::Track, std::vector<smd::ActionSegment>> random_take(std::mt19937_64& rng,
                                                                 const std::vector<std::string>& names) {
    std::uniform_int_distribution<std::size_t> pick(0, names.size() - 1), length(60, 200);
    std::uniform_real_distribution<double> effort(-1.0, 1.0);
    std::vector<std::pair<std::string, std::pair<std::size_t, std::size_t>>> plan;
    smd::Track track;
    track.id = "hand";
    glm::dvec3 at(0, 1, 0);
    for (int k = 0; k < 6; ++k) {
        const std::size_t n = length(rng), first = track.samples.size();
        const double turn = effort(rng) * 2.0;
        for (std::size_t i = 1; i <= n; ++i) {
            at += 0.01 * glm::dvec3(std::sin(turn), 0.0, std::cos(turn));
            track.samples.push_back({double(track.samples.size()) / 90.0, at, glm::dquat(1, 0, 0, 0)});
        }
        plan.push_back({names[pick(rng)], {first, track.samples.size() - 1}});
    }
    std::vector<smd::ActionSegment> actions;
    actions.reserve(plan.size());
    for (const auto& [name, range] : plan) {
        actions.push_back(smd::test::segment(name, range.first, range.second, track));
        smd::Effort e;
        e.time = effort(rng);
        e.weight = effort(rng);
        actions.back().effort = e;
    }
    return {track, actions};
}

} // namespace

TEST_CASE("attachments: a root-level IK foot is found on its foot, a pole target swinging on its own is not", "[attachments]") {
    const GameRig g = game_rig();
    const std::vector<Attachment>& a = g.rig.partition.attachments;
    REQUIRE(a.size() == 2);
    CHECK(a[0].joint == g.ik_left);
    CHECK(a[1].joint == g.ik_right);
    // On the foot itself, or on a joint the foot is rigid with (a toe).
    for (const Attachment& x : a) {
        INFO(g.rig.skeleton.joints[x.joint].name << " on " << g.rig.skeleton.joints[x.anchor].name << ", spread "
                                                  << x.spread);
        CHECK(x.spread < 1e-9);
        const std::size_t foot = x.joint == g.ik_left ? g.left_foot : g.right_foot;
        CHECK((x.anchor == foot || g.rig.skeleton.joints[x.anchor].parent == int(foot)));
    }
    CHECK(rest_height(g.rig.skeleton, to_matrix(g.rig.placement)) > 1.0);
    // No clip, no attachment; no helper, no attachment.
    CHECK(find_attachments(g.rig.skeleton, g.rig.partition, {}, glm::dmat4(1.0)).empty());
    const ActionClipSet& set = smd::test::mannequin_clips();
    std::vector<Clip> own;
    own.reserve(set.clips.size());
    for (const auto& [name, c] : set.clips)
        own.push_back(c.clip);
    CHECK(find_attachments(set.rig.skeleton, set.rig.partition, own, glm::dmat4(1.0)).empty());
}

TEST_CASE("attachments: every sequence transfer output keeps the IK feet on the feet, the body moving as the "
          "mannequin's",
          "[attachments][transfer]") {
    const GameRig g = game_rig();
    const ActionClipSet& set = smd::test::mannequin_clips();
    std::vector<std::string> names;
    for (const auto& [name, clip] : set.clips)
        if (name != "Kiss" && name != "Slap" && name != "Slapped") names.push_back(name);
    std::mt19937_64 rng(21);
    const double height = rest_height(g.rig.skeleton, to_matrix(g.rig.placement));
    SequenceCharacter loose = g.rig;
    loose.partition.attachments.clear();
    double worst_loose = 0.0;
    for (int trial = 0; trial < 4; ++trial) {
        const auto [track, actions] = random_take(rng, names);
        SequenceParams params;
        const Sequence mannequin = transfer_sequence(track, actions, set.clips, set.rig, Ground::plane(), params);
        const Sequence game = transfer_sequence(track, actions, g.clips, g.rig, Ground::plane(), params);
        const Sequence free = transfer_sequence(track, actions, g.clips, loose, Ground::plane(), params);
        std::string played;
        for (const smd::ActionSegment& s : actions)
            played += s.action + " ";
        INFO("trial " << trial << ": " << played);
        REQUIRE(game.clip.frame_count() == mannequin.clip.frame_count());
        // The IK feet stay on the feet, to rounding.
        for (const double e : attachment_errors(g.rig.skeleton, g.rig.partition.attachments, game.clip,
                                                to_matrix(g.rig.placement)))
            CHECK(e < 1e-9 * height);
        for (const double e : attachment_errors(g.rig.skeleton, g.rig.partition.attachments, free.clip,
                                                to_matrix(g.rig.placement)))
            worst_loose = std::max(worst_loose, e / height);
        // The body moves as the mannequin's: root motion on Root instead of the hips changes nothing.
        std::vector<glm::dmat4> a(set.rig.skeleton.size()), b(g.rig.skeleton.size());
        double worst = 0.0;
        for (std::size_t f = 0; f < game.clip.frame_count(); ++f) {
            forward_kinematics(set.rig.skeleton, mannequin.clip.frame(f), a, to_matrix(set.rig.placement));
            forward_kinematics(g.rig.skeleton, game.clip.frame(f), b, to_matrix(g.rig.placement));
            for (std::size_t j = 0; j < a.size(); ++j)
                worst = std::max(worst, glm::length(glm::dvec3(a[j][3]) - glm::dvec3(b[j + 1][3])));
        }
        CHECK(worst < 1e-9);
    }
    // Left to themselves, the Laban reshape, the stride cuts and the transitions pull the feet off.
    INFO("unattached IK feet drift up to " << worst_loose * 100.0 << " % of the height");
    CHECK(worst_loose > 0.01);
}

TEST_CASE("attachments: stylize keeps the IK feet on the reshaped body", "[attachments][laban]") {
    const GameRig g = game_rig();
    const double height = rest_height(g.rig.skeleton, to_matrix(g.rig.placement));
    for (const char* name : {"Stomp", "Walk", "Punch"}) {
        const ActionClip& c = g.clips.at(name);
        for (const double weight : {-1.0, 1.0}) {
            INFO(name << ", Weight " << weight);
            StylizeParams params;
            params.weight_scale = ScaleMode::full;
            const StylizedClip out = stylize(c.clip, g.rig.skeleton, g.rig.partition, c.stages, 0.8, weight, params);
            for (const double e : attachment_errors(g.rig.skeleton, g.rig.partition.attachments, out.clip,
                                                    to_matrix(g.rig.placement)))
                CHECK(e < 1e-9 * height);
            SkeletonPartition loose = g.rig.partition;
            loose.attachments.clear();
            const StylizedClip free = stylize(c.clip, g.rig.skeleton, loose, c.stages, 0.8, weight, params);
            double moved = 0.0;
            for (const double e : attachment_errors(g.rig.skeleton, g.rig.partition.attachments, free.clip,
                                                    to_matrix(g.rig.placement)))
                moved = std::max(moved, e);
            UNSCOPED_INFO(name << " Weight " << weight << ": unattached feet off by " << moved / height * 100.0 << " %");
        }
    }
}
