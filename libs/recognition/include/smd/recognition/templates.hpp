#pragma once
// The template check: a learned action's example paths, compared with the segments a token parse
// read approximately, in pieces or as unknown. Decisions: docs/decisions.md#the-template-check
//
// A template path (template_path) of samples [first, last] of a track:
//  - frame: the samples' mean orientation q̄ (sign-aligned, normalized), so that the path turns with
//    the prop — the same moving frame the tokens are read in — and a rigid motion of the whole take
//    changes nothing;
//  - positions p'_i = q̄⁻¹ (p_i − c) / S, c their mean, S their RMS distance to c (size: the same
//    path at any scale); rotations r_i = rotvec(q̄⁻¹ q_i) · rotation_weight (radians are already
//    scale free);
//  - resampled to `points` points equally spaced along the path's length in those units (speed and
//    sampling rate drop out), then re-centred and re-scaled to an RMS of 1 over the points.
// A point is [x, y, z, rx, ry, rz]. A path with no extent (S and the rotations ~0) has no template.
//
// Distance (template_distance): DTW of the two point sequences, Euclidean cost per point pair,
// within a Sakoe–Chiba band of `band` × the longer length, divided by the longer length: the mean
// distance of matched points, in units of the gestures' size (0 = identical shape; two examples of one
// letter by different people measure 0.2–0.45, different letters 0.25–0.6). Then rotation
// normalization, bounded: the rotation that best maps the DTW-matched points of one path onto the
// other (Horn's quaternion method) is applied, limited to `max_rotation` (45°), and the DTW repeated
// — up to 4 rounds while the distance falls, since the first matching already bends to absorb part
// of a turn; the smallest distance counts. Bounded (docs/decisions.md#the-template-check).
//
// The check (apply_templates), per run of consecutive non-Idle segments between Idle segments
// (a span), when the library has templates:
//  - B = the templated action nearest to the span (least distance over its templates);
//  - a span holding an exact match of an action without templates is kept whole (exact stays
//    exact); a span that is one exact match of a templated action A is re-read as B only when
//    d_B ≤ accept and d_B < exact_margin · d_A;
//  - a span read, approximately or in pieces, by templated actions (or unknown) is re-read as one
//    segment of B when d_B ≤ accept;
//  - a span read by an action without templates (approximately), or only as unknown, is re-read
//    only when d_B ≤ strict: a template takes a segment from a hand-written pattern, or from
//    "unknown", only when it is clearly that gesture;
//  - a span that stays as it was has each of its non-exact segments checked alone by the same rules;
//  - first of all, motion interrupted only by Idle segments shorter than bridge_seconds (0.5 s: a
//    hesitation, a slow start where the finger barely moves) is tried as one span, Idle included,
//    by the same rules (its Idle segments count as neither templated nor hand-written); if it is
//    not re-read, its spans are checked one by one as above.
// A re-read segment has match = approximate and distance = d_B (its template distance, not an edit
// count), and covers the tokens of the segments it replaces.

#include <smd/action_list.hpp>
#include <smd/library.hpp>
#include <smd/track.hpp>

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace smd::recognition {

using TemplatePoint = std::array<double, 6>;
using TemplatePath = std::vector<TemplatePoint>;

inline constexpr std::size_t kDefaultTemplatePoints = 32;

struct TemplateParams {
    bool enabled = true;
    std::size_t points = kDefaultTemplatePoints; // 3 ≤ points ≤ kMaxTemplatePoints
    double rotation_weight = 1.0;  // per radian, against the path's unit size
    double band = 0.2;             // Sakoe–Chiba half-width, fraction of the longer path (0 < band ≤ 1)
    double max_rotation = 0.7854;  // radians (45°) a path may turn to meet a template; 0 = none
    double accept = 0.6;           // re-read a span read by templated actions (or in pieces)
    double strict = 0.35;          // re-read a span read by a hand-written action, or unknown
    double exact_margin = 0.75;    // re-read an exact match of a templated action
    double bridge_seconds = 0.5;   // Idle segments shorter than this may lie inside one gesture

    // Throws smd::Error naming the first bad field.
    void validate() const;
};

// The template path of samples [first, last] of `track` (rules above), or nothing when they have no
// extent. Throws smd::Error for first > last, last outside the track, or bad params.
std::optional<TemplatePath> template_path(const Track& track, std::size_t first, std::size_t last,
                                          const TemplateParams& params = {});

// DTW distance of two paths (rules above), after turning `a` by at most `max_rotation` radians to
// meet `b`. Throws smd::Error for an empty path.
double template_distance(const TemplatePath& a, const TemplatePath& b, double band = 0.2,
                         double max_rotation = 0.7854);

// Least distance of `path` to an action's templates (+∞ when it has none).
double nearest_template(const TemplatePath& path, const ActionSpec& action, const TemplateParams& params = {});

// The check above, over the segments of one track (in order, as the Matcher gives them); segments
// of `idle_action` separate the spans. Throws smd::Error for invalid params.
void apply_templates(const Track& track, const Library& library, std::vector<ActionSegment>& segments,
                     const TemplateParams& params = {}, const std::string& idle_action = "Idle");

} // namespace smd::recognition
