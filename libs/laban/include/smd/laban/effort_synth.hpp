#pragma once
// Effort-labelled 6-DoF gestures for training and testing the Laban classifiers (thesis §4.4.2,
// "Data Registration"), rendered with the shared law of smd/effort_profile.hpp. Decisions:
// docs/decisions.md#the-effort-generator
//
// The 11 patterns, each a closed-form path of unit half-size, never exactly planar (no hand draws in a
// perfect plane), with the prop turning as it goes:
//   line          a stroke along +X with a slight arch and sway; the prop rolls 0.6 rad about X
//   arc           half a circle in the XY plane, bulging 0.2 in Z; yaws 0.8 rad
//   circle        a full circle in XY, saddle-bent ±0.15 in Z; rolls 0.8 rad about Z
//   figure-eight  a lemniscate in XY (lobes left and right), ±0.2 in Z; rolls back and forth ±0.5 rad
//   spiral        a conical spiral, two turns, radius 0.2 → 1, rising 0.4 in Z; yaws 1.0 rad
//   zigzag        four rounded strokes along +X, up and down 0.5; pitches ±0.3 rad with each stroke
//   wave          a sine of 1.5 periods along +X, ±0.4 in Y, ±0.15 in Z; rolls ±0.4 rad
//   square        a rounded square (tanh(2.5 cos θ), tanh(2.5 sin θ)) in XY, tilted 0.15 in Z; rolls 1.2 rad
//   triangle      a rounded triangle (r = 0.8 + 0.2 cos 3θ) in XY, ±0.15 in Z; rolls 1.0 rad
//   helix         two turns of radius 0.6 about +Y, rising from −1 to 1; yaws 1.5 rad
//   loop          loop-the-loop: three cursive loops (a prolate cycloid) along +X; pitches 0.8 rad
// Free curves: a uniform cubic B-spline (C², so its jerk is bounded) through 6 random control points
// in [−1, 1] × [−1, 1] × [−0.4, 0.4] with a random rotation path, seeded per gesture.
//
// A gesture: still padding, the motion, still padding, with the performer's tremor throughout. The
// motion's path is the shape × size × Effort amplitude, plus the Indirect detours, in the performer's
// drawing frame: a coil around the path's tangent (two circular terms of 3–5 and 5–7 turns over the
// path, weights 0.7 and 0.3, radius deviation × the shape's unit, windowed by sin(πp) so both ends
// stay put), which raises curvature and torsion together, and a matching wobble of the prop's turn
// (2 × deviation rad). The progress along the path over time follows effort_progress (Time warp and
// Strong bursts), then the blend of Euclidean and equi-affine arc length the Weight asks for
// (tables of 2048 points; a planar path falls back to Euclidean).
// Duration = the shape's neutral duration × performer tempo × the Effort's duration factor × a
// repetition jitter.
//
// Performers (seeded): size (half-extent 0.12–0.22 m), tempo (× 0.8–1.25 of the duration), tremor
// (0.03–0.08 mm and 0.3–0.8 mrad at 4–7 Hz), an orientation habit (how they hold the prop: up to 0.4 rad
// off upright, any yaw; and the plane they draw in, up to 0.3 rad off facing), where they stand, and a
// sampling-interval jitter (0–2 % of 1/rate). Repetitions vary size and duration by ±8 % and the
// drawing plane by ±0.1 rad.

#include <smd/effort.hpp>
#include <smd/laban/dataset.hpp>
#include <smd/track.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

namespace smd::laban {

// One corner of the Effort cube (§2.1.2): each factor +1 or −1 (signs: docs/decisions.md#conventions).
struct Drive {
    int space = 1;
    int time = 1;
    int weight = 1;
    friend bool operator==(const Drive&, const Drive&) = default;
};

// The 8 Drives, in the order punch, dab, press, glide, slash, flick, wring, float.
const std::array<Drive, 8>& all_drives();
// Laban's Basic Effort Action of the Drive (the Action Drive's names): punch (Direct Sudden Strong),
// dab (Direct Sudden Light), press (Direct Sustained Strong), glide (Direct Sustained Light), slash,
// flick, wring, float (the same, Indirect). Throws smd::Error for a factor other than ±1.
std::string drive_name(const Drive& drive);
Effort to_effort(const Drive& drive);

enum class GestureShape { line, arc, circle, figure_eight, spiral, zigzag, wave, square, triangle, helix, loop, free };
// The 11 patterns, in the order above (Free excluded).
const std::array<GestureShape, 11>& pattern_shapes();
// "line", "arc", "circle", "figure-eight", "spiral", "zigzag", "wave", "square", "triangle", "helix",
// "loop", "free".
std::string shape_name(GestureShape shape);

// A point of a shape's path (unit half-size, the shape's own parameter p ∈ [0, 1]) and the prop's
// turn there (rotation vector, rad, in the drawing frame). `free_seed` chooses the free curve.
struct ShapePoint {
    glm::dvec3 position{0.0};
    glm::dvec3 rotation{0.0};
};
ShapePoint shape_point(GestureShape shape, double p, std::uint64_t free_seed = 0);

struct Performer {
    std::string id;                       // "p1", …
    double size = 0.16;                   // m, half-extent of a neutral gesture
    double tempo = 1.0;                   // × the neutral durations
    double tremor = 1e-4;                 // m, amplitude per axis
    double angular_tremor = 1e-3;         // rad
    double tremor_hz = 7.0;               // centre of the tremor band (± 1 Hz)
    glm::dquat grip{1.0, 0.0, 0.0, 0.0};  // prop → performer frame at rest (orientation habit)
    glm::dquat plane{1.0, 0.0, 0.0, 0.0}; // drawing frame → world
    glm::dvec3 origin{0.0, 1.0, 0.3};     // m, where the gesture is drawn
    double rate_jitter = 0.01;            // fraction of 1/rate, uniform ±
};

// Performer `index` (0-based; id "p<index+1>") of a seeded population.
Performer make_performer(std::size_t index, std::uint64_t seed);

struct GestureParams {
    double rate_hz = 90.0;
    double padding_s = 0.4; // still before and after the motion
    std::string track_id = "prop";
};

// One rendered gesture: the track and the inclusive sample range of the motion (from the last still
// sample before it to the first still sample after it).
struct Gesture {
    std::string performer;
    GestureShape shape = GestureShape::line;
    Effort effort;
    std::size_t repetition = 1;
    Track track;
    std::size_t first = 0;
    std::size_t last = 0;
};

// Renders `shape` by `performer` with `effort` (any values in [-1, 1]); `seed` drives the repetition
// jitter, the detours, the tremor and, for Free, the curve. Deterministic in its arguments. Throws
// smd::Error for a non-positive rate or negative padding.
Gesture render_gesture(const Performer& performer, GestureShape shape, const Effort& effort, std::uint64_t seed,
                       const GestureParams& params = {});

struct EffortDatasetParams {
    std::size_t performers = 3;
    std::size_t repetitions = 5; // per performer, pattern and Drive
    std::size_t free_curves = 2; // per performer and Drive
    std::uint64_t seed = 1;
    GestureParams gesture;
};

// Every performer × Drive × (pattern × repetition, then free curve), performers then Drives in
// all_drives() order. Gesture k of a free curve is a different curve for every performer, Drive and k.
// Each gesture's seed derives from (seed, performer, Drive, shape, k) alone, so a dataset is a
// superset of a smaller one with the same seed.
std::vector<Gesture> synthesize_effort_dataset(const EffortDatasetParams& params);
// The same gestures one at a time (index 0-based, of `total`), for writers that do not hold them all.
void for_each_effort_gesture(const EffortDatasetParams& params,
                             const std::function<void(Gesture&& gesture, std::size_t index, std::size_t total)>& visit);

// "<shape>-<drive>-<k>" (e.g. "circle-press-2"): a gesture's file stem in a dataset folder.
std::string gesture_stem(const Gesture& gesture);

// Writes the dataset into `dir` (created when missing): one take per gesture,
// dir/<performer>/<stem>.smd.json (smd-take/1, one track), then the manifest dir/dataset.json
// (smd-laban-dataset/1, the takes relative to dir, the motion's range, the Drive's labels with flow 0,
// performer and shape). Every file is written atomically; `progress` (may be empty) is called after
// each take with (written, total). Returns the manifest. Throws smd::Error naming the file that could
// not be written.
LabanDataset write_effort_dataset(const std::string& dir, const EffortDatasetParams& params,
                                  const std::function<void(std::size_t, std::size_t)>& progress = {});

} // namespace smd::laban
