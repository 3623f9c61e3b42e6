// smd-transfer's cast (cast.hpp): the character of each track, one clip set per character file.
#include "cast.hpp"

#include "tool_support.hpp"

#include <smd/io.hpp>
#include <smd/suggest.hpp>

#include <algorithm>
#include <cctype>
#include <filesystem>

namespace smd::tools {

namespace {

namespace a = smd::animation;
namespace fs = std::filesystem;

std::string canonical_or_same(const fs::path& p) {
    std::error_code ec;
    const fs::path c = fs::weakly_canonical(p, ec);
    return ec ? p.lexically_normal().string() : c.string();
}

std::string quoted(const std::string& s) { return "'" + s + "'"; }

// A `character` member that reads as a path rather than a name: a folder in it, or a character
// file's extension.
bool looks_like_path(const std::string& value) {
    if (value.find('/') != std::string::npos || value.find('\\') != std::string::npos) return true;
    std::string extension = fs::path(value).extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return extension == ".glb" || extension == ".gltf" || extension == ".bvh";
}

// The bundled characters' names (data/characters/*.glb), for messages; "" when the folder is not found.
std::string bundled_names() {
    std::vector<std::string> names;
    try {
        std::error_code ec;
        for (const fs::directory_entry& entry : fs::directory_iterator(bundled_data("characters"), ec))
            if (entry.path().extension() == ".glb") names.push_back(entry.path().stem().string());
    } catch (const smd::Error&) {
        return {};
    }
    std::sort(names.begin(), names.end());
    std::string out;
    for (const std::string& n : names)
        out += (out.empty() ? "" : ", ") + n;
    return out;
}

} // namespace

CharacterChoices parse_character_choices(const std::vector<std::string>& values) {
    CharacterChoices choices;
    for (const std::string& value : values) {
        const std::size_t eq = value.find('=');
        const std::size_t slash = value.find_first_of("/\\");
        if (eq == std::string::npos || (slash != std::string::npos && slash < eq)) {
            if (value.empty()) throw CLI::ValidationError("--character", "a character file must not be empty");
            if (!choices.every.empty())
                throw CLI::ValidationError("--character", "FILE (every track) is given twice (" + choices.every + ", " +
                                                              value + "); one track's is TRACK=FILE");
            choices.every = value;
            continue;
        }
        const std::string track = value.substr(0, eq), file = value.substr(eq + 1);
        if (track.empty() || file.empty())
            throw CLI::ValidationError("--character", quoted(value) + ": expected TRACK=FILE");
        if (!choices.by_track.emplace(track, file).second)
            throw CLI::ValidationError("--character", "track " + quoted(track) + " is given a character twice");
    }
    return choices;
}

Cast::Cast(const CastRequest& request) {
    const Take& take = *request.take;
    const std::string take_name = display_name(request.take_path);
    for (const auto& [track, file] : request.choices.by_track)
        if (!take.find(track)) {
            std::vector<std::string> known;
            known.reserve(take.tracks.size());
            for (const Track& t : take.tracks)
                known.push_back(t.id);
            const std::string hint = did_you_mean(track, known);
            throw Error(Location{take_name, {}, {}, {}}, "--character " + track + "=" + file +
                                                             ": the take has no track " + quoted(track) +
                                                             (hint.empty() ? "" : " (" + hint + ")") +
                                                             " (its tracks: " + quoted_list(known) + ")");
        }

    // The library's character, or --character FILE: what every other track plays.
    a::ActionClipOptions options = request.options;
    options.character_file = request.choices.every;
    a::ActionClipSet fallback = within_file(
        request.library_path, [&] { return a::load_action_clips(*request.library, request.library_path, options); });
    const std::string fallback_name = fallback.character.file;
    m_warnings = fallback.warnings;
    m_notes = fallback.notes;
    m_cast.fallback = &m_sets.emplace(canonical_or_same(fallback_name), std::move(fallback)).first->second;

    const fs::path take_dir = request.take_path == "-" ? fs::path() : fs::path(request.take_path).parent_path();
    for (const Track& track : take.tracks) {
        std::string file, chosen_by;
        if (const auto it = request.choices.by_track.find(track.id); it != request.choices.by_track.end()) {
            file = it->second;
            chosen_by = "--character " + track.id + "=" + file;
        } else if (!request.choices.every.empty() || track.character.empty()) {
            continue;
        } else {
            const fs::path beside =
                fs::path(track.character).is_absolute() ? fs::path(track.character) : take_dir / track.character;
            chosen_by = "its \"character\" " + quoted(track.character) + " in " + take_name;
            if (looks_like_path(track.character)) {
                file = beside.string();
            } else {
                try {
                    file = bundled_data("characters/" + track.character + ".glb");
                } catch (const smd::Error&) {
                    std::error_code ec;
                    if (fs::is_regular_file(beside, ec)) file = beside.string();
                }
                if (file.empty()) {
                    const std::string names = bundled_names();
                    m_warnings.push_back(take_name + ": track " + quoted(track.id) + " names character " +
                                         quoted(track.character) + ", which is neither a bundled character" +
                                         (names.empty() ? "" : " (" + names + ")") +
                                         " nor a file beside the take; it plays " + fallback_name);
                    continue;
                }
            }
        }
        m_cast.by_track[track.id] = &load(file, track.id, chosen_by, request);
    }
}

const a::ActionClipSet& Cast::load(const std::string& file, const std::string& track, const std::string& chosen_by,
                                   const CastRequest& request) {
    const std::string key = canonical_or_same(file);
    if (const auto it = m_sets.find(key); it != m_sets.end()) return it->second;
    a::ActionClipOptions options = request.options;
    options.character_file = file;
    try {
        std::error_code ec;
        if (!fs::exists(file, ec)) throw Error(Location{file, {}, {}, {}}, "no such character file");
        a::ActionClipSet set = within_file(request.library_path, [&] {
            return a::load_action_clips(*request.library, request.library_path, options);
        });
        m_warnings.insert(m_warnings.end(), set.warnings.begin(), set.warnings.end());
        m_notes.insert(m_notes.end(), set.notes.begin(), set.notes.end());
        return m_sets.emplace(key, std::move(set)).first->second;
    } catch (const Error& e) {
        throw Error(e.location(),
                    e.message() + " (the character of track " + quoted(track) + ", chosen by " + chosen_by + ")");
    }
}

std::vector<std::pair<std::string, double>> Cast::radii(const Take& take) const {
    std::vector<std::pair<std::string, double>> out;
    for (const Track& track : take.tracks) {
        const auto it = m_cast.by_track.find(track.id);
        const animation::ActionClipSet* set = it != m_cast.by_track.end() ? it->second : m_cast.fallback;
        if (set) out.emplace_back(track.id, animation::rest_bounding_radius(*set));
    }
    return out;
}

} // namespace smd::tools
