#pragma once
// Trajectory transfer (thesis §5.2): a track's doodle turned, action segment by action segment, into
// the path the character's root follows on the ground. Each segment's points are projected onto the
// ground along gravity; jumps are beautified by a Hermite arc between their projected ends and
// retimed so that the character travels only during the execution stage; in-place actions are merged
// into their first point and the doodle that follows is shifted back by what they removed (the
// running offset s_off); travelling actions follow the projected curve. Facing comes from the path's
// tangent or from the prop's heading.
//
// Decisions where §5.2 is garbled or silent: docs/decisions.md#52-trajectory-transfer

#include <smd/animation/ground.hpp>
#include <smd/track.hpp>

#include <cstddef>
#include <limits>
#include <span>
#include <vector>

namespace smd::animation {

enum class Facing { path, prop };
enum class JumpApex { alpha, doodle };

// One action segment of a track, as the trajectory transfer sees it.
struct PathSegment {
    std::size_t first = 0, last = 0; // sample indices, inclusive
    bool in_place = false;
    bool jumping = false;
    // Jumps: the take times between which the root travels (the execution stage as the sequence
    // plays it); NaN means the whole segment.
    double travel_t0 = std::numeric_limits<double>::quiet_NaN();
    double travel_t1 = std::numeric_limits<double>::quiet_NaN();
    // In-place actions: false keeps the doodle's displacement (no offset), for the "enforce doodle
    // positioning" variant, where a `straight` segment after it walks to where the doodle went.
    bool keep_offset = true;
    // The path is the straight line, eased, from the previous sample's point to this segment's
    // projected last point (the travel added by the "enforce doodle positioning" variant).
    bool straight = false;
    // The clip's travel direction in the character frame (+Z forward, +X left); path facing turns
    // the character so that this direction follows the path's tangent. Zero: face along the path.
    glm::dvec3 travel{0.0, 0.0, 1.0};
};

struct TrajectoryParams {
    JumpApex apex = JumpApex::alpha;
    double alpha = 2.5; // §5.2's tangent factor
    Facing facing = Facing::path;
    // Half-width (s) of the window the path tangent is measured over (the doodle trembles).
    double tangent_window = 0.15;
    // Half-width (s) of the moving average a travelling segment's path gets (0: none). The gesture
    // that names a walk zigzags (Walk is (T_Z T_X_Z T_N_X_Z)+); followed literally, the character
    // would weave. Ends of the segment stay put, so the path stays continuous.
    double path_smoothing = 0.25;
    // Horizontal motion below this (m) gives no direction: the facing is held.
    double min_direction = 0.02;
    // The next travelling (not in-place, not jumping) segment takes the running offset back over its
    // course, so that characters end their walks where the doodle does and several characters keep
    // the places their props had relative to each other (thesis §6.1). Off: §5.2 as printed, the
    // offset carried to the end of the take.
    bool absorb_offset = true;
};

struct TransferredTrajectory {
    // Per sample: where the character stands — on the ground, or on a jump's chord during its flight.
    std::vector<glm::dvec3> points;
    // Per sample: the Hermite arc's height above the chord (non-zero only during jumps' flights).
    std::vector<double> lift;
    // Per sample: heading about +Y (rad, unwrapped): the character's +Z turned by yaw.
    std::vector<double> yaw;
    // Per segment: the jump apex wanted above the chord (α‖e − s‖/4, or the doodle's own apex height
    // above its start with JumpApex::doodle); 0 for segments that are not jumps.
    std::vector<double> apex;
    std::size_t missed = 0;    // samples whose vertical line met no ground triangle
    std::size_t projected = 0; // samples that were projected
};

// Segments must be in order, within the track, and not overlap; samples outside every segment are
// projected as they are (no offset change). Throws smd::Error for segments out of range or order.
TransferredTrajectory transfer_trajectory(const Track& track, std::span<const PathSegment> segments,
                                          const Ground& ground, const TrajectoryParams& params = {});

// The yaw (about +Y) that turns +Z into the horizontal direction d (atan2(d.x, d.z)).
double heading_of(const glm::dvec3& d);

} // namespace smd::animation
