// Third-party game rigs stay whole (issue 21): RobotExpressive and two Quaternius characters
// (../shared/data/gltf, CC0; skipped with a message when absent) keep their feet as IK bones under
// the root, beside the legs. The bundled doodle (data/examples/main.smd.json), recognized with the
// default library and played through a hand-written mapping of its actions to each character's own
// clips, and by the default library alone (the character's own clips matched by name, the others
// retargeted from the mannequin's), must keep every attachment (a helper that stays with a body
// joint in the character's own clips) within 3 % of the character's height of what its own clips
// show, and move a limb in every action segment.
#include <smd/animation/action_clips.hpp>
#include <smd/animation/attachments.hpp>
#include <smd/animation/laban_modifiers.hpp>
#include <smd/animation/retarget.hpp>
#include <smd/animation/scene_transfer.hpp>
#include <smd/animation/stages.hpp>
#include <smd/animation/segment_extras.hpp>
#include <smd/io.hpp>
#include <smd/recognition/recognize.hpp>

#include "../animation/transfer_fixture.hpp"
#include "../animation/contact_slide.hpp"
#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <cctype>
#include <filesystem>

namespace an = smd::animation;

namespace {

// The character's own clip for an action, by the names game packs use ("CharacterArmature|Walk").
std::optional<std::string> own_clip(const an::CharacterFile& file, const std::string& action) {
    static const std::map<std::string, std::vector<std::string>> names{
        {"Walk", {"walk", "walking"}},     {"Idle", {"idle", "idle_neutral"}}, {"Jump", {"jump"}},
        {"Punch", {"punch", "punch_right"}}, {"Greet", {"wave"}},             {"Dance", {"dance"}},
        {"Kick", {"kick", "kick_right"}}};
    const auto it = names.find(action);
    if (it == names.end()) return std::nullopt;
    for (const std::string& wanted : it->second)
        for (const an::RawClip& c : file.clips) {
            std::string n = c.name.substr(c.name.find('|') == std::string::npos ? 0 : c.name.find('|') + 1);
            std::transform(n.begin(), n.end(), n.begin(), [](unsigned char ch) { return char(std::tolower(ch)); });
            if (n == wanted) return c.name;
        }
    return std::nullopt;
}


// The scene of the doodle played by `set`: each attachment within 3 % of the height of what the
// character's own clips show, and every action segment moving a limb.
void check_scene(const an::ActionClipSet& set, const an::CharacterFile& file, const smd::Take& take,
                 const smd::ActionList& actions, double min_turn_degrees) {
    const std::vector<an::Attachment>& attached = set.rig.partition.attachments;
    const glm::dmat4 placement = an::to_matrix(set.rig.placement);
    const double height = an::rest_height(set.rig.skeleton, placement);
    std::string which;
    for (const an::Attachment& a : attached)
        which += set.rig.skeleton.joints[a.joint].name + " on " + set.rig.skeleton.joints[a.anchor].name + ", ";
    INFO("attachments: " << which << "height " << height);
    // Both feet, on their shins; the pole targets swing free (1.5–12 % of the height from any joint).
    REQUIRE(attached.size() == 2);
    for (const an::Attachment& a : attached) {
        const std::string helper = set.rig.skeleton.joints[a.joint].name;
        const std::string anchor = set.rig.skeleton.joints[a.anchor].name;
        CHECK(helper.starts_with("Foot."));
        CHECK(anchor == "LowerLeg." + helper.substr(5));
    }
    // What the character's own clips show: each attachment's largest distance from its place.
    std::vector<double> own_error(attached.size(), 0.0);
    for (const an::RawClip& raw : file.clips) {
        const std::vector<double> e =
            an::attachment_errors(set.rig.skeleton, attached, an::build_clip(raw, file.skeleton, 30.0), placement);
        for (std::size_t k = 0; k < e.size(); ++k)
            own_error[k] = std::max(own_error[k], e[k]);
    }
    an::SceneParams params;
    const an::Scene scene = an::transfer_scene(take, actions, set, an::Ground::plane(), params);
    REQUIRE(scene.gltf.characters.size() == 1);
    const an::GltfOutputCharacter& c = scene.gltf.characters[0];
    const an::Clip& clip = c.animations.front().clip;
    const std::vector<double> out = an::attachment_errors(c.skeleton, attached, clip, an::to_matrix(c.placement));
    for (std::size_t k = 0; k < attached.size(); ++k) {
        INFO(set.rig.skeleton.joints[attached[k].joint].name << ": " << out[k] / height * 100.0
                                                             << " % of the height off, own clips "
                                                             << own_error[k] / height * 100.0 << " %");
        CHECK(out[k] <= own_error[k] + 0.03 * height);
    }
    // Every action segment moves a limb: some limb joint turns by min_turn_degrees or more within it
    // (10° for the library played alone; 1° through the mapping, whose Stomp falls back to Idle).
    const auto map = an::find_humanoid(c.skeleton, set.rig.partition);
    REQUIRE(map);
    std::vector<std::size_t> limbs;
    for (const auto& side : map->limbs)
        for (const auto& j : side)
            if (j) limbs.push_back(*j);
    for (const an::SegmentRecord& s : an::read_segments_extras(c.animations.front().extras_json, "", "")) {
        const auto f0 = std::size_t(std::lround(s.t0 * clip.rate_hz));
        const auto f1 = std::min(clip.frame_count() - 1, std::size_t(std::lround(s.t1 * clip.rate_hz)));
        double most = 0.0;
        for (const std::size_t j : limbs)
            for (std::size_t f = f0; f <= f1; ++f) {
                const double d = std::abs(glm::dot(clip.at(f0, j).rotation, clip.at(f, j).rotation));
                most = std::max(most, 2.0 * std::acos(std::min(1.0, d)));
            }
        INFO(s.action << " at " << s.t0 << " s: limbs turn up to " << most * 180.0 / 3.14159265 << "°");
        CHECK(most >= min_turn_degrees * 3.14159265 / 180.0);
    }
}

// The third-party rigs present beside the project (name, path), a warning for each one absent.
std::vector<std::pair<std::string, std::string>> present_rigs() {
    std::vector<std::pair<std::string, std::string>> out;
    for (const char* name : {"gltf/threejs_RobotExpressive/RobotExpressive.glb",
                             "gltf/quaternius_showcase/cyberpunk_pack_Character.glb",
                             "gltf/quaternius_showcase/platformer_game_pack_Character.glb"}) {
        if (const auto path = smd::test::shared_data_path(name))
            out.emplace_back(name, *path);
        else
            WARN("not checked: ../shared/data/" << name << " is not present");
    }
    return out;
}

} // namespace

TEST_CASE("third-party rigs keep their IK feet on their legs through the transfer of the bundled doodle",
          "[story][rigs][shared]") {
    const std::string library_path = smd::test::default_library_path();
    const smd::Library library = smd::read_library(library_path);
    const std::filesystem::path examples = std::filesystem::path(library_path).parent_path().parent_path() / "examples";
    const smd::Take take = smd::read_take((examples / "main.smd.json").string());
    const smd::ActionList actions = smd::recognition::recognize(take, library);
    const auto rigs = present_rigs();
    if (rigs.empty()) SMD_SKIP("no third-party character in ../shared/data/gltf; nothing checked");
    for (const auto& [name, found] : rigs) {
        const std::string* path = &found;
        INFO(name);
        const an::CharacterFile file = an::read_character_file(*path);
        for (const bool alone : {false, true}) {
            INFO((alone ? "the default library alone (its clips retargeted, the character's own matched by name)"
                        : "a hand-written mapping to the character's own clips"));
            smd::Library mapped = library;
            if (!alone) {
                int own = 0;
                for (smd::ActionSpec& a : mapped.actions) {
                    a.clip.reset();
                    if (const auto clip = own_clip(file, a.name)) {
                        a.clip = smd::ClipRef{*path, *clip};
                        ++own;
                    }
                }
                REQUIRE(own >= 4);
            }
            an::ActionClipOptions options;
            options.character_file = *path;
            options.scale = 0.0;
            const an::ActionClipSet set = an::load_action_clips(mapped, library_path, options);
            if (alone) {
                // Every action of the library has a clip: none falls back.
                for (const auto& [action, why] : set.fallbacks)
                    if (library.find_action(action)) FAIL_CHECK(action << " falls back: " << why);
                // The retargeted clips stand on the ground as the character's own do: their lowest
                // foot within 1 % of the height of its own Idle's.
                const auto map = an::find_humanoid(set.rig.skeleton, set.rig.partition);
                REQUIRE(map);
                const glm::dmat4 placement = an::to_matrix(set.rig.placement);
                std::vector<glm::dmat4> world(set.rig.skeleton.size());
                const auto lowest_foot = [&](const an::Clip& clip) {
                    double y = 1e9;
                    for (std::size_t f = 0; f < clip.frame_count(); ++f) {
                        an::forward_kinematics(set.rig.skeleton, clip.frame(f), world, placement);
                        for (const auto& side : map->limbs)
                            y = std::min(y, world[*side[std::size_t(an::LimbBone::foot)]][3].y);
                    }
                    return y;
                };
                const double own = lowest_foot(set.clips.at("Idle").clip);
                const double height = an::rest_height(set.rig.skeleton, placement);
                for (const auto& [action, from] : set.origin) {
                    if (from == "own") continue;
                    INFO(action << ": lowest foot at " << lowest_foot(set.clips.at(action).clip) << " m, own Idle's "
                                << own << " m");
                    CHECK(std::abs(lowest_foot(set.clips.at(action).clip) - own) < 0.01 * height);
                }
            }
            check_scene(set, file, take, actions, alone ? 10.0 : 1.0);
        }
    }
}

TEST_CASE("stylizing third-party clips: stages that are not all execution, the feet kept, the bend bounded",
          "[story][rigs][shared][laban]") {
    const auto rigs = present_rigs();
    if (rigs.empty()) SMD_SKIP("no third-party character in ../shared/data/gltf; nothing checked");
    for (const auto& [name, found] : rigs) {
        const std::string* path = &found;
        const an::CharacterFile file = an::read_character_file(*path);
        an::SkeletonPartition partition = an::partition_skeleton(file.skeleton);
        partition.attachments = an::find_attachments(file, partition);
        const glm::dmat4 placement = an::to_matrix(file.placement);
        const double height = an::rest_height(file.skeleton, placement);
        std::vector<glm::dmat4> world(file.skeleton.size());
        // The largest lean of the pelvis → head line from the vertical over a clip, degrees.
        const auto lean = [&](const an::Clip& clip) {
            double most = 0.0;
            for (std::size_t f = 0; f < clip.frame_count(); ++f) {
                an::forward_kinematics(file.skeleton, clip.frame(f), world, placement);
                const glm::dvec3 d = glm::dvec3(world[partition.head][3]) - glm::dvec3(world[partition.pelvis][3]);
                most = std::max(most, std::acos(std::clamp(d.y / glm::length(d), -1.0, 1.0)) * 180.0 / 3.14159265358979);
            }
            return most;
        };
        for (const an::RawClip& raw : file.clips) {
            const an::Clip clip = an::build_clip(raw, file.skeleton, 30.0);
            if (clip.duration() < 0.4) continue;
            INFO(name << ", clip '" << raw.name << "'");
            const an::Stages stages = an::extract_stages(clip, file.skeleton);
            // A one-shot action has some stage besides execution: Time and Weight have an
            // anticipation or a follow-through to shape (RobotExpressive's Punch was all execution).
            std::string plain;
            for (const char ch : raw.name.substr(raw.name.find('|') == std::string::npos ? 0 : raw.name.find('|') + 1))
                if (std::isalpha(static_cast<unsigned char>(ch))) plain += char(std::tolower(static_cast<unsigned char>(ch)));
            for (const char* one_shot : {"punch", "wave", "kick", "thumbsup", "jump", "death", "hitrecieve", "interact"})
                if (plain.starts_with(one_shot) && plain.find("idle") == std::string::npos) {
                    INFO("stages " << stages.ends[0] << " " << stages.ends[1] << " " << stages.ends[2] << " "
                                   << stages.ends[3] << " " << stages.ends[4]);
                    CHECK((stages.ends[2] - stages.ends[1]) < clip.duration() - 1e-9);
                }
            const double neutral = lean(clip);
            for (const double weight : {-1.0, 1.0}) {
                an::StylizeParams params;
                const an::StylizedClip out = an::stylize(clip, file.skeleton, partition, stages, std::nullopt, weight, params);
                INFO("Weight " << weight << ": lean " << lean(out.clip) << "°, neutral " << neutral << "°");
                // A clip that stays upright leans at most 40° further: the reshape (0.1 rad a bone
                // over a six-joint spine, 34°, shared by a longer one) and Strong's doubled motion.
                // (Clips that lie down or crouch, Death and Duck, double their own lean by the thesis's
                // Weight.)
                if (neutral < 20.0) CHECK(lean(out.clip) <= neutral + 40.0);
                for (const double e : an::attachment_errors(file.skeleton, partition.attachments, out.clip, placement))
                    CHECK(e < 1e-9 * height);
            }
        }
    }
}

TEST_CASE("the bundled Kiss played by two RobotExpressives: the contacts' IK keeps the IK feet on the shins",
          "[story][rigs][shared][contacts]") {
    const auto path = smd::test::shared_data_path("gltf/threejs_RobotExpressive/RobotExpressive.glb");
    if (!path) SMD_SKIP("../shared/data/gltf/threejs_RobotExpressive/RobotExpressive.glb is not present");
    const std::string library_path = smd::test::default_library_path();
    const smd::Library library = smd::read_library(library_path);
    const std::filesystem::path examples = std::filesystem::path(library_path).parent_path().parent_path() / "examples";
    const smd::Take take = smd::read_take((examples / "kiss.smd.json").string());
    const smd::ActionList actions = smd::recognition::recognize(take, library);
    REQUIRE(actions.interactions.size() == 1);
    an::ActionClipOptions options;
    options.character_file = *path;
    options.scale = 0.0;
    const an::ActionClipSet set = an::load_action_clips(library, library_path, options);
    REQUIRE(set.clips.count("Kiss") == 1); // retargeted from the mannequin's
    an::SceneParams params;
    params.interactions = library.interactions;
    const an::Scene scene = an::transfer_scene(take, actions, an::SceneCast{&set, {}}, an::Ground::plane(), params);
    const std::vector<an::InteractionRecord> played = an::read_interaction_extras(scene.gltf.scene_extras_json, "", "");
    REQUIRE(played.size() == 1);
    CHECK(played[0].method == "contacts");
    CHECK(!played[0].contacts.empty());
    const double height = an::rest_height(set.rig.skeleton, an::to_matrix(set.rig.placement));
    REQUIRE(scene.gltf.characters.size() == 2);
    REQUIRE(set.rig.partition.attachments.size() == 2);
    for (const an::GltfOutputCharacter& c : scene.gltf.characters)
        for (const double e : an::attachment_errors(c.skeleton, set.rig.partition.attachments, c.animations.front().clip,
                                                    an::to_matrix(c.placement))) {
            INFO(c.name << ": a foot " << e / height * 100.0 << " % of the height off its shin");
            CHECK(e < 1e-9 * height);
        }
}

TEST_CASE("the mannequin's clips retargeted onto third-party rigs keep their planted feet and the IK feet on the shins",
          "[story][rigs][shared][retarget][contacts]") {
    const auto rigs = present_rigs();
    if (rigs.empty()) SMD_SKIP("no third-party character in ../shared/data/gltf; nothing checked");
    const an::CharacterFile from = an::read_character_file(
        (std::filesystem::path(smd::test::default_library_path()).parent_path().parent_path() / "characters" /
         "mannequin.glb")
            .string());
    const an::SkeletonPartition pf = an::partition_skeleton(from.skeleton);
    const auto source_map = an::find_humanoid(from.skeleton, pf);
    REQUIRE(source_map);
    const an::RetargetCharacter source{&from.skeleton, an::to_matrix(from.placement), *source_map, {}};
    const auto feet = [](const an::HumanoidMap& m) {
        return std::array<std::size_t, 2>{*m.limbs[0][std::size_t(an::LimbBone::foot)],
                                          *m.limbs[1][std::size_t(an::LimbBone::foot)]};
    };
    for (const auto& [name, path] : rigs) {
        const an::CharacterFile file = an::read_character_file(path);
        an::SkeletonPartition partition = an::partition_skeleton(file.skeleton);
        partition.attachments = an::find_attachments(file, partition);
        const auto map = an::find_humanoid(file.skeleton, partition);
        REQUIRE(map);
        const an::RetargetCharacter target{&file.skeleton, an::to_matrix(file.placement), *map, partition.attachments};
        const double height = an::rest_height(file.skeleton, target.placement);
        an::RetargetParams off;
        off.keep_contacts = false;
        const an::Retargeter plain(source, target, off), kept(source, target);
        double before_worst = 0.0, after_worst = 0.0;
        std::size_t corrected = 0, unreached = 0;
        for (const an::RawClip& raw : from.clips) {
            const an::Clip clip = an::build_clip(raw, from.skeleton, 30.0);
            an::RetargetReport report;
            const an::Clip before = plain.retarget(clip), after = kept.retarget(clip, &report);
            const smd::test::FootedClip s{&from.skeleton, source.placement, &clip, feet(source.map)};
            const auto slide = [&](const an::Clip& c) {
                return smd::test::contact_slide(s, {&file.skeleton, target.placement, &c, feet(*map)}, kept.hip_ratio());
            };
            const smd::test::ContactSlide b = slide(before), a = slide(after);
            INFO(name << ", " << raw.name << ": feet slide up to " << b.worst / height * 100.0 << " % of the height "
                      << "turned joint by joint, " << a.worst / height * 100.0 << " % with the contacts kept; "
                      << report.unreached << " of " << report.corrected << " IK frames × legs out of reach");
            if (report.unreached == 0)
                CHECK(a.worst <= 1e-4 * height);
            else
                CHECK(a.worst <= 0.1 * b.worst + 1e-4 * height);
            // The IK moved the shins; the IK feet went with them.
            for (const double e : an::attachment_errors(file.skeleton, partition.attachments, after, target.placement))
                CHECK(e < 1e-9 * height);
            before_worst = std::max(before_worst, b.worst);
            after_worst = std::max(after_worst, a.worst);
            corrected += report.corrected;
            unreached += report.unreached;
        }
        WARN(name << ": planted feet slide up to " << before_worst / height * 100.0 << " % of the height → "
                  << after_worst / height * 100.0 << " %; IK on " << corrected << " frames × legs, " << unreached
                  << " out of reach");
        CHECK(double(unreached) < 0.03 * double(corrected));
    }
}
