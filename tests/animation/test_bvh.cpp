// BVH reader and writer (bvh.hpp): the real CMU and Boxing_Toes files load with the counts of their
// headers, channel orders are honoured (hand-computed rotations), import → export → import keeps every
// pose to 1e-6 on the real files and on random skeletons with random channel layouts, and every class of
// bad input is rejected naming the file and the line.
#include <smd/animation/bvh.hpp>
#include <smd/animation/pose.hpp>
#include <smd/error.hpp>

#include "test_support.hpp"

#include <catch2/catch.hpp>
#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <string>
#include <vector>

using namespace smd::animation;
using Catch::Matchers::Contains;

namespace {

constexpr double pi = std::numbers::pi;
using C = BvhChannel;

glm::dquat axis_rotation(int axis, double degrees) {
    glm::dvec3 v(0.0);
    v[axis] = 1.0;
    return glm::angleAxis(degrees * pi / 180.0, v);
}

double rotation_distance(const glm::dquat& a, const glm::dquat& b) {
    const double d = std::min(1.0, std::abs(glm::dot(glm::normalize(a), glm::normalize(b))));
    return 2.0 * std::acos(d);
}

// Every frame of `b` matches the frame of `a` at the same index, joints matched by name: world
// positions (FK) within `tolerance` metres and local rotations within `tolerance` radians (joints
// whose rotation the layout of `b` cannot carry — End Sites — are compared by position only).
void require_same_motion(const Skeleton& sa, const Clip& a, const Skeleton& sb, const Clip& b,
                         const std::vector<BvhJointLayout>& layout_b, double tolerance) {
    REQUIRE(sa.size() == sb.size());
    REQUIRE(a.frame_count() == b.frame_count());
    std::vector<std::size_t> map(sa.size());
    for (std::size_t j = 0; j < sa.size(); ++j) {
        const auto found = sb.find(sa.joints[j].name);
        INFO("joint " << sa.joints[j].name);
        REQUIRE(found);
        map[j] = *found;
    }
    double worst_position = 0.0, worst_rotation = 0.0;
    std::string worst_joint;
    for (std::size_t f = 0; f < a.frame_count(); ++f) {
        const std::vector<glm::dvec3> pa = joint_positions(sa, a.frame(f));
        const std::vector<glm::dvec3> pb = joint_positions(sb, b.frame(f));
        for (std::size_t j = 0; j < sa.size(); ++j) {
            const double dp = glm::length(pa[j] - pb[map[j]]);
            const double dr =
                layout_b[map[j]].end_site ? 0.0 : rotation_distance(a.at(f, j).rotation, b.at(f, map[j]).rotation);
            if (dp > worst_position || dr > worst_rotation)
                worst_joint = sa.joints[j].name + " in frame " + std::to_string(f);
            worst_position = std::max(worst_position, dp);
            worst_rotation = std::max(worst_rotation, dr);
        }
    }
    INFO("worst: joint " << worst_joint);
    CHECK(worst_position <= tolerance);
    CHECK(worst_rotation <= tolerance);
}

BvhDocument round_trip(const BvhDocument& doc, const Clip& clip, std::vector<BvhJointLayout> layout = {}) {
    const std::string text = format_bvh(doc.skeleton, clip, {doc.scale, std::move(layout)});
    return parse_bvh(text, "round-trip.bvh", {doc.scale});
}

std::vector<std::string> lines_of(const std::string& path) {
    std::ifstream in(path);
    std::vector<std::string> out;
    for (std::string line; std::getline(in, line);)
        out.push_back(line);
    return out;
}

} // namespace

TEST_CASE("BVH: a hand-made file reads into skeleton, layout and keys", "[bvh]") {
    const BvhDocument doc = read_bvh(smd::test::data_path("bvh/tiny.bvh"), {0.01});
    REQUIRE(doc.skeleton.size() == 3);
    CHECK(doc.skeleton.joints[0].name == "Hips");
    CHECK(doc.skeleton.joints[1].name == "Spine");
    CHECK(doc.skeleton.joints[2].name == "Spine_End");
    CHECK(doc.skeleton.joints[2].parent == 1);
    CHECK(doc.skeleton.name == "tiny");
    CHECK(doc.layout[0].channels ==
          std::vector<C>{C::x_position, C::y_position, C::z_position, C::z_rotation, C::x_rotation, C::y_rotation});
    CHECK(doc.layout[1].channels == std::vector<C>{C::z_rotation, C::x_rotation, C::y_rotation});
    CHECK(doc.layout[2].end_site);
    CHECK(doc.frame_count == 3);
    CHECK(doc.frame_time == 0.04);
    CHECK(doc.scale == 0.01);
    CHECK(glm::length(doc.skeleton.joints[1].rest.translation - glm::dvec3(0, 0.1, 0)) < 1e-15);
    REQUIRE(doc.clip.tracks.size() == 2); // the End Site has no channels
    CHECK(doc.clip.tracks[0].translation.times == std::vector<double>{0.0, 0.04, 0.08});
    CHECK(doc.clip.tracks[1].translation.empty());
    CHECK(doc.clip.duration() == Approx(0.08));

    const Clip clip = to_clip(doc);
    CHECK(clip.frame_count() == 3);
    CHECK(clip.rate_hz == Approx(25.0));
    // Frame 1: root at (1, 90, 0) cm turned 90° about Y: the spine tip (0, 15, 0) cm above it stays.
    const std::vector<glm::dvec3> p = joint_positions(doc.skeleton, clip.frame(1));
    CHECK(glm::length(p[2] - glm::dvec3(0.01, 1.05, 0.0)) < 1e-12);
    // Frame 2: root turned 90° about Z: the spine goes to −X (Zrotation comes first in its channels).
    const std::vector<glm::dvec3> q = joint_positions(doc.skeleton, clip.frame(2));
    CHECK(glm::length(q[1] - glm::dvec3(0.02 - 0.10, 0.9, 0.0)) < 1e-12);
    CHECK(glm::length(q[2] - glm::dvec3(0.02 - 0.15, 0.9, 0.0)) < 1e-12);
    CHECK(doc.warnings.empty());
}

TEST_CASE("BVH: rotation channels multiply in the listed order", "[bvh]") {
    // One joint with a child at (0, 1, 0); the same two angles (90°, 90°) in two orders.
    auto load = [](const std::string& channels) {
        const std::string text = "HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 2 " + channels +
                                 "\n End Site\n {\n  OFFSET 0 1 0\n }\n}\nMOTION\nFrames: 1\nFrame Time: 1\n90 90\n";
        const BvhDocument doc = parse_bvh(text, "order.bvh", {1.0});
        const Clip clip = to_clip(doc);
        return std::pair{clip.at(0, 0).rotation, joint_positions(doc.skeleton, clip.frame(0))[1]};
    };
    // R = Rz(90)·Rx(90): q = (½, ½, ½, ½); Rx sends +Y to +Z, Rz keeps +Z.
    const auto [zx, zx_tip] = load("Zrotation Xrotation");
    CHECK(rotation_distance(zx, glm::dquat(0.5, 0.5, 0.5, 0.5)) < 1e-12);
    CHECK(glm::length(zx_tip - glm::dvec3(0, 0, 1)) < 1e-12);
    // R = Rx(90)·Rz(90): q = (½, ½, −½, ½); Rz sends +Y to −X, Rx keeps −X.
    const auto [xz, xz_tip] = load("Xrotation Zrotation");
    CHECK(rotation_distance(xz, glm::dquat(0.5, 0.5, -0.5, 0.5)) < 1e-12);
    CHECK(glm::length(xz_tip - glm::dvec3(-1, 0, 0)) < 1e-12);
    // R = Ry(90)·Rx(90): +Y → +Z → +X; R = Rx(90)·Ry(90): +Y stays, then → +Z.
    CHECK(glm::length(load("Yrotation Xrotation").second - glm::dvec3(1, 0, 0)) < 1e-12);
    CHECK(glm::length(load("Xrotation Yrotation").second - glm::dvec3(0, 0, 1)) < 1e-12);
}

TEST_CASE("BVH: position channels replace their OFFSET component", "[bvh]") {
    const std::string text = "HIERARCHY\nROOT A\n{\n OFFSET 1 2 3\n CHANNELS 2 Yposition Xrotation\n}\n"
                             "MOTION\nFrames: 2\nFrame Time: 0.5\n7 0\n-4 30\n";
    const BvhDocument doc = parse_bvh(text, "pos.bvh", {0.5});
    const Clip clip = to_clip(doc);
    CHECK(clip.at(0, 0).translation == glm::dvec3(0.5, 3.5, 1.5));
    CHECK(clip.at(1, 0).translation == glm::dvec3(0.5, -2.0, 1.5));
    CHECK(rotation_distance(clip.at(1, 0).rotation, axis_rotation(0, 30)) < 1e-12);
}

TEST_CASE("BVH: the unit guess picks the unit that makes a human-sized figure", "[bvh]") {
    CHECK(guess_bvh_scale(1.75) == 1.0);
    CHECK(guess_bvh_scale(172.0) == 0.01);
    CHECK(guess_bvh_scale(1800.0) == 0.001);
    CHECK(guess_bvh_scale(68.0) == 0.0254);
    CHECK(guess_bvh_scale(30.0) == Approx(0.0254 / 0.45));
    CHECK(guess_bvh_scale(0.0) == 0.01);
    CHECK(guess_bvh_scale(std::nan("")) == 0.01);
}

TEST_CASE("BVH: the real CMU and Boxing files load with their header counts and round trip", "[bvh]") {
    struct Expected {
        const char* file;
        std::size_t joints; // ROOT + JOINT + End Site
        std::size_t frames;
        double frame_time;
        double scale;
        std::vector<C> root_channels;
    };
    const std::vector<C> cmu_root{C::x_position, C::y_position, C::z_position,
                                  C::z_rotation, C::y_rotation, C::x_rotation};
    const std::vector<C> boxing_root{C::x_position, C::y_position, C::z_position,
                                     C::z_rotation, C::x_rotation, C::y_rotation};
    const double cmu = 0.0254 / 0.45;
    const std::vector<Expected> files{
        {"bvh/assimp-testmodels/01_01.bvh", 38, 2752, 0.0083333, cmu, cmu_root},
        {"bvh/assimp-testmodels/01_03.bvh", 38, 4511, 0.0083333, cmu, cmu_root},
        {"bvh/assimp-testmodels/Boxing_Toes.bvh", 26, 3069, 0.01, 0.01, boxing_root},
        {"bvh/cmu_via_motion-similarity/walking_136_602.bvh", 38, 602, 0.0083333, cmu, cmu_root},
        {"bvh/cmu_via_motion-similarity/walking_143_781.bvh", 38, 781, 0.0083333, cmu, cmu_root},
        {"bvh/cmu_via_motion-similarity/running_141_113.bvh", 38, 113, 0.0083333, cmu, cmu_root},
        {"bvh/cmu_via_motion-similarity/jumping_118_481.bvh", 38, 481, 0.0083333, cmu, cmu_root},
    };
    std::size_t loaded = 0;
    for (const Expected& e : files) {
        const auto path = smd::test::shared_data_path(e.file);
        if (!path) {
            WARN("not checked: ../shared/data/" << e.file << " is not present");
            continue;
        }
        INFO(e.file);
        const BvhDocument doc = read_bvh(*path);
        ++loaded;
        CHECK(doc.skeleton.size() == e.joints);
        CHECK(doc.frame_count == e.frames);
        CHECK(doc.frame_time == e.frame_time);
        CHECK(doc.scale == Approx(e.scale));
        CHECK(doc.layout[0].channels == e.root_channels);
        CHECK(doc.skeleton.joints[0].name == "Hips");
        // The guessed unit gives a person-sized figure.
        const std::vector<glm::dvec3> rest = joint_positions(doc.skeleton, rest_pose(doc.skeleton));
        glm::dvec3 lo(1e9), hi(-1e9);
        for (const glm::dvec3& p : rest) {
            lo = glm::min(lo, p);
            hi = glm::max(hi, p);
        }
        const double height = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
        CHECK(height > 1.3);
        CHECK(height < 2.1);

        const Clip clip = to_clip(doc);
        CHECK(clip.frame_count() == e.frames);
        // With the file's own layout and scale, and with the default layout (names kept, End Sites
        // recognised as identity leaves).
        const BvhDocument again = round_trip(doc, clip, doc.layout);
        CHECK(again.frame_time == Approx(doc.frame_time).epsilon(1e-12));
        CHECK(again.layout.size() == doc.layout.size());
        for (std::size_t j = 0; j < doc.layout.size(); ++j)
            CHECK(again.layout[j].channels == doc.layout[j].channels);
        require_same_motion(doc.skeleton, clip, again.skeleton, to_clip(again), again.layout, 1e-6);
        const BvhDocument by_default = round_trip(doc, clip);
        require_same_motion(doc.skeleton, clip, by_default.skeleton, to_clip(by_default), by_default.layout, 1e-6);
    }
    if (loaded == 0) SMD_SKIP("no BVH file of ../shared/data/bvh is present");
}

TEST_CASE("BVH: random skeletons and channel layouts round trip to 1e-6", "[bvh]") {
    std::mt19937_64 rng(20261214);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    std::uniform_real_distribution<double> angle(-180.0, 180.0);
    for (int trial = 0; trial < 60; ++trial) {
        INFO("trial " << trial);
        const std::size_t n = 1 + rng() % 12;
        // Parents-first but not depth-first: the writer must reorder and the reader's order differ.
        Skeleton skeleton;
        skeleton.name = "random";
        std::vector<BvhJointLayout> layout(n);
        std::vector<bool> has_child(n, false);
        for (std::size_t j = 0; j < n; ++j) {
            Joint joint;
            joint.parent = j == 0 || rng() % 5 == 0 ? -1 : static_cast<int>(rng() % j);
            if (joint.parent >= 0) has_child[static_cast<std::size_t>(joint.parent)] = true;
            joint.name = "j" + std::to_string(j);
            joint.rest.translation = {unit(rng), unit(rng), unit(rng)};
            skeleton.joints.push_back(joint);
        }
        for (std::size_t j = 0; j < n; ++j) {
            const int parent = skeleton.joints[j].parent;
            if (parent >= 0 && !has_child[j] && rng() % 3 == 0) {
                layout[j].end_site = true;
                skeleton.joints[j].name = skeleton.joints[static_cast<std::size_t>(parent)].name + "_End";
                continue;
            }
            std::vector<C> channels{C::x_position, C::y_position, C::z_position,
                                    C::x_rotation, C::y_rotation, C::z_rotation};
            std::shuffle(channels.begin(), channels.end(), rng);
            channels.resize(rng() % 7);
            layout[j].channels = channels;
        }
        if (layout[0].channels.empty()) layout[0].channels = {C::y_rotation}; // some channel, so frames are written
        // End Site names could collide with a joint name "jK_End" only if two End Sites share a
        // parent; keep the trial when the names are unique, as the reader would name them otherwise.
        bool unique = true;
        for (std::size_t j = 0; j < n && unique; ++j)
            for (std::size_t k = j + 1; k < n; ++k)
                unique = unique && skeleton.joints[j].name != skeleton.joints[k].name;
        if (!unique) continue;

        // Poses the layout can carry: each rotation channel its own angle (sometimes a gimbal-locked
        // ±90°), composed in channel order; position channels replace rest components.
        const double scale = std::array<double, 3>{0.01, 0.0254, 1.0}[rng() % 3];
        Clip clip("random", n, 1 + rng() % 6, 30.0);
        for (std::size_t f = 0; f < clip.frame_count(); ++f)
            for (std::size_t j = 0; j < n; ++j) {
                Transform t = skeleton.joints[j].rest;
                std::size_t rotation_index = 0;
                for (C c : layout[j].channels) {
                    const int axis = static_cast<int>(c) % 3;
                    if (c >= C::x_rotation) {
                        const bool lock = rng() % 4 == 0 && rotation_index == 1;
                        const double deg = lock ? (rng() % 2 ? 90.0 : -90.0) : angle(rng);
                        t.rotation = t.rotation * axis_rotation(axis, deg);
                        ++rotation_index;
                    } else {
                        t.translation[axis] = unit(rng) * 2.0;
                    }
                }
                clip.at(f, j) = t;
            }
        const std::string text = format_bvh(skeleton, clip, {scale, layout});
        const BvhDocument doc = parse_bvh(text, "random.bvh", {scale});
        require_same_motion(skeleton, clip, doc.skeleton, to_clip(doc), doc.layout, 1e-6);
        CHECK(doc.frame_count == clip.frame_count());
        CHECK(doc.frame_time == Approx(1.0 / 30.0));

        // Arbitrary poses with the default layout: every rotation and translation survives.
        for (Transform& t : clip.frames()) {
            t.rotation = smd::test::random_rotation(rng);
            if (rng() % 2) t.translation += glm::dvec3(unit(rng), unit(rng), unit(rng));
        }
        const BvhDocument by_default = parse_bvh(format_bvh(skeleton, clip, {scale, {}}), "default.bvh", {scale});
        require_same_motion(skeleton, clip, by_default.skeleton, to_clip(by_default), by_default.layout, 1e-6);
    }
}

TEST_CASE("BVH: Euler extraction survives gimbal lock in every order", "[bvh]") {
    const std::vector<std::vector<C>> orders{
        {C::x_rotation, C::y_rotation, C::z_rotation}, {C::x_rotation, C::z_rotation, C::y_rotation},
        {C::y_rotation, C::x_rotation, C::z_rotation}, {C::y_rotation, C::z_rotation, C::x_rotation},
        {C::z_rotation, C::x_rotation, C::y_rotation}, {C::z_rotation, C::y_rotation, C::x_rotation}};
    Skeleton skeleton;
    skeleton.joints.push_back({"A", -1, {}, glm::dmat4(1.0)});
    for (const std::vector<C>& order : orders)
        for (double middle : {90.0, -90.0, 89.9999999, -90.0000001, 0.0, 180.0})
            for (double first : {-170.0, 0.0, 35.0}) {
                Clip clip({}, 1, 1, 30.0);
                Transform t;
                t.rotation = axis_rotation(static_cast<int>(order[0]) % 3, first) *
                             axis_rotation(static_cast<int>(order[1]) % 3, middle) *
                             axis_rotation(static_cast<int>(order[2]) % 3, 60.0);
                clip.at(0, 0) = t;
                const BvhDocument doc =
                    parse_bvh(format_bvh(skeleton, clip, {1.0, {BvhJointLayout{order, false}}}), "lock.bvh", {1.0});
                INFO("order " << to_string(order[0]) << " " << to_string(order[1]) << " " << to_string(order[2])
                              << ", middle " << middle);
                CHECK(rotation_distance(to_clip(doc).at(0, 0).rotation, t.rotation) < 1e-7);
            }
}

TEST_CASE("BVH: write_bvh is atomic and read_bvh names the file", "[bvh]") {
    const BvhDocument doc = read_bvh(smd::test::data_path("bvh/tiny.bvh"), {0.01});
    const std::string dir = smd::test::scratch_dir("bvh_write");
    const std::string path = dir + "/out.bvh";
    write_bvh(doc.skeleton, to_clip(doc), path, {0.01, doc.layout});
    const BvhDocument again = read_bvh(path, {0.01});
    require_same_motion(doc.skeleton, to_clip(doc), again.skeleton, to_clip(again), again.layout, 1e-12);
    CHECK_THROWS_AS(write_bvh(doc.skeleton, to_clip(doc), dir + "/missing/out.bvh"), smd::Error);
    CHECK_FALSE(std::filesystem::exists(dir + "/missing"));
    CHECK_THROWS_WITH(read_bvh(dir + "/absent.bvh"), Contains("absent.bvh"));
}

TEST_CASE("BVH: every class of bad input is rejected naming the file and the line", "[bvh]") {
    const std::vector<std::string> table = lines_of(smd::test::data_path("bvh/bad/README.tsv"));
    std::size_t cases = 0;
    for (const std::string& row : table) {
        if (row.empty() || row[0] == '#') continue;
        const std::size_t tab = row.find('\t');
        REQUIRE(tab != std::string::npos);
        const std::string file = row.substr(0, tab), expected = row.substr(tab + 1);
        INFO(file);
        const std::string path = smd::test::data_path("bvh/bad/" + file);
        REQUIRE(std::filesystem::exists(path));
        try {
            (void)read_bvh(path, {std::nullopt, true});
            FAIL("no error for " << file);
        } catch (const smd::Error& error) {
            CHECK_THAT(error.what(), Contains(file) && Contains(expected));
            CHECK(error.location().line.has_value());
        }
        ++cases;
    }
    CHECK(cases >= 15);
}

TEST_CASE("BVH: frame lines beyond the declared count are ignored with a warning unless strict", "[bvh]") {
    const std::string path = smd::test::data_path("bvh/bad/frames_too_few_declared.bvh");
    const BvhDocument doc = read_bvh(path, {0.01});
    CHECK(doc.frame_count == 2);
    CHECK(doc.clip.tracks[0].rotation.values.size() == 2);
    REQUIRE(doc.warnings.size() == 1);
    CHECK_THAT(doc.warnings[0], Contains("frames_too_few_declared.bvh: line 21: 1 frame line(s) after the 2 declared"));
    CHECK_THROWS_WITH(read_bvh(path, {0.01, true}), Contains("line 21, column 1: more frame lines"));
    // Too few lines is always an error.
    CHECK_THROWS_WITH(read_bvh(smd::test::data_path("bvh/bad/frames_too_many_declared.bvh")),
                      Contains("file ends after 3 of the 4 frames"));
}

TEST_CASE("BVH: the writer rejects what BVH cannot carry", "[bvh]") {
    const BvhDocument doc = read_bvh(smd::test::data_path("bvh/tiny.bvh"), {0.01});
    Clip clip = to_clip(doc);
    // Layout of the wrong size, an End Site with channels, a channel twice.
    CHECK_THROWS_AS(format_bvh(doc.skeleton, clip, {0.01, {BvhJointLayout{}}}), smd::Error);
    std::vector<BvhJointLayout> layout = doc.layout;
    layout[2].channels = {C::x_rotation};
    CHECK_THROWS_AS(format_bvh(doc.skeleton, clip, {0.01, layout}), smd::Error);
    layout = doc.layout;
    layout[1].channels = {C::x_rotation, C::x_rotation};
    CHECK_THROWS_AS(format_bvh(doc.skeleton, clip, {0.01, layout}), smd::Error);
    // Non-finite values, a bad scale, a joint name with a newline.
    clip.at(1, 0).translation.x = std::nan("");
    CHECK_THROWS_WITH(format_bvh(doc.skeleton, clip, {0.01, doc.layout}), Contains("frame 1") && Contains("Hips"));
    CHECK_THROWS_AS(format_bvh(doc.skeleton, to_clip(doc), {0.0, doc.layout}), smd::Error);
    Skeleton renamed = doc.skeleton;
    renamed.joints[1].name = "Spi\nne";
    CHECK_THROWS_AS(format_bvh(renamed, to_clip(doc), {0.01, doc.layout}), smd::Error);
    // And the reader rejects a non-positive scale.
    CHECK_THROWS_AS(read_bvh(smd::test::data_path("bvh/tiny.bvh"), {-1.0}), smd::Error);
}
