#pragma once
// smd-transfer's cast: which character plays each track of the take, and the clips of each distinct
// character file (one ActionClipSet each), as the SceneCast transfer_scene takes. A track plays, in
// order of precedence: the file of `--character TRACK=FILE`; the file of `--character FILE` (every
// track); the character its `character` member names (a bundled character, data/characters/<name>.glb,
// or a character file relative to the take's folder); the library's character (the file its clips
// name). docs/tools.md#smd-transfer

#include <smd/animation/scene_transfer.hpp>
#include <smd/library.hpp>
#include <smd/take.hpp>

#include <map>
#include <string>
#include <vector>

namespace smd::tools {

// The --character values: FILE (every track; at most one) and TRACK=FILE (one track each).
struct CharacterChoices {
    std::string every;
    std::map<std::string, std::string> by_track;
};

// Splits the values of the repeatable --character option. A value is TRACK=FILE when it has a '='
// with no '/' before it (so ./a=b.glb is a file); throws CLI::ValidationError for a second plain
// FILE, an empty TRACK or FILE, or a TRACK given twice.
CharacterChoices parse_character_choices(const std::vector<std::string>& values);

struct CastRequest {
    const Take* take = nullptr;
    std::string take_path; // as the user gave it ("-": stdin; track files are then relative to the working folder)
    const Library* library = nullptr;
    std::string library_path;
    CharacterChoices choices;
    animation::ActionClipOptions options; // for every character; its character_file is set per file
};

// Loads the library's character (or --character FILE) and every other character a track names.
// Throws smd::Error naming the track for a TRACK the take does not have, and naming the file (and
// the track) for a character file that is missing or cannot be read.
class Cast {
public:
    explicit Cast(const CastRequest& request);
    Cast(const Cast&) = delete;
    Cast& operator=(const Cast&) = delete;

    // Points into this object: valid while it lives.
    const animation::SceneCast& scene_cast() const { return m_cast; }
    // The clip warnings of every character loaded, and those about tracks' `character` members that
    // name nothing (they play the library's character).
    const std::vector<std::string>& warnings() const { return m_warnings; }
    // What each character plays without a name for it (ActionClipSet::notes).
    const std::vector<std::string>& notes() const { return m_notes; }
    std::size_t character_count() const { return m_sets.size(); }
    // Each track's character's bounding-sphere radius in the scene (rest_bounding_radius), by
    // track id: what the Contexter reads Hall's zones with.
    std::vector<std::pair<std::string, double>> radii(const Take& take) const;

private:
    const animation::ActionClipSet& load(const std::string& file, const std::string& track,
                                         const std::string& chosen_by, const CastRequest& request);

    std::map<std::string, animation::ActionClipSet> m_sets; // by canonical character file
    animation::SceneCast m_cast;
    std::vector<std::string> m_warnings;
    std::vector<std::string> m_notes;
};

} // namespace smd::tools
