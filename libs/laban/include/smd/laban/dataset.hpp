#pragma once
// Effort-labelled example sets for training and evaluating the Laban classifiers (thesis §4.4): a
// manifest listing takes with their labels.
//
// Format smd-laban-dataset/1 (JSON, docs/formats.md#laban-dataset--smd-laban-dataset1):
//   { "format": "smd-laban-dataset/1",
//     "examples": [ { "take": "p1/circle-press-2.smd.json",
//                     "track": "prop",
//                     "first": 40, "last": 211,
//                     "space": 1, "time": -1, "weight": 1, "flow": 0,
//                     "performer": "p1", "shape": "circle" } ] }
//   take       required: a smd-take/1 (or smd-stream/1) file, relative to the manifest's folder (or
//              absolute)
//   track      optional: the track's id; absent = the take's only track
//   first/last optional, both or neither: an inclusive sample range of the track (absent = all of it)
//   space, time, weight, flow
//              optional integers in {-1, 0, 1}, 0 or absent = not labelled (signs:
//              docs/decisions.md#conventions)
//   performer, shape
//              optional strings: provenance (who drew it, which pattern), for splits by performer
// Unknown members are ignored. Readers throw smd::Error naming the manifest and the entry
// ("example 3 ('p1/circle-press-2.smd.json')").

#include <smd/effort.hpp>
#include <smd/track.hpp>

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace smd::laban {

struct LabelledExample {
    std::string take;                       // as written in the manifest
    std::string path;                       // resolved: the manifest's folder / take (set by the readers)
    std::string track;                      // "" = the take's only track
    std::optional<std::size_t> first, last; // both or neither
    int space = 0, time = 0, weight = 0, flow = 0;
    std::string performer, shape;

    // The labels as an Effort (0 → absent).
    Effort effort() const;
};

struct LabanDataset {
    std::vector<LabelledExample> examples;
};

// Parses a manifest; relative take paths are resolved against `base_dir` ("" = as written). Throws
// smd::Error{source, entry} for bad JSON, a wrong format, a missing or non-string take, a label not
// in {-1, 0, 1}, only one of first/last, or first > last.
LabanDataset parse_laban_dataset(std::string_view text, const std::string& source, const std::string& base_dir);
// Reads `path` and resolves takes against its folder.
LabanDataset read_laban_dataset(const std::string& path);
// Writes the examples as given (take as written; path is not stored). Deterministic bytes.
std::string format_laban_dataset(const LabanDataset& dataset);
void write_laban_dataset(const LabanDataset& dataset, const std::string& path);

// One example's samples: its track, and the range (the whole track when the manifest gives none).
struct ExampleTrack {
    Track track;
    std::size_t first = 0;
    std::size_t last = 0;
};

// Reads example `index`'s take and selects its track and range. Throws smd::Error naming `source`
// (the manifest) and the entry when the take cannot be read, has no such track (or several and none
// named), or the range is outside the track.
ExampleTrack load_example(const LabanDataset& dataset, std::size_t index, const std::string& source);
std::vector<ExampleTrack> load_examples(const LabanDataset& dataset, const std::string& source);

} // namespace smd::laban
