// smd-laban mocap: Effort-labelled gestures made from motion capture (issue 20). Each clip is cut
// into gesture windows; each window is played Sudden or Sustained and Strong or Light by the chosen
// renderings (effort_renderings.hpp), and the hands' (or the named joints') trajectories are
// written as takes, listed with their labels in a dataset manifest (smd-laban-dataset/1) that
// `train` and `eval` read.
#include "commands.hpp"
#include "tool_support.hpp"

#include <smd/animation/character_file.hpp>
#include <smd/animation/effort_renderings.hpp>
#include <smd/animation/partition.hpp>
#include <smd/animation/retarget.hpp>
#include <smd/io.hpp>
#include <smd/laban/dataset.hpp>

#include <filesystem>
#include <iostream>
#include <sstream>
#include <tuple>

namespace smd::laban_tool {

namespace {

namespace fs = std::filesystem;
namespace an = smd::animation;

struct MocapOptions {
    std::vector<std::string> inputs;
    std::string output;
    std::vector<std::string> renderings{"modifiers", "kinematic"};
    std::vector<std::string> joints; // empty: both hands
    double window = 1.6;
    double fps = 30.0;
    bool neutral = false; // also each window as performed, unlabelled (for smd-laban adapt --neutral)
};

// The joints to extract: the named ones, else both hands as the humanoid map finds them.
std::vector<std::size_t> joints_of(const an::CharacterFile& file, const std::vector<std::string>& names) {
    std::vector<std::size_t> out;
    if (!names.empty()) {
        out.reserve(names.size());
        for (const std::string& n : names)
            out.push_back(an::find_joint(file, n));
        return out;
    }
    std::string why;
    const auto map = an::find_humanoid(file.skeleton, an::partition_skeleton(file.skeleton), &why);
    if (!map) throw Error(Location{file.file, {}, {}, {}}, "is not a humanoid (" + why + "); name the joints with --joint");
    for (const auto& side : map->limbs) {
        const auto hand = side[std::size_t(an::LimbBone::hand)] ? side[std::size_t(an::LimbBone::hand)]
                                                                 : side[std::size_t(an::LimbBone::lower_arm)];
        if (hand) out.push_back(*hand);
    }
    return out;
}

int mocap(const MocapOptions& o) {
    std::vector<an::EffortRendering> renderings;
    renderings.reserve(o.renderings.size());
    for (const std::string& r : o.renderings)
        renderings.push_back(an::parse_effort_rendering(r));
    // Written under a fresh folder, renamed into place at the end: no half-made dataset is left.
    fs::path out = fs::path(o.output).lexically_normal();
    if (out.filename().empty()) out = out.parent_path(); // "dir/" is dir, not dir/.partial inside it
    const fs::path work = out.string() + ".partial";
    fs::remove_all(work);
    fs::create_directories(work);
    struct Cleanup {
        fs::path dir;
        ~Cleanup() {
            std::error_code ec;
            fs::remove_all(dir, ec); // gone already once renamed
        }
    } cleanup{work};
    laban::LabanDataset dataset;
    for (const std::string& input : o.inputs) {
        const an::CharacterFile file = an::read_character_file(input);
        if (file.clips.empty()) throw Error(Location{file.file, {}, {}, {}}, "has no animation");
        const std::vector<std::size_t> joints = joints_of(file, o.joints);
        const an::SkeletonPartition partition = an::partition_skeleton(file.skeleton);
        const std::string stem = fs::path(input).stem().string();
        std::size_t written = 0;
        for (const an::RawClip& raw : file.clips) {
            const an::Clip clip = smd::tools::within_file(
                file.file, [&] { return an::build_clip(raw, file.skeleton, o.fps); });
            an::GestureWindowParams params;
            params.seconds = o.window;
            // Windows where either joint moves (one list per clip, so both hands share them).
            std::vector<std::pair<std::size_t, std::size_t>> windows;
            for (const std::size_t j : joints)
                for (const auto& w : an::gesture_windows(clip, file.skeleton, an::to_matrix(file.placement), j, params))
                    if (std::find(windows.begin(), windows.end(), w) == windows.end()) windows.push_back(w);
            std::sort(windows.begin(), windows.end());
            for (std::size_t k = 0; k < windows.size(); ++k) {
                const an::Clip window = an::clip_window(clip, windows[k].first, windows[k].second);
                std::vector<std::tuple<an::EffortRendering, int, int>> plays;
                for (const an::EffortRendering rendering : renderings)
                    for (const int time : {1, -1})
                        for (const int weight : {1, -1})
                            plays.emplace_back(rendering, time, weight);
                if (o.neutral) plays.emplace_back(an::EffortRendering::kinematic, 0, 0);
                for (const auto& play : plays) {
                    // Plain names, not structured bindings: lambdas capture them (clang before 16).
                    const an::EffortRendering rendering = std::get<0>(play);
                    const int time = std::get<1>(play), weight = std::get<2>(play);
                    const an::Clip played = smd::tools::within_file(file.file, [&] {
                        return an::render_effort(window, file.skeleton, partition, time, weight, rendering, o.fps);
                    });
                    const bool neutral = time == 0 && weight == 0;
                    for (const std::size_t j : joints) {
                        std::ostringstream name;
                        name << stem << '/' << (raw.name.empty() ? "clip" : raw.name) << '-' << k + 1 << '-'
                             << (neutral ? "neutral" : an::to_string(rendering)) << '-'
                             << (time > 0 ? "sudden" : time < 0 ? "sustained" : "any") << '-'
                             << (weight > 0 ? "strong" : weight < 0 ? "light" : "any") << '-'
                             << file.skeleton.joints[j].name << ".smd.json";
                        std::string relative = name.str();
                        for (char& c : relative)
                            if (c == ' ' || c == '|' || c == ':') c = '_';
                        fs::create_directories((work / relative).parent_path());
                        smd::write_take(an::joint_take(file, played, j), (work / relative).string());
                        laban::LabelledExample e;
                        e.take = relative;
                        e.time = time;
                        e.weight = weight;
                        e.performer = stem;
                        e.shape = std::string(neutral ? "neutral" : an::to_string(rendering)) + ":" + raw.name + "#" +
                                  std::to_string(k + 1) + ":" + file.skeleton.joints[j].name;
                        dataset.examples.push_back(std::move(e));
                        ++written;
                    }
                }
            }
            std::cerr << "smd-laban mocap: " << smd::display_name(input) << ", '" << raw.name << "': "
                      << windows.size() << " gestures of " << o.window << " s × " << joints.size() << " joints × "
                      << renderings.size() << " renderings × 4 Efforts" << (o.neutral ? " + as performed" : "") << "\n";
        }
        if (written == 0)
            std::cerr << "smd-laban mocap: warning: " << smd::display_name(input)
                      << " has no gesture (no window where a joint travels 15 % of the height)\n";
    }
    laban::write_laban_dataset(dataset, (work / "dataset.json").string());
    fs::remove_all(out);
    fs::rename(work, out);
    std::cerr << "smd-laban mocap: " << dataset.examples.size() << " examples in " << (out / "dataset.json").string()
              << "\n";
    return smd::tools::kExitOk;
}

} // namespace

Subcommand add_mocap(CLI::App& app) {
    auto o = std::make_shared<MocapOptions>();
    CLI::App* c = app.add_subcommand(
        "mocap", "Effort-labelled gestures from motion capture: each clip cut into gesture windows, each played "
                 "Sudden/Sustained × Strong/Light by the thesis's modifiers (5.4.3) and by an independent kinematic "
                 "rendering, the hands' trajectories written as takes with a dataset manifest");
    c->add_option("INPUT", o->inputs, "animations (.bvh, .glb, .gltf): every clip of each is used")->required();
    c->add_option("-o,--output", o->output, "folder to write (dataset.json and the takes); replaced")->required();
    c->add_option("--rendering", o->renderings, "renderings: modifiers, kinematic (default: both)")->delimiter(',');
    c->add_option("-j,--joint", o->joints, "joints to extract (default: both hands, found by name)")->delimiter(',');
    c->add_option("--window", o->window, "gesture window length, s")->capture_default_str()->check(CLI::Range(0.3, 30.0));
    c->add_option("--fps", o->fps, "sampling rate of the takes")->capture_default_str()->check(CLI::PositiveNumber);
    c->add_flag("--with-neutral", o->neutral,
                "also write each window as performed, unlabelled (a neutral performance for smd-laban adapt)");
    return {c, [o] { return mocap(*o); }};
}

} // namespace smd::laban_tool
