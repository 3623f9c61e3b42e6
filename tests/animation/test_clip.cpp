// Clip model: glTF interpolation semantics, uniform resampling, pose sampling and FK.

#include <smd/animation/clip.hpp>
#include <smd/animation/pose.hpp>
#include <smd/error.hpp>

#include <catch2/catch.hpp>
#include <glm/gtc/quaternion.hpp>

#include <random>

using namespace smd::animation;

namespace {
Skeleton two_joint_skeleton() {
    Skeleton s;
    s.name = "arm";
    s.joints.push_back({"root", -1, {}, glm::dmat4(1.0)});
    Joint child{"tip", 0, {}, glm::dmat4(1.0)};
    child.rest.translation = {0, 1, 0};
    s.joints.push_back(child);
    return s;
}
glm::dquat axis_angle(double angle, glm::dvec3 axis) { return glm::angleAxis(angle, glm::normalize(axis)); }
} // namespace

TEST_CASE("linear, step and cubic channels follow the glTF definitions", "[clip]") {
    KeyChannel<glm::dvec3> c;
    c.times = {0.0, 1.0, 3.0};
    c.values = {{0, 0, 0}, {1, 2, 3}, {3, 2, 1}};
    CHECK(evaluate(c, -1.0) == glm::dvec3(0, 0, 0));
    CHECK(evaluate(c, 0.5).y == Approx(1.0));
    CHECK(evaluate(c, 2.0).x == Approx(2.0));
    CHECK(evaluate(c, 9.0) == glm::dvec3(3, 2, 1));
    c.interpolation = Interpolation::step;
    CHECK(evaluate(c, 0.99) == glm::dvec3(0, 0, 0));
    CHECK(evaluate(c, 1.0) == glm::dvec3(1, 2, 3));

    // Cubic with tangents equal to the secant slope reproduces a straight line exactly.
    KeyChannel<glm::dvec3> h;
    h.interpolation = Interpolation::cubic_spline;
    h.times = {0.0, 2.0};
    const glm::dvec3 slope{0.5, 1.0, -1.0};
    h.values = {slope, {0, 0, 0}, slope, slope, {1, 2, -2}, slope};
    for (double t : {0.25, 0.8, 1.5}) {
        const glm::dvec3 v = evaluate(h, t);
        CHECK(v.x == Approx(0.5 * t));
        CHECK(v.y == Approx(t));
        CHECK(v.z == Approx(-t));
    }
}

TEST_CASE("rotation channels take the shorter arc and stay normalized", "[clip]") {
    KeyChannel<glm::dquat> r;
    r.times = {0.0, 1.0};
    const glm::dquat a = axis_angle(0.2, {0, 1, 0});
    const glm::dquat b = -axis_angle(0.6, {0, 1, 0});  // same rotation as +, sign-flipped key
    r.values = {a, b};
    const glm::dquat mid = evaluate(r, 0.5);
    CHECK(glm::length(mid) == Approx(1.0));
    CHECK(smd::animation::slerp_shortest(a, b, 0.5).w == Approx(mid.w));
    CHECK(glm::angle(mid * glm::inverse(axis_angle(0.4, {0, 1, 0}))) == Approx(0.0).margin(1e-9));
}

TEST_CASE("build_clip samples uniformly and sample() interpolates frames", "[clip]") {
    const Skeleton s = two_joint_skeleton();
    RawClip raw;
    raw.name = "swing";
    RawJointTrack track;
    track.joint = 0;
    track.rotation.times = {0.0, 1.0};
    track.rotation.values = {glm::dquat(1, 0, 0, 0), axis_angle(1.0, {0, 0, 1})};
    raw.tracks.push_back(track);
    const Clip clip = build_clip(raw, s, 30.0);
    CHECK(clip.frame_count() == 31);
    CHECK(clip.duration() == Approx(1.0));
    CHECK(clip.at(0, 1).translation == glm::dvec3(0, 1, 0));  // untracked joint keeps its rest
    std::vector<Transform> pose(2);
    sample(clip, 0.5, pose);
    CHECK(glm::angle(pose[0].rotation) == Approx(0.5));
    const auto p = joint_positions(s, pose);
    CHECK(p[1].x == Approx(-std::sin(0.5)));
    CHECK(p[1].y == Approx(std::cos(0.5)));
}

TEST_CASE("a clip's shape is fixed when it is made, its frames stay editable", "[clip]") {
    const Clip empty;
    CHECK(empty.joint_count() == 0);
    CHECK(empty.frame_count() == 0);
    CHECK(empty.frames().empty());
    CHECK(empty.duration() == 0.0);

    Clip clip("walk", 3, 4, 2.0);
    CHECK(clip.name == "walk");
    CHECK(clip.rate_hz == 2.0);
    CHECK(clip.joint_count() == 3);
    CHECK(clip.frame_count() == 4);
    REQUIRE(clip.frames().size() == 12);
    CHECK(clip.duration() == Approx(1.5));
    for (const Transform& t : clip.frames()) { // identity transforms
        CHECK(t.translation == glm::dvec3(0.0));
        CHECK(t.rotation == glm::dquat(1, 0, 0, 0));
        CHECK(t.scale == glm::dvec3(1.0));
    }
    clip.at(2, 1).translation = {1, 2, 3};
    CHECK(clip.frames()[2 * 3 + 1].translation == glm::dvec3(1, 2, 3));
    CHECK(clip.frame(2)[1].translation == glm::dvec3(1, 2, 3));
    CHECK(clip.frame(2).size() == 3);

    // Copies are independent; release_frames hands the storage over and leaves an empty clip.
    Clip copy = clip;
    copy.at(0, 0).translation = {9, 9, 9};
    CHECK(clip.at(0, 0).translation == glm::dvec3(0.0));
    std::vector<Transform> storage = copy.release_frames();
    CHECK(storage.size() == 12);
    CHECK(copy.joint_count() == 0);
    CHECK(copy.frame_count() == 0);
    CHECK(copy.frames().empty());
    CHECK(copy.name == "walk");

    // A clip over existing storage keeps its leading values, padded with identity transforms.
    const Clip shorter("short", 3, 2, 30.0, storage);
    REQUIRE(shorter.frames().size() == 6);
    CHECK(shorter.at(0, 0).translation == glm::dvec3(9, 9, 9));
    const Clip longer("long", 3, 5, 30.0, std::move(storage));
    REQUIRE(longer.frames().size() == 15);
    CHECK(longer.at(2, 1).translation == glm::dvec3(1, 2, 3));
    CHECK(longer.at(4, 2).translation == glm::dvec3(0.0));
    CHECK(longer.at(4, 2).rotation == glm::dquat(1, 0, 0, 0));

    const Clip uniform = uniform_clip("u", 2, 1.0, 30.0);
    CHECK(uniform.frame_count() == 31);
    CHECK(uniform.frames().size() == 62);
}

TEST_CASE("to_matrix and from_matrix are inverse on random TRS", "[transform]") {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-2.0, 2.0), s(0.2, 3.0);
    for (int i = 0; i < 100; ++i) {
        Transform t;
        t.translation = {u(rng), u(rng), u(rng)};
        t.rotation = glm::normalize(glm::dquat(u(rng), u(rng), u(rng), u(rng)));
        t.scale = {s(rng), s(rng), s(rng)};
        const Transform back = from_matrix(to_matrix(t));
        CHECK(glm::length(back.translation - t.translation) < 1e-12);
        CHECK(glm::length(back.scale - t.scale) < 1e-12);
        CHECK(std::abs(glm::dot(back.rotation, t.rotation)) == Approx(1.0).margin(1e-12));
    }
}

TEST_CASE("bad clips are rejected naming the clip and the joint", "[clip]") {
    const Skeleton s = two_joint_skeleton();
    RawClip raw;
    raw.name = "bad";
    RawJointTrack track;
    track.joint = 1;
    track.translation.times = {0.0, 0.5, 0.4};
    track.translation.values = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    raw.tracks.push_back(track);
    CHECK_THROWS_WITH(raw.validate(s), Catch::Contains("'bad'") && Catch::Contains("'tip'") &&
                                           Catch::Contains("increase"));
    raw.tracks[0].translation.times = {0.0, 0.5};
    CHECK_THROWS_WITH(raw.validate(s), Catch::Contains("2 key times but 3 values"));
    raw.tracks[0].joint = 5;
    CHECK_THROWS_WITH(raw.validate(s), Catch::Contains("skeleton has 2 joints"));
}
