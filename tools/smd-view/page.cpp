// smd-view's page: the data it shows (the glb's played animation and its segments, the take, the
// action list) and the HTML that plays them, filled from the embedded template.
#include "page.hpp"

#include "assets.hpp"

#include <smd/animation/gltf.hpp>
#include <smd/animation/segment_extras.hpp>
#include <smd/validate.hpp>

#include <smd/internal/json.hpp>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <stdexcept>

namespace smd::view {

namespace {

constexpr std::size_t kLargePage = 20'000'000; // bytes: past it, warn

[[noreturn]] void fail(const std::string& file, const std::string& where, const std::string& message) {
    throw smd::Error(smd::Location{file, {}, {}, where}, message);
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

// extras.segments of an animation, as the page draws them: [{"action", "t0", "t1", "effort"?}],
// checked by the contract's one decoder.
json animation_segments(const json& animation, const std::string& file, const std::string& where) {
    json out = json::array();
    if (!animation.is_object() || !animation.contains("extras") || !animation["extras"].is_object()) return out;
    for (const smd::animation::SegmentRecord& s :
         smd::animation::read_segments_extras(animation["extras"].dump(), file, where)) {
        json segment = {{"action", s.action}, {"t0", s.t0}, {"t1", s.t1}};
        if (s.effort) segment["effort"] = json(smd::json::effort_json(*s.effort));
        if (!s.character.empty()) segment["character"] = s.character;
        out.push_back(std::move(segment));
    }
    return out;
}

// extras.interactions of an animation (a scene's), as the page draws them:
// [{"interaction", "tracks", "t0", "t1", "method", "contacts": [{"t", "a", "b"}]}].
json animation_interactions(const json& animation, const std::string& file, const std::string& where) {
    json out = json::array();
    if (!animation.is_object() || !animation.contains("extras") || !animation["extras"].is_object()) return out;
    for (const smd::animation::InteractionRecord& i :
         smd::animation::read_interaction_extras(animation["extras"].dump(), file, where)) {
        json contacts = json::array();
        for (const smd::animation::ContactRecord& c : i.contacts)
            contacts.push_back({{"t", c.t}, {"a", c.a}, {"b", c.b}});
        out.push_back({{"interaction", i.interaction},
                       {"tracks", i.characters},
                       {"t0", i.t0},
                       {"t1", i.t1},
                       {"method", i.method},
                       {"contacts", std::move(contacts)}});
    }
    return out;
}

double rounded(double value, double unit) { return std::round(value / unit) * unit; }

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

json animation_data(const json& document, const std::string& wanted, const std::string& file,
                    const std::string& title) {
    json data = json::object();
    data["title"] = title;
    data["animation"] = nullptr;
    data["segments"] = json::array();
    const int played = played_animation(document, wanted, file);
    data["animation_index"] = played;
    if (played >= 0) {
        const json& a = document["animations"][std::size_t(played)];
        const std::string name =
            a.is_object() && a.contains("name") && a["name"].is_string() ? a["name"].get<std::string>() : "";
        data["animation"] = name;
        data["segments"] = animation_segments(a, file, "animation " + quoted(name));
        data["interactions"] = animation_interactions(a, file, "animation " + quoted(name));
    }
    return data;
}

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
    if (take) smd::validate_actions(list, *take, file, take_file);
    json tracks = json::array();
    for (const smd::TrackActions& track : list.tracks) {
        json segments = json::array();
        for (const smd::ActionSegment& a : track.actions)
            segments.push_back({{"action", a.action},
                                {"first", a.first},
                                {"last", a.last},
                                {"t0", a.t0},
                                {"t1", a.t1},
                                {"match", smd::to_string(a.match)}});
        tracks.push_back({{"id", track.id}, {"segments", std::move(segments)}});
    }
    return {{"file", file}, {"tracks", std::move(tracks)}};
}

std::string page_html(const json& data, const std::string& title, std::string_view glb_bytes) {
    const std::string generator = std::string("smd-view ") + SMD_VERSION;
    const std::string escaped_title = html_escape(title + " \u2014 smd-view");
    const std::string data_json = script_json(data);
    const std::string glb_base64 = base64(glb_bytes);
    std::string page = fill(assets::page_html, {{"SMD_GENERATOR", generator},
                                                {"SMD_TITLE", escaped_title},
                                                {"SMD_CSS", assets::viewer_css},
                                                {"SMD_THREE_VERSION", assets::three_version},
                                                {"SMD_THREE", assets::three_js},
                                                {"SMD_GLTF_LOADER", assets::gltf_loader_js},
                                                {"SMD_ORBIT_CONTROLS", assets::orbit_controls_js},
                                                {"SMD_DATA", data_json},
                                                {"SMD_GLB", glb_base64},
                                                {"SMD_VIEWER", assets::viewer_js}});
    return page;
}

bool large_page(const std::string& page) { return page.size() > kLargePage; }

} // namespace smd::view
