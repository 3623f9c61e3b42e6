// smd-view: a .glb (with, optionally, the take it was made from and its action list) as one
// self-contained HTML page that plays it with three.js — no network when it is viewed.
//
// Decisions: docs/tools.md#smd-view (the pinned three.js 0.147.0, inlined and compiled in). Here:
//  - The glb goes into the page as base64, after its container is checked by the glTF reader's
//    own check (smd::animation::glb_json_chunk) and its JSON chunk parses. The played animation's
//    extras.segments are read here and passed to the page as data, as are the take's positions
//    (0.1 mm, 0.1 ms) and the action list.
//  - Every "<" of the page's JSON data is written \u003c, so no value can close its <script>.
#include "assets.hpp"
#include "page.hpp"
#include "tool_support.hpp"

#include <smd/action_times.hpp>
#include <smd/io.hpp>

#include <filesystem>
#include <iostream>
#include <optional>
#include <string>

using smd::view::json;

int main(int argc, char** argv) {
    const std::string three = std::string(smd::view::assets::three_version);
    CLI::App app{
        "Write one self-contained HTML page (no network needed to view it) that plays a .glb with three.js " + three +
            ":\norbit controls, a ground grid, a timeline of the action segments; with --take, the doodle coloured\n"
            "by action and the characters' ground trajectories.\n"
            "Exit 0 ok, 1 bad input, 2 usage.",
        "smd-view"};
    app.set_version_flag("--version", std::string("smd-view ") + SMD_VERSION + " (three.js " + three + ")");
    std::string glb, take_path, actions_path, animation, output = "-";
    app.add_option("GLB", glb, ".glb to show (- for standard input)")->required();
    app.add_option("--take", take_path, "take (smd-take/1 or smd-stream/1) whose doodle to draw");
    app.add_option("--actions", actions_path, "action list (smd-actions/1) for the timeline and the doodle's colours");
    app.add_option("-a,--animation", animation, "animation to play (default: 'scene', else the first)");
    app.add_option("-o,--output", output, "HTML page to write (- for standard output)")->capture_default_str();

    return smd::tools::run(app, argc, argv, [&] {
        if (int(glb == "-") + int(take_path == "-") + int(actions_path == "-") > 1) {
            std::cerr << "smd-view: only one input can be standard input (-)\n";
            return smd::tools::kExitUsage;
        }
        const std::string glb_name = smd::display_name(glb);
        const std::string bytes = smd::read_text(glb);
        const std::string title = glb == "-" ? glb_name : std::filesystem::path(glb).filename().string();
        json data = smd::view::animation_data(smd::view::glb_json(bytes, glb_name), animation, glb_name, title);
        std::optional<smd::Take> take;
        data["take"] = nullptr;
        if (!take_path.empty()) {
            take = smd::read_any_take(take_path);
            data["take"] = smd::view::take_data(*take, smd::display_name(take_path));
        }
        data["actions"] = nullptr;
        if (!actions_path.empty()) {
            smd::ActionList actions = smd::read_actions(actions_path);
            if (take) {
                // The samples decide the times, as smd-transfer reads them (stale t0 / t1: a warning).
                smd::AlignedActions aligned = smd::align_action_times(actions, *take, smd::display_name(actions_path),
                                                                      smd::display_name(take_path));
                for (const std::string& w : aligned.warnings)
                    std::cerr << "smd-view: warning: " << w << "\n";
                actions = std::move(aligned.actions);
            }
            data["actions"] = smd::view::actions_data(actions, smd::display_name(actions_path), take ? &*take : nullptr,
                                                      smd::display_name(take_path));
        }
        const std::string page = smd::view::page_html(data, title, bytes);
        if (smd::view::large_page(page))
            std::cerr << "smd-view: warning: the page is " << (page.size() + 500000) / 1000000
                      << " MB (over 20 MB): browsers may be slow to open it\n";
        smd::write_text_atomic(output, page);
        return smd::tools::kExitOk;
    });
}
