// The second bundled character (data/characters/puppet): a rig of other proportions and colours that
// plays the mannequin's clips (its rig names their folder and scales their root motion), checked like
// the mannequin with forward kinematics at 60 Hz — it stands on y = 0 at its declared height, its feet
// stay on the ground, out of it and planted, its body does not pass through itself — and the bundled
// puppet.glb and puppet.stages.json are what building its sources gives, byte for byte.

#include "test_support.hpp"
#include "transfer_fixture.hpp"

#include <smd/animation/character_build.hpp>
#include <smd/animation/pose.hpp>
#include <smd/animation/rig.hpp>
#include <smd/io.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <optional>
#include <set>
#include <string>

using namespace smd::animation;

namespace {

constexpr double sample_rate = 60.0;
// The mannequin's tolerances, scaled as the puppet's legs are (its footing is the mannequin's, 0.8 ×).
constexpr double leg_scale = 0.8;
constexpr double contact_height = 0.02 * leg_scale;
constexpr double penetration_tolerance = 0.01 * leg_scale;
constexpr double slide_tolerance = 0.03 * leg_scale;

std::string project_data(const std::string& name) {
    return (std::filesystem::path(SMD_TEST_DATA_DIR) / ".." / ".." / "data" / name).lexically_normal().string();
}

const CharacterSources& puppet() {
    static const CharacterSources s = read_character_sources(project_data("characters/puppet"));
    return s;
}
const RigFile& rig() { return puppet().rig; }

const std::string& joint_name(std::size_t j) { return rig().skeleton.joints[j].name; }

// Capsules of joints within two hops may touch (transfer_fixture.hpp).
bool adjacent(std::size_t i, std::size_t j) { return smd::test::joints_adjacent(rig().skeleton, i, j); }

bool is_foot_joint(std::size_t joint) {
    return std::any_of(rig().groups.feet.begin(), rig().groups.feet.end(),
                       [&](const FootGroup& f) { return joint == f.ankle || joint == f.toe; });
}

double lowest(const WorldCapsule& c) { return std::min(c.a.y, c.b.y) - c.radius; }
double highest(const WorldCapsule& c) { return std::max(c.a.y, c.b.y) + c.radius; }

std::vector<std::vector<glm::dmat4>> sampled_world(const KeyframeClip& kc) {
    const Clip clip = build_clip(kc.raw, rig().skeleton, sample_rate);
    std::vector<std::vector<glm::dmat4>> world;
    for (std::size_t f = 0; f < clip.frame_count(); ++f)
        world.push_back(forward_kinematics(rig().skeleton, clip.frame(f)));
    return world;
}

glm::dvec3 apply(const glm::dmat4& m, const glm::dvec3& p) { return glm::dvec3(m * glm::dvec4(p, 1.0)); }

} // namespace

TEST_CASE("the puppet has the mannequin's joints, other proportions and other colours", "[puppet]") {
    const RigFile mannequin = read_rig(project_data("characters/mannequin/rig.json"));
    REQUIRE(rig().skeleton.size() == mannequin.skeleton.size());
    for (std::size_t j = 0; j < rig().skeleton.size(); ++j)
        CHECK(rig().skeleton.joints[j].name == mannequin.skeleton.joints[j].name);
    CHECK(rig().height == Approx(1.54));
    CHECK(mannequin.height - rig().height > 0.15);

    const std::vector<glm::dmat4> world = forward_kinematics(rig().skeleton, rest_pose(rig().skeleton));
    const std::vector<WorldCapsule> body = world_capsules(world, rig().capsules);
    double low = 1e9, top = -1e9;
    for (const WorldCapsule& c : body) {
        low = std::min(low, lowest(c));
        top = std::max(top, highest(c));
    }
    CHECK(low == Approx(0.0).margin(1e-9));
    CHECK(top == Approx(rig().height).margin(0.01));
    for (const FootGroup& foot : rig().groups.feet)
        for (const JointPoint& p : foot.sole)
            CHECK(apply(world[p.joint], p.point).y == Approx(0.0).margin(1e-9));
    // Stockier: a wider chest than the mannequin's for a shorter body.
    const auto chest_width = [](const RigFile& r) {
        for (const Capsule& c : r.capsules)
            if (c.joint == r.groups.chest) return std::abs(c.a.x - c.b.x) + 2 * c.radius;
        return 0.0;
    };
    CHECK(chest_width(rig()) > chest_width(mannequin));
    for (std::size_t i = 0; i < body.size(); ++i)
        for (std::size_t k = i + 1; k < body.size(); ++k)
            if (!adjacent(body[i].joint, body[k].joint)) {
                INFO(joint_name(body[i].joint) << " / " << joint_name(body[k].joint));
                CHECK(capsule_gap(body[i], body[k]) >= 0.0);
            }

    // Three colours (coat, wood, trousers), none of them the mannequin's grey.
    REQUIRE(rig().color);
    REQUIRE(rig().capsule_colors.size() == rig().capsules.size());
    std::set<std::array<float, 4>> colours;
    for (const auto& c : rig().capsule_colors) {
        const glm::vec4 v = c.value_or(*rig().color);
        colours.insert({v.r, v.g, v.b, v.a});
    }
    CHECK(colours.size() == 3);
    CHECK(colours.count({0.78f, 0.80f, 0.84f, 1.0f}) == 0);
    CHECK_FALSE(mannequin.color);
}

TEST_CASE("the puppet's clips are the mannequin's, their root motion scaled by its legs", "[puppet]") {
    CHECK(rig().clips_folder == "../mannequin/clips");
    CHECK(rig().clip_root_scale == leg_scale);
    const RigFile mannequin = read_rig(project_data("characters/mannequin/rig.json"));
    const std::vector<KeyframeClip> originals =
        read_keyframe_clips(project_data("characters/mannequin/clips"), mannequin.skeleton);
    const smd::Library library = smd::read_library(project_data("actions/default.library.json"));
    REQUIRE(puppet().clips.size() == library.actions.size() + 3); // and Kiss, Slap, Slapped
    REQUIRE(originals.size() == puppet().clips.size());
    for (std::size_t i = 0; i < originals.size(); ++i) {
        const KeyframeClip& p = puppet().clips[i];
        const KeyframeClip& m = originals[i];
        INFO("clip " << m.raw.name);
        CHECK(p.raw.name == m.raw.name);
        CHECK(p.stride_m == Approx(leg_scale * m.stride_m));
        CHECK(p.duration == m.duration);
        CHECK(p.stages.ends == m.stages.ends);
        std::vector<Transform> pp(rig().skeleton.size()), pm(mannequin.skeleton.size());
        for (double t : m.key_times) {
            evaluate(p.raw, rig().skeleton, t, pp);
            evaluate(m.raw, mannequin.skeleton, t, pm);
            CHECK(glm::length(pp[0].translation - leg_scale * pm[0].translation) < 1e-9);
            for (std::size_t j = 0; j < pp.size(); ++j)
                CHECK(std::abs(glm::dot(pp[j].rotation, pm[j].rotation)) == Approx(1.0).margin(1e-12));
        }
    }
}

TEST_CASE("puppet clips keep the feet on the ground, out of it and planted", "[puppet]") {
    for (const KeyframeClip& c : puppet().clips) {
        const auto world = sampled_world(c);
        std::vector<std::optional<glm::dvec3>> anchors;
        for (std::size_t f = 0; f < world.size(); ++f) {
            INFO("clip " << c.raw.name << ", frame " << f);
            double low = 1e9, foot_low = 1e9;
            for (const WorldCapsule& s : world_capsules(world[f], rig().capsules)) {
                low = std::min(low, lowest(s));
                if (is_foot_joint(s.joint)) foot_low = std::min(foot_low, lowest(s));
            }
            CHECK(low >= -penetration_tolerance);
            if (!c.jumping) CHECK(foot_low <= contact_height);
            // A sole point touching the ground stays where it touched down.
            std::size_t k = 0;
            for (const FootGroup& foot : rig().groups.feet)
                for (const JointPoint& point : foot.sole) {
                    if (anchors.size() <= k) anchors.emplace_back();
                    const glm::dvec3 x = apply(world[f][point.joint], point.point);
                    if (x.y > contact_height) {
                        anchors[k].reset();
                    } else if (!anchors[k]) {
                        anchors[k] = x;
                    } else {
                        INFO(foot.name << " sole point " << k);
                        CHECK(std::hypot(x.x - anchors[k]->x, x.z - anchors[k]->z) < slide_tolerance);
                    }
                    ++k;
                }
        }
    }
}

TEST_CASE("puppet poses have no self-intersection", "[puppet]") {
    for (const KeyframeClip& c : puppet().clips) {
        std::size_t overlaps = 0;
        for (const auto& w : sampled_world(c)) {
            const std::vector<WorldCapsule> body = world_capsules(w, rig().capsules);
            for (std::size_t i = 0; i < body.size(); ++i)
                for (std::size_t k = i + 1; k < body.size(); ++k)
                    if (!adjacent(body[i].joint, body[k].joint) && capsule_gap(body[i], body[k]) < 0.0) {
                        ++overlaps;
                        INFO("clip " << c.raw.name << ": " << joint_name(body[i].joint) << " / "
                                     << joint_name(body[k].joint) << ", gap " << capsule_gap(body[i], body[k]));
                        CHECK(capsule_gap(body[i], body[k]) >= 0.0);
                    }
        }
        INFO("clip " << c.raw.name);
        CHECK(overlaps == 0);
    }
}

TEST_CASE("the bundled puppet.glb and its stages are what its sources build", "[puppet]") {
    // What `smd-character data/characters/puppet -o data/characters/puppet.glb --stages
    // data/characters/puppet.stages.json` writes (data/characters/README.md).
    const BuiltCharacter built = build_character(puppet().name, rig(), puppet().clips);
    CHECK(puppet().name == "puppet");
    REQUIRE(built.gltf.characters.size() == 1);
    CHECK(built.gltf.characters[0].meshes.size() == 3); // one mesh per colour
    const std::string dir = smd::test::scratch_dir("puppet_rebuild");
    write_glb(built.gltf, dir + "/puppet.glb");
    write_stages(built.stages, dir + "/puppet.stages.json");
    INFO("rebuild with: smd-character data/characters/puppet -o data/characters/puppet.glb --stages "
         "data/characters/puppet.stages.json");
    // (Parenthesized: Catch would print both files on a failure.)
    CHECK((smd::test::slurp(dir + "/puppet.glb") == smd::test::slurp(project_data("characters/puppet.glb"))));
    CHECK((smd::test::slurp(dir + "/puppet.stages.json") ==
           smd::test::slurp(project_data("characters/puppet.stages.json"))));
    // Small like the mannequin's.
    CHECK(std::filesystem::file_size(project_data("characters/puppet.glb")) <
          std::filesystem::file_size(project_data("characters/mannequin.glb")) * 11 / 10);
}
