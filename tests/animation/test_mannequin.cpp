// The project's default character (data/characters/mannequin): the rig and the keyframe clips of
// the default action library's 28 actions and 3 interaction roles, checked for plausibility with forward kinematics at 60 Hz — feet on
// the ground and not through it, airborne jumps, no self-intersection of the body capsules,
// seamless cycles, stance feet that do not slide — plus the readers' error messages.

#include "transfer_fixture.hpp"

#include <smd/animation/pose.hpp>
#include <smd/animation/rig.hpp>
#include <smd/error.hpp>
#include <smd/io.hpp>
#include <smd/rotation.hpp>

#include <catch2/catch.hpp>
#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <set>
#include <string>

using namespace smd::animation;

namespace {

constexpr double pi = std::numbers::pi;
constexpr double sample_rate = 60.0;
constexpr double contact_height = 0.02; // a foot point this close to y = 0 touches the ground
constexpr double penetration_tolerance = 0.01;
constexpr double slide_tolerance = 0.03;

std::string project_data(const std::string& name) {
    return (std::filesystem::path(SMD_TEST_DATA_DIR) / ".." / ".." / "data" / name).lexically_normal().string();
}
std::string mannequin_path(const std::string& name) { return project_data("characters/mannequin/" + name); }

const RigFile& rig() {
    static const RigFile r = read_rig(mannequin_path("rig.json"));
    return r;
}
const std::vector<KeyframeClip>& clips() {
    static const std::vector<KeyframeClip> c = read_keyframe_clips(mannequin_path("clips"), rig().skeleton);
    return c;
}

glm::dvec3 apply(const glm::dmat4& m, const glm::dvec3& p) { return glm::dvec3(m * glm::dvec4(p, 1.0)); }

struct Shape {
    std::size_t joint = 0;
    glm::dvec3 a{0.0}, b{0.0};
    double radius = 0.0;
};

std::vector<Shape> shapes(const std::vector<glm::dmat4>& world) {
    std::vector<Shape> out;
    for (const Capsule& c : rig().capsules)
        out.push_back({c.joint, apply(world[c.joint], c.a), apply(world[c.joint], c.b), c.radius});
    return out;
}

// Closest distance between segments p0–p1 and q0–q1 (Ericson, Real-Time Collision Detection §5.1.9).
double segment_distance(const glm::dvec3& p0, const glm::dvec3& p1, const glm::dvec3& q0, const glm::dvec3& q1) {
    const glm::dvec3 d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
    const double a = glm::dot(d1, d1), e = glm::dot(d2, d2), f = glm::dot(d2, r);
    double s = 0.0, t = 0.0;
    if (a <= 1e-12 && e <= 1e-12) return glm::length(r);
    if (a <= 1e-12) {
        t = std::clamp(f / e, 0.0, 1.0);
    } else {
        const double c = glm::dot(d1, r);
        if (e <= 1e-12) {
            s = std::clamp(-c / a, 0.0, 1.0);
        } else {
            const double b = glm::dot(d1, d2), denom = a * e - b * b;
            s = denom > 1e-12 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
            t = (b * s + f) / e;
            if (t < 0.0) {
                t = 0.0;
                s = std::clamp(-c / a, 0.0, 1.0);
            } else if (t > 1.0) {
                t = 1.0;
                s = std::clamp((b - c) / a, 0.0, 1.0);
            }
        }
    }
    return glm::length((p0 + d1 * s) - (q0 + d2 * t));
}

double gap(const Shape& p, const Shape& q) { return segment_distance(p.a, p.b, q.a, q.b) - p.radius - q.radius; }
double lowest(const Shape& s) { return std::min(s.a.y, s.b.y) - s.radius; }

// Capsules of joints within two hops may touch (transfer_fixture.hpp).
bool adjacent(std::size_t i, std::size_t j) { return smd::test::joints_adjacent(rig().skeleton, i, j); }

bool is_foot_joint(std::size_t joint) {
    for (const FootGroup& foot : rig().groups.feet)
        if (joint == foot.ankle || joint == foot.toe) return true;
    return false;
}

struct Sampled {
    Clip clip;
    std::vector<std::vector<glm::dmat4>> world; // per frame
    double time(std::size_t f) const {
        return f + 1 == clip.frame_count() ? clip.duration() : double(f) / clip.rate_hz;
    }
};

Sampled sample_clip(const KeyframeClip& kc) {
    Sampled s{build_clip(kc.raw, rig().skeleton, sample_rate), {}};
    for (std::size_t f = 0; f < s.clip.frame_count(); ++f)
        s.world.push_back(forward_kinematics(rig().skeleton, s.clip.frame(f)));
    return s;
}

std::vector<glm::dmat4> pose_at(const KeyframeClip& kc, double t) {
    std::vector<Transform> local(rig().skeleton.size());
    evaluate(kc.raw, rig().skeleton, t, local);
    return forward_kinematics(rig().skeleton, local);
}

double lowest_body_point(const std::vector<glm::dmat4>& world) {
    double low = 1e9;
    for (const Shape& s : shapes(world))
        low = std::min(low, lowest(s));
    return low;
}
double lowest_foot_point(const std::vector<glm::dmat4>& world) {
    double low = 1e9;
    for (const Shape& s : shapes(world))
        if (is_foot_joint(s.joint)) low = std::min(low, lowest(s));
    return low;
}

const std::string& joint_name(std::size_t j) { return rig().skeleton.joints[j].name; }

} // namespace

TEST_CASE("the mannequin rig stands 1.75 m tall on y = 0 in its rest pose", "[mannequin]") {
    const RigFile& r = rig();
    REQUIRE(r.skeleton.size() >= 20);
    CHECK(r.skeleton.joints[0].name == "Hips");
    for (const char* name :
         {"Spine",       "Spine1",   "Spine2",        "Neck",       "Head",         "LeftShoulder", "LeftArm",
          "LeftForeArm", "LeftHand", "RightShoulder", "RightArm",   "RightForeArm", "RightHand",    "LeftUpLeg",
          "LeftLeg",     "LeftFoot", "LeftToeBase",   "RightUpLeg", "RightLeg",     "RightFoot",    "RightToeBase"})
        CHECK(r.skeleton.find(name).has_value());
    CHECK(r.height == Approx(1.75));
    REQUIRE(r.groups.feet.size() == 2);
    CHECK(r.groups.spine.size() == 6);
    CHECK(joint_name(r.groups.pelvis) == "Hips");
    CHECK(joint_name(r.groups.chest) == "Spine2");

    const std::vector<glm::dmat4> world = forward_kinematics(r.skeleton, rest_pose(r.skeleton));
    double top = -1e9;
    for (const Shape& s : shapes(world))
        top = std::max(top, std::max(s.a.y, s.b.y) + s.radius);
    CHECK(top == Approx(1.75).margin(0.01));
    CHECK(lowest_body_point(world) == Approx(0.0).margin(1e-9));
    for (const FootGroup& foot : r.groups.feet)
        for (const JointPoint& p : foot.sole)
            CHECK(apply(world[p.joint], p.point).y == Approx(0.0).margin(1e-9));
    // +X is the character's left.
    CHECK(world[*r.skeleton.find("LeftHand")][3].x > 0.5);
    CHECK(world[*r.skeleton.find("LeftToe_End")][3].z > 0.15);
    // Inverse bind matrices undo the rest pose.
    for (std::size_t j = 0; j < r.skeleton.size(); ++j) {
        const glm::dmat4 id = r.skeleton.joints[j].inverse_bind * world[j];
        CHECK(glm::length(glm::dvec3(id[3])) < 1e-12);
    }
    const std::vector<Shape> body = shapes(world);
    for (std::size_t i = 0; i < body.size(); ++i)
        for (std::size_t k = i + 1; k < body.size(); ++k)
            if (!adjacent(body[i].joint, body[k].joint)) {
                INFO(joint_name(body[i].joint) << " / " << joint_name(body[k].joint));
                CHECK(gap(body[i], body[k]) >= 0.0);
            }
}

TEST_CASE("every action of the default library has a mannequin clip with its flags", "[mannequin]") {
    const smd::Library library = smd::read_library(project_data("actions/default.library.json"));
    REQUIRE(library.actions.size() == 28);
    std::set<std::string> clip_names;
    for (const KeyframeClip& c : clips())
        clip_names.insert(c.raw.name);
    CHECK(clip_names.size() == clips().size());
    for (const smd::ActionSpec& action : library.actions) {
        INFO("action " << action.name);
        const auto it = std::find_if(clips().begin(), clips().end(),
                                     [&](const KeyframeClip& c) { return c.raw.name == action.name; });
        REQUIRE(it != clips().end());
        CHECK(it->cyclic == action.cyclic);
        CHECK(it->in_place == action.in_place);
        CHECK(it->jumping == action.jumping);
    }
    // And one clip per action the interactions' roles perform (§6.5: Kiss, Slap, Slapped), in place.
    std::set<std::string> roles;
    for (const smd::InteractionSpec& interaction : library.interactions)
        for (const smd::RoleSpec& role : interaction.roles)
            if (!library.find_action(role.action)) roles.insert(role.action);
    CHECK(roles == std::set<std::string>{"Kiss", "Slap", "Slapped"});
    for (const std::string& role : roles) {
        INFO("role action " << role);
        const auto it = std::find_if(clips().begin(), clips().end(),
                                     [&](const KeyframeClip& c) { return c.raw.name == role; });
        REQUIRE(it != clips().end());
        CHECK(it->in_place);
        CHECK(!it->cyclic);
    }
    CHECK(clips().size() == library.actions.size() + roles.size());
}

TEST_CASE("mannequin clips have ordered stages inside the clip", "[mannequin]") {
    for (const KeyframeClip& c : clips()) {
        INFO("clip " << c.raw.name);
        CHECK(c.duration > 0.2);
        CHECK(c.raw.duration() == Approx(c.duration));
        CHECK(c.key_times.size() >= 3);
        double previous = 0.0;
        for (std::size_t s = 0; s < action_stage_count; ++s) {
            CHECK(c.stages.ends[s] >= previous);
            CHECK(c.stages.ends[s] <= c.duration);
            previous = c.stages.ends[s];
        }
        CHECK(c.stages.duration() == c.duration);
        // The main action takes time.
        CHECK(c.stages.end(ActionStage::execution) > c.stages.start(ActionStage::execution));
    }
}

TEST_CASE("mannequin clips keep the feet on the ground and out of it", "[mannequin]") {
    for (const KeyframeClip& c : clips()) {
        const Sampled s = sample_clip(c);
        for (std::size_t f = 0; f < s.clip.frame_count(); ++f) {
            INFO("clip " << c.raw.name << ", t = " << s.time(f));
            CHECK(lowest_body_point(s.world[f]) >= -penetration_tolerance);
            if (!c.jumping) CHECK(lowest_foot_point(s.world[f]) <= contact_height);
        }
    }
}

TEST_CASE("jumping clips leave the ground during execution and only then", "[mannequin]") {
    std::size_t jumping = 0;
    for (const KeyframeClip& c : clips()) {
        if (!c.jumping) continue;
        ++jumping;
        INFO("clip " << c.raw.name);
        const Sampled s = sample_clip(c);
        bool airborne = false;
        for (std::size_t f = 0; f < s.clip.frame_count(); ++f) {
            const double t = s.time(f);
            const bool in_air = lowest_body_point(s.world[f]) > contact_height;
            INFO("t = " << t);
            if (in_air) {
                CHECK(t >= c.stages.start(ActionStage::execution) - 1e-9);
                CHECK(t <= c.stages.end(ActionStage::execution) + 1e-9);
            }
            airborne = airborne || in_air;
        }
        CHECK(airborne);
        // Flat on the ground at both ends.
        CHECK(lowest_foot_point(s.world.front()) <= contact_height);
        CHECK(lowest_foot_point(s.world.back()) <= contact_height);
    }
    CHECK(jumping == 3);
}

TEST_CASE("flips turn the body a full circle about the X axis", "[mannequin]") {
    for (const char* name : {"Flip", "Back Flip"}) {
        const auto it =
            std::find_if(clips().begin(), clips().end(), [&](const KeyframeClip& c) { return c.raw.name == name; });
        REQUIRE(it != clips().end());
        const Sampled s = sample_clip(*it);
        // Accumulate the pitch of the chest's up axis in the Y–Z plane.
        double turned = 0.0;
        double previous = 0.0;
        const std::size_t chest = rig().groups.chest;
        for (std::size_t f = 0; f < s.clip.frame_count(); ++f) {
            const glm::dvec3 up = glm::dvec3(s.world[f][chest][1]);
            const double angle = std::atan2(up.z, up.y);
            if (f > 0) {
                double d = angle - previous;
                if (d > pi) d -= 2 * pi;
                if (d < -pi) d += 2 * pi;
                turned += d;
            }
            previous = angle;
        }
        INFO(name << " turned " << turned * 180 / pi << " degrees");
        // Forward flips rotate +Y towards +Z (positive about +X), back flips the other way.
        CHECK(std::abs(std::abs(turned) - 2 * pi) < 0.2);
        CHECK((std::string(name) == "Flip" ? turned > 0 : turned < 0));
    }
}

// No clip needs an exception: hands stay in front of the face (Despair, Block), apart from each other
// (Cast Fireball) and off the thighs (Pick up, Throw), so every non-adjacent pair keeps a gap ≥ 0.
TEST_CASE("mannequin poses have no self-intersection", "[mannequin]") {
    for (const KeyframeClip& c : clips()) {
        // Every key pose, and every frame in between at 60 Hz.
        std::vector<double> times = c.key_times;
        for (int f = 0; f < static_cast<int>(c.duration * sample_rate); ++f)
            times.push_back(f / sample_rate);
        std::size_t overlaps = 0;
        for (double t : times) {
            const std::vector<Shape> body = shapes(pose_at(c, t));
            for (std::size_t i = 0; i < body.size(); ++i)
                for (std::size_t k = i + 1; k < body.size(); ++k) {
                    if (adjacent(body[i].joint, body[k].joint)) continue;
                    const double g = gap(body[i], body[k]);
                    if (g >= 0.0) continue;
                    ++overlaps;
                    INFO("clip " << c.raw.name << ", t = " << t << ": " << joint_name(body[i].joint) << " / "
                                 << joint_name(body[k].joint));
                    CHECK(g >= 0.0);
                }
        }
        INFO("clip " << c.raw.name);
        CHECK(overlaps == 0);
    }
}

TEST_CASE("the test's capsule distance agrees with capsule_gap", "[mannequin]") {
    // Differential check of the two implementations over every key pose of every clip.
    std::size_t pairs = 0, disagreements = 0;
    for (const KeyframeClip& c : clips())
        for (double t : c.key_times) {
            const std::vector<glm::dmat4> world = pose_at(c, t);
            const std::vector<Shape> mine = shapes(world);
            const std::vector<WorldCapsule> theirs = world_capsules(world, rig().capsules);
            REQUIRE(theirs.size() == mine.size());
            for (std::size_t i = 0; i < mine.size(); ++i)
                for (std::size_t k = i + 1; k < mine.size(); ++k) {
                    ++pairs;
                    const double expected = gap(mine[i], mine[k]);
                    const double got = capsule_gap(theirs[i], theirs[k]);
                    if (std::abs(expected - got) > 1e-9) {
                        ++disagreements;
                        INFO("clip " << c.raw.name << ", t = " << t << ": " << joint_name(mine[i].joint) << " / "
                                     << joint_name(mine[k].joint));
                        CHECK(got == Approx(expected).margin(1e-9));
                    }
                }
        }
    CHECK(pairs > 10000);
    CHECK(disagreements == 0);
}

TEST_CASE("cyclic mannequin clips loop seamlessly", "[mannequin]") {
    for (const KeyframeClip& c : clips()) {
        if (!c.cyclic) continue;
        INFO("clip " << c.raw.name);
        const Sampled s = sample_clip(c);
        const auto first = s.clip.frame(0);
        const auto last = s.clip.frame(s.clip.frame_count() - 1);
        for (std::size_t j = 0; j < rig().skeleton.size(); ++j) {
            INFO("joint " << joint_name(j));
            CHECK(std::abs(std::abs(glm::dot(first[j].rotation, last[j].rotation)) - 1.0) < 1e-6);
        }
        const glm::dvec3 shift = last[0].translation - first[0].translation;
        CHECK(glm::length(shift - c.travel * c.stride_m) < 1e-6);
        // Smooth across the seam: the step into the next cycle is like the steps inside it.
        const auto second = s.clip.frame(1);
        const auto before_last = s.clip.frame(s.clip.frame_count() - 2);
        for (std::size_t j = 0; j < rig().skeleton.size(); ++j) {
            const double step_in =
                2 * std::acos(std::min(1.0, std::abs(glm::dot(first[j].rotation, second[j].rotation))));
            const double step_out =
                2 * std::acos(std::min(1.0, std::abs(glm::dot(before_last[j].rotation, last[j].rotation))));
            INFO("joint " << joint_name(j));
            CHECK(std::abs(step_in - step_out) < 0.05);
        }
    }
}

TEST_CASE("travelling clips advance by their stride, in-place clips stay over their start", "[mannequin]") {
    for (const KeyframeClip& c : clips()) {
        INFO("clip " << c.raw.name);
        const Sampled s = sample_clip(c);
        const glm::dvec3 start = glm::dvec3(s.world.front()[0][3]);
        const glm::dvec3 end = glm::dvec3(s.world.back()[0][3]);
        const glm::dvec3 moved{end.x - start.x, 0.0, end.z - start.z};
        if (c.in_place) {
            CHECK(c.stride_m == 0.0);
            CHECK(glm::length(moved) < 0.03);
            for (const auto& w : s.world) {
                const glm::dvec3 p = glm::dvec3(w[0][3]);
                CHECK(std::hypot(p.x - start.x, p.z - start.z) < 0.35);
            }
        } else {
            CHECK(c.stride_m > 0.2);
            CHECK(glm::length(moved - c.travel * c.stride_m) < 1e-6);
            CHECK(std::abs(c.travel.y) < 1e-12);
        }
    }
}

TEST_CASE("mannequin feet do not slide while they touch the ground", "[mannequin]") {
    for (const KeyframeClip& c : clips()) {
        const Sampled s = sample_clip(c);
        for (const FootGroup& foot : rig().groups.feet)
            for (std::size_t p = 0; p < foot.sole.size(); ++p) {
                const JointPoint& point = foot.sole[p];
                bool touching = false;
                glm::dvec3 anchor{0.0};
                double anchor_t = 0.0;
                for (std::size_t f = 0; f < s.clip.frame_count(); ++f) {
                    const glm::dvec3 x = apply(s.world[f][point.joint], point.point);
                    if (x.y > contact_height) {
                        touching = false;
                        continue;
                    }
                    if (!touching) {
                        touching = true;
                        anchor = x;
                        anchor_t = s.time(f);
                        continue;
                    }
                    const double slide = std::hypot(x.x - anchor.x, x.z - anchor.z);
                    INFO("clip " << c.raw.name << ", " << foot.name << " sole point " << p << ", contact from t = "
                                 << anchor_t << " to t = " << s.time(f) << ": slid " << slide << " m");
                    CHECK(slide < slide_tolerance);
                }
            }
    }
}

TEST_CASE("keyframe clip readers name the file and the element", "[mannequin]") {
    const Skeleton& sk = rig().skeleton;
    auto fails_with = [&](const std::string& text, const std::string& expected) {
        try {
            parse_keyframe_clip(text, "bad.clip.json", sk);
            FAIL("no error for " << text);
        } catch (const smd::Error& e) {
            INFO(e.what());
            CHECK(std::string(e.what()).find("bad.clip.json") != std::string::npos);
            CHECK(std::string(e.what()).find(expected) != std::string::npos);
        }
    };
    const std::string stages =
        R"("stages":{"preparation":0.1,"anticipation":0.2,"execution":0.5,"follow_through":0.8,"transition":1.0})";
    const std::string head = R"({"format":"smd-keyframes/1","name":"T","duration":1.0,)";
    const std::string good_keys = R"("keys":[{"t":0,"rotations":{"Spine":[10,0,0]}},{"t":1.0}])";
    CHECK_NOTHROW(parse_keyframe_clip(head + stages + "," + good_keys + "}", "ok.clip.json", sk));

    fails_with(head + stages + R"(,"keys":[{"t":0,"rotations":{"Tail":[1,2,3]}},{"t":1}]})", "joint 'Tail'");
    fails_with(head + stages + R"(,"keys":[{"t":0},{"t":0.6},{"t":0.4},{"t":1}]})", "key 2");
    fails_with(head + stages + R"(,"keys":[{"t":0},{"t":0.5}]})", "key 1");
    fails_with(
        head +
            R"("stages":{"preparation":0.3,"anticipation":0.2,"execution":0.5,"follow_through":0.8,"transition":1.0},)" +
            good_keys + "}",
        "anticipation");
    fails_with(
        head +
            R"("stages":{"preparation":0.1,"anticipation":0.2,"execution":0.5,"follow_through":0.8,"transition":0.9},)" +
            good_keys + "}",
        "transition");
    fails_with(head + R"("stages":{"preparation":0.1,"anticipation":0.2,"execution":0.5,"transition":1.0},)" +
                   good_keys + "}",
               "follow_through");
    fails_with(head + R"("cyclic":true,)" + stages + "," + good_keys + "}", "joint 'Spine'");
    fails_with(head + R"("cyclic":true,"stride_m":1.0,"travel":[0,0,1],)" + stages +
                   R"(,"keys":[{"t":0,"root":[0,1,0]},{"t":1.0,"root":[0,1,0.5]}]})",
               "stride");
    fails_with(head + stages + R"(,"interpolation":"bezier",)" + good_keys + "}", "interpolation");
    fails_with(R"({"format":"smd-keyframes/1","name":"T",
                   "duration": 1.0,,})",
               "line 2");

    try {
        parse_rig(R"({"format":"smd-rig/1","joints":[{"name":"Hips","parent":null,"translation":[0,1,0]},
                     {"name":"Spine","parent":"Chest","translation":[0,0.1,0]}]})",
                  "bad.rig.json");
        FAIL("no error for an unknown parent");
    } catch (const smd::Error& e) {
        CHECK(std::string(e.what()).find("bad.rig.json") != std::string::npos);
        CHECK(std::string(e.what()).find("'Chest'") != std::string::npos);
    }
}

TEST_CASE("smooth keyframe clips pass through their keys without overshooting them", "[mannequin]") {
    const Skeleton& sk = rig().skeleton;
    const KeyframeClip c = parse_keyframe_clip(
        R"({"format":"smd-keyframes/1","name":"S","duration":1.0,"interpolation":"smooth",
            "stages":{"preparation":0.1,"anticipation":0.2,"execution":0.5,"follow_through":0.8,"transition":1.0},
            "keys":[{"t":0,"root":[0,0.98,0],"rotations":{"Spine":[0,0,0]}},
                    {"t":0.3,"root":[0,0.90,0.1],"rotations":{"Spine":[30,0,0]}},
                    {"t":0.6,"root":[0,0.90,0.4],"rotations":{"Spine":[30,0,0]}},
                    {"t":1.0,"root":[0,0.98,0.5],"rotations":{"Spine":[-10,0,0]}}]})",
        "smooth.clip.json", sk);
    std::vector<Transform> pose(sk.size());
    const std::size_t spine = *sk.find("Spine");
    for (double t : {0.0, 0.3, 0.6, 1.0}) {
        evaluate(c.raw, sk, t, pose);
        const glm::dvec3 e = smd::euler_zyx_from_quat(pose[spine].rotation) * (180.0 / pi);
        CHECK(e.x == Approx(t == 0.0 ? 0.0 : t == 1.0 ? -10.0 : 30.0).margin(1e-9));
    }
    // Between two equal keys the channel holds still; root height never dips under 0.90.
    for (int i = 0; i <= 100; ++i) {
        const double t = i / 100.0;
        evaluate(c.raw, sk, t, pose);
        CHECK(pose[0].translation.y >= 0.90 - 1e-9);
        CHECK(pose[0].translation.z >= -1e-9);
        CHECK(pose[0].translation.z <= 0.5 + 1e-9);
        if (t > 0.3 && t < 0.6) CHECK(smd::euler_zyx_from_quat(pose[spine].rotation).x == Approx(30.0 * pi / 180.0));
    }
}
