// smd-view: a .glb (with, optionally, the take it was made from and its action list) as one
// self-contained HTML page that plays it with three.js — no network when it is viewed.
//
// Decisions:
//  - three.js is 0.147.0, the last release whose examples/js/ still has the non-module GLTFLoader
//    and OrbitControls: the page inlines build/three.min.js and those two as plain <script>s, with
//    no module loader, import map or bundler. The files come from npm (js/package-lock.json,
//    installed by scripts/js-deps) and are compiled into the tool at build time (embed.cmake), so
//    an installed smd-view needs nothing beside it.
//  - The glb goes into the page as base64, after its container is checked by the glTF reader's
//    own check (smd::animation::glb_json_chunk) and its JSON chunk parses. The played animation's
//    extras.segments are read here and passed to the page as data, as are the take's positions
//    (0.1 mm, 0.1 ms) and the action list.
//  - Every "<" of the page's JSON data is written \u003c, so no value can close its <script>.
#include "assets.hpp"
#include "tool_support.hpp"

#include <smd/animation/gltf.hpp>
#include <smd/io.hpp>

#include <smd/internal/json.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <string>
#include <string_view>

namespace {

using nlohmann::json;

constexpr std::size_t kLargePage = 20'000'000; // bytes: past it, warn

[[noreturn]] void fail(const std::string& file, const std::string& where, const std::string& message) {
    throw smd::Error(smd::Location{file, {}, {}, where}, message);
}

// The glb's JSON chunk, its container checked by the glTF reader's own check (magic, version,
// length, chunk table), read by the reading layer.
json glb_json(std::string_view bytes, const std::string& file) {
    const std::string_view chunk = smd::animation::glb_json_chunk(bytes, file);
    json document;
    try {
        // The reading layer's lexer: bounded nesting and located errors, like every other reader.
        smd::json::Reader reader(chunk, file);
        document = smd::json::build<json>(reader);
        reader.finish();
    } catch (const smd::Error& e) {
        smd::Location at = e.location();
        at.where = "JSON chunk";
        throw smd::Error(std::move(at), "not valid JSON: " + e.message());
    }
    if (!document.is_object() || !document.contains("asset"))
        fail(file, "JSON chunk", "is not a glTF document (no 'asset')");
    return document;
}

std::string quoted(const std::string& s) { return "'" + s + "'"; }

// The animation the page plays: `wanted`, else "scene", else the first; -1 when there is none.
int played_animation(const json& document, const std::string& wanted, const std::string& file) {
    const json empty = json::array();
    const json& animations = document.contains("animations") ? document["animations"] : empty;
    if (!animations.is_array()) fail(file, "animations", "is not an array");
    auto name_of = [&](std::size_t i) {
        const json& a = animations[i];
        return a.is_object() && a.contains("name") && a["name"].is_string() ? a["name"].get<std::string>()
                                                                            : "animation " + std::to_string(i);
    };
    if (!wanted.empty()) {
        std::string names;
        for (std::size_t i = 0; i < animations.size(); ++i) {
            if (name_of(i) == wanted) return int(i);
            names += (names.empty() ? "" : ", ") + quoted(name_of(i));
        }
        fail(file, "",
             "has no animation " + quoted(wanted) + (names.empty() ? " (it has none)" : " (it has " + names + ")"));
    }
    for (std::size_t i = 0; i < animations.size(); ++i)
        if (name_of(i) == "scene") return int(i);
    return animations.empty() ? -1 : 0;
}

// extras.segments of an animation: [{"action", "t0", "t1", "effort"?}], checked.
json animation_segments(const json& animation, const std::string& file, const std::string& where) {
    json out = json::array();
    if (!animation.contains("extras") || !animation["extras"].is_object() || !animation["extras"].contains("segments"))
        return out;
    const json& segments = animation["extras"]["segments"];
    if (!segments.is_array()) fail(file, where + ", extras.segments", "is not an array");
    for (std::size_t k = 0; k < segments.size(); ++k) {
        const json& s = segments[k];
        const std::string at = where + ", extras.segments[" + std::to_string(k) + "]";
        if (!s.is_object() || !s.contains("action") || !s["action"].is_string())
            fail(file, at, "needs an 'action' name");
        for (const char* key : {"t0", "t1"})
            if (!s.contains(key) || !s[key].is_number() || !std::isfinite(s[key].get<double>()))
                fail(file, at, std::string("needs a finite number '") + key + "'");
        if (s["t1"].get<double>() < s["t0"].get<double>()) fail(file, at, "ends (t1) before it starts (t0)");
        json segment = {{"action", s["action"]}, {"t0", s["t0"]}, {"t1", s["t1"]}};
        if (s.contains("effort")) segment["effort"] = s["effort"];
        out.push_back(std::move(segment));
    }
    return out;
}

double rounded(double value, double unit) { return std::round(value / unit) * unit; }

json take_data(const smd::Take& take, const std::string& file) {
    json tracks = json::array();
    for (const smd::Track& track : take.tracks) {
        json t = json::array();
        json p = json::array();
        for (const smd::Sample& s : track.samples) {
            t.push_back(rounded(s.t, 1e-4));
            for (int axis = 0; axis < 3; ++axis)
                p.push_back(rounded(s.p[axis], 1e-4));
        }
        tracks.push_back({{"id", track.id}, {"character", track.character}, {"t", std::move(t)}, {"p", std::move(p)}});
    }
    return {{"file", file}, {"tracks", std::move(tracks)}};
}

json actions_data(const smd::ActionList& list, const std::string& file, const smd::Take* take,
                  const std::string& take_file) {
    json tracks = json::array();
    for (const smd::TrackActions& track : list.tracks) {
        const smd::Track* samples = take ? take->find(track.id) : nullptr;
        if (take && !samples) fail(file, "track " + quoted(track.id), "is not a track of " + take_file);
        json segments = json::array();
        for (std::size_t k = 0; k < track.actions.size(); ++k) {
            const smd::ActionSegment& a = track.actions[k];
            if (samples && a.last >= samples->size())
                fail(file, "track " + quoted(track.id) + ", action " + std::to_string(k),
                     "ends at sample " + std::to_string(a.last) + " but the track of " + take_file + " has " +
                         std::to_string(samples->size()));
            segments.push_back({{"action", a.action},
                                {"first", a.first},
                                {"last", a.last},
                                {"t0", a.t0},
                                {"t1", a.t1},
                                {"match", smd::to_string(a.match)}});
        }
        tracks.push_back({{"id", track.id}, {"segments", std::move(segments)}});
    }
    return {{"file", file}, {"tracks", std::move(tracks)}};
}

std::string base64(std::string_view bytes) {
    static constexpr char digits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((bytes.size() + 2) / 3 * 4);
    std::size_t i = 0;
    for (; i + 2 < bytes.size(); i += 3) {
        const std::uint32_t v = std::uint32_t(std::uint8_t(bytes[i])) << 16 |
                                std::uint32_t(std::uint8_t(bytes[i + 1])) << 8 | std::uint8_t(bytes[i + 2]);
        out += digits[v >> 18 & 63];
        out += digits[v >> 12 & 63];
        out += digits[v >> 6 & 63];
        out += digits[v & 63];
    }
    if (i < bytes.size()) {
        std::uint32_t v = std::uint32_t(std::uint8_t(bytes[i])) << 16;
        if (i + 1 < bytes.size()) v |= std::uint32_t(std::uint8_t(bytes[i + 1])) << 8;
        out += digits[v >> 18 & 63];
        out += digits[v >> 12 & 63];
        out += i + 1 < bytes.size() ? digits[v >> 6 & 63] : '=';
        out += '=';
    }
    return out;
}

std::string html_escape(std::string_view text) {
    std::string out;
    for (const char c : text) {
        switch (c) {
        case '&': out += "&amp;"; break;
        case '<': out += "&lt;"; break;
        case '>': out += "&gt;"; break;
        case '"': out += "&quot;"; break;
        default: out += c;
        }
    }
    return out;
}

// JSON that is safe inside <script>: "<" only occurs in strings, where \u003c means the same.
std::string script_json(const json& value) {
    const std::string text = value.dump(-1, ' ', false, json::error_handler_t::replace);
    std::string out;
    out.reserve(text.size());
    for (const char c : text) {
        if (c == '<')
            out += "\\u003c";
        else
            out += c;
    }
    return out;
}

// Fills the template's @SMD_NAME@ slots in one pass (inserted text is not scanned again).
std::string fill(std::string_view page, const std::map<std::string, std::string_view>& slots) {
    std::string out;
    std::size_t at = 0;
    for (;;) {
        const std::size_t open = page.find("@SMD_", at);
        if (open == std::string_view::npos) break;
        const std::size_t close = page.find('@', open + 1);
        if (close == std::string_view::npos) break;
        const auto slot = slots.find(std::string(page.substr(open + 1, close - open - 1)));
        if (slot == slots.end())
            throw std::logic_error("page.html has an unknown slot at byte " + std::to_string(open));
        out.append(page.substr(at, open - at));
        out.append(slot->second);
        at = close + 1;
    }
    out.append(page.substr(at));
    return out;
}

} // namespace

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
        const json document = glb_json(bytes, glb_name);
        const int played = played_animation(document, animation, glb_name);
        json data = json::object();
        const std::string title = glb == "-" ? glb_name : std::filesystem::path(glb).filename().string();
        data["title"] = title;
        data["animation"] = nullptr;
        data["animation_index"] = played;
        data["segments"] = json::array();
        if (played >= 0) {
            const json& a = document["animations"][std::size_t(played)];
            const std::string name =
                a.is_object() && a.contains("name") && a["name"].is_string() ? a["name"].get<std::string>() : "";
            data["animation"] = name;
            data["segments"] = animation_segments(a, glb_name, "animation " + quoted(name));
        }
        std::optional<smd::Take> take;
        data["take"] = nullptr;
        if (!take_path.empty()) {
            take = smd::read_any_take(take_path);
            data["take"] = take_data(*take, smd::display_name(take_path));
        }
        data["actions"] = nullptr;
        if (!actions_path.empty())
            data["actions"] = actions_data(smd::read_actions(actions_path), smd::display_name(actions_path),
                                           take ? &*take : nullptr, smd::display_name(take_path));

        namespace assets = smd::view::assets;
        const std::string generator = std::string("smd-view ") + SMD_VERSION;
        const std::string escaped_title = html_escape(title + " \u2014 smd-view");
        const std::string data_json = script_json(data);
        const std::string glb_base64 = base64(bytes);
        const std::string page = fill(assets::page_html, {{"SMD_GENERATOR", generator},
                                                          {"SMD_TITLE", escaped_title},
                                                          {"SMD_CSS", assets::viewer_css},
                                                          {"SMD_THREE_VERSION", assets::three_version},
                                                          {"SMD_THREE", assets::three_js},
                                                          {"SMD_GLTF_LOADER", assets::gltf_loader_js},
                                                          {"SMD_ORBIT_CONTROLS", assets::orbit_controls_js},
                                                          {"SMD_DATA", data_json},
                                                          {"SMD_GLB", glb_base64},
                                                          {"SMD_VIEWER", assets::viewer_js}});
        if (page.size() > kLargePage)
            std::cerr << "smd-view: warning: the page is " << (page.size() + 500000) / 1000000
                      << " MB (over 20 MB): browsers may be slow to open it\n";
        smd::write_text_atomic(output, page);
        return smd::tools::kExitOk;
    });
}
