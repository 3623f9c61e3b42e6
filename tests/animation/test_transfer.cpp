// Transfer (thesis §5.2, §5.3, §5.3.1): the six transition policies, distance maps and their local
// minima, trajectory transfer (projection, in-place merging with the running offset, jump arcs and
// their retiming, facing) with its invariances, and the sequence transfer on the project's
// mannequin: coverage of the take, cycles along the path, root following the path, no pops across
// transitions, and edits of the action list changing the output.
#include <smd/animation/action_clips.hpp>
#include <smd/animation/character_file.hpp>
#include <smd/animation/pose.hpp>
#include <smd/animation/laban_modifiers.hpp>
#include <smd/animation/sequence_transfer.hpp>
#include <smd/animation/trajectory_transfer.hpp>
#include <smd/animation/transitions.hpp>
#include <smd/error.hpp>
#include <smd/io.hpp>

#include "transfer_fixture.hpp"
#include "test_support.hpp"

#include <catch2/catch.hpp>
#include <glm/gtc/quaternion.hpp>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>

using namespace smd::animation;

namespace {

constexpr double kPi = std::numbers::pi;

// A track at `rate` Hz through the given positions (times from 0), identity orientations.
smd::Track track_of(const std::vector<glm::dvec3>& points, double rate = 90.0) {
    smd::Track t;
    t.id = "hand";
    for (std::size_t i = 0; i < points.size(); ++i)
        t.samples.push_back({double(i) / rate, points[i], glm::dquat(1, 0, 0, 0)});
    return t;
}

// n samples along a straight line from a to b.
std::vector<glm::dvec3> line(glm::dvec3 a, glm::dvec3 b, std::size_t n) {
    std::vector<glm::dvec3> p;
    for (std::size_t i = 0; i < n; ++i)
        p.push_back(a + (b - a) * (double(i) / double(n - 1)));
    return p;
}

std::vector<glm::dvec3> concat(std::vector<glm::dvec3> a, const std::vector<glm::dvec3>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
}

using smd::test::mannequin_clips;

using smd::test::segment;

// World joint positions of every frame of a sequence clip.
std::vector<std::vector<glm::dmat4>> world_frames(const Clip& clip, const SequenceCharacter& rig) {
    std::vector<std::vector<glm::dmat4>> out;
    for (std::size_t f = 0; f < clip.frame_count(); ++f) {
        std::vector<glm::dmat4> w(rig.skeleton.size());
        forward_kinematics(rig.skeleton, clip.frame(f), w, to_matrix(rig.placement));
        out.push_back(std::move(w));
    }
    return out;
}

} // namespace

TEST_CASE("transition policies follow §5.3.1's six rules", "[transfer]") {
    // Target with a preparation ending at 0.4: t_t = 0.2. Source with a transition stage
    // (follow-through ends 1.6, transition 2.0): t_s = 1.8.
    Stages s{{0.2, 0.5, 1.0, 1.6, 2.0}}, t{{0.4, 0.6, 1.0, 1.2, 1.5}};
    TransitionTimes p = transition_policy(s, t);
    CHECK(p.source == Approx(1.8));
    CHECK(p.target == Approx(0.2));
    // Target without preparation, anticipation ending at 0.6: t_t = 0.3. Source without transition:
    // t_s = f_s.
    s.ends = {0.2, 0.5, 1.0, 1.6, 1.6};
    t.ends = {0.0, 0.6, 1.0, 1.2, 1.5};
    p = transition_policy(s, t);
    CHECK(p.source == Approx(1.6));
    CHECK(p.target == Approx(0.3));
    // No anticipation: T's start; no follow-through: S's end.
    s.ends = {0.2, 0.5, 1.7, 1.7, 1.7};
    t.ends = {0.0, 0.0, 1.0, 1.2, 1.5};
    p = transition_policy(s, t);
    CHECK(p.source == Approx(1.7));
    CHECK(p.target == Approx(0.0));
}

TEST_CASE("local minima of a distance map", "[transfer]") {
    DistanceMap m;
    m.rows = 5;
    m.cols = 5;
    m.values.assign(25, 5.0);
    m.values[1 * 5 + 1] = 1.0; // an isolated minimum
    m.values[3 * 5 + 3] = 2.0; // another
    const auto minima = local_minima(m, 0, 4, 0, 4);
    REQUIRE(minima.size() == 2);
    CHECK(minima[0] == std::pair<std::size_t, std::size_t>{1, 1});
    CHECK(minima[1] == std::pair<std::size_t, std::size_t>{3, 3});
    // The window limits the search (neighbours outside it still count).
    CHECK(local_minima(m, 2, 4, 0, 4).size() == 1);
    // A flat map has none.
    m.values.assign(25, 1.0);
    CHECK(local_minima(m, 0, 4, 0, 4).empty());
}

TEST_CASE("a clip's distance map to itself is zero on the diagonal and symmetric", "[transfer]") {
    const ActionClipSet& set = mannequin_clips();
    const ActionClip& punch = set.clips.at("Punch");
    const FrameFeatures f = frame_features(punch.clip, set.rig.skeleton, set.rig.partition.pelvis);
    CHECK(f.dimension == 12 * set.rig.skeleton.size());
    const DistanceMap m = distance_map(f, f);
    for (std::size_t i = 0; i < m.rows; ++i) {
        CHECK(m.at(i, i) == 0.0);
        for (std::size_t j = 0; j < i; ++j)
            CHECK(m.at(i, j) == Approx(m.at(j, i)));
    }
    // Transitions never cut an execution: source frame at or after its execution's end, target
    // frame at or before its execution's start.
    for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
             {"Punch", "Kick"}, {"Walk", "Jump"}, {"Jump", "Idle"}, {"Idle", "Stomp"}, {"Side Walk Left", "Walk"}}) {
        const ActionClip& s = set.clips.at(from);
        const ActionClip& t = set.clips.at(to);
        const Transition tr = find_transition(s.clip, s.stages, t.clip, t.stages, set.rig.skeleton,
                                              set.rig.partition.pelvis);
        INFO(from << " -> " << to << ": frames " << tr.source_frame << ", " << tr.target_frame);
        CHECK(double(tr.source_frame) / s.clip.rate_hz >= s.stages.end(ActionStage::execution) - 1.0 / s.clip.rate_hz);
        CHECK(double(tr.target_frame) / t.clip.rate_hz <= t.stages.start(ActionStage::execution) + 1.0 / t.clip.rate_hz);
    }
}

TEST_CASE("trajectory transfer projects onto the ground and merges in-place actions", "[transfer]") {
    // Walk 1 m along +Z at 1.2 m height, then an in-place gesture that wanders 0.3 m along +X and
    // back up, then walk again along +Z.
    const auto walk1 = line({0, 1.2, 0}, {0, 1.2, 1}, 91);
    const auto gesture = line({0, 1.2, 1}, {0.3, 1.5, 1}, 46);
    const auto walk2 = line({0.3, 1.5, 1}, {0.3, 1.5, 2}, 91);
    const smd::Track track = track_of(concat(concat(walk1, gesture), walk2));
    std::vector<PathSegment> segs(3);
    segs[0] = {0, 90};
    segs[1] = {91, 136, true};
    segs[2] = {137, 227};
    const TransferredTrajectory t = transfer_trajectory(track, segs, Ground::plane());
    REQUIRE(t.points.size() == track.size());
    for (const glm::dvec3& p : t.points)
        CHECK(p.y == Approx(0.0).margin(1e-12));
    // In place: every point is the first one.
    for (std::size_t i = 91; i <= 136; ++i)
        CHECK(glm::length(t.points[i] - t.points[91]) < 1e-12);
    // The walk after it continues from where the character stood (offset removed the 0.3 m in x)
    // and takes the offset back over its course: it ends where the doodle does (one space).
    CHECK(t.points[137].x == Approx(0.0).margin(1e-9));
    CHECK(t.points[182].x == Approx(0.15).margin(1e-9));
    CHECK(t.points[227].x == Approx(0.3).margin(1e-9));
    CHECK(t.points[227].z == Approx(2.0).margin(1e-9));
    // §5.2 as printed: the offset stays to the end.
    TrajectoryParams printed;
    printed.absorb_offset = false;
    const TransferredTrajectory carried = transfer_trajectory(track, segs, Ground::plane(), printed);
    CHECK(carried.points[137].x == Approx(0.0).margin(1e-9));
    CHECK(carried.points[227].x == Approx(0.0).margin(1e-9));
    CHECK(carried.points[227].z == Approx(2.0).margin(1e-9));
    CHECK(glm::length(t.points[137] - t.points[136]) < 0.02);
    // Facing along +Z on the walks (yaw 0), held through the gesture.
    CHECK(t.yaw[45] == Approx(0.0).margin(1e-9));
    CHECK(t.yaw[120] == Approx(0.0).margin(1e-9));
    CHECK(t.missed == 0);
}

TEST_CASE("trajectory transfer is invariant to horizontal translation and turns with a rotation about +Y",
          "[transfer]") {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<glm::dvec3> points;
    glm::dvec3 p(0.0, 1.0, 0.0);
    for (int i = 0; i < 300; ++i) {
        p += glm::dvec3(0.01 + 0.005 * u(rng), 0.01 * u(rng), 0.02 + 0.005 * u(rng));
        points.push_back(p);
    }
    const smd::Track track = track_of(points);
    std::vector<PathSegment> segs(3);
    segs[0] = {0, 99};
    segs[1] = {100, 179, true};
    segs[2] = {180, 299, false, true};
    const TransferredTrajectory base = transfer_trajectory(track, segs, Ground::plane());
    for (int trial = 0; trial < 5; ++trial) {
        const glm::dvec3 shift(3.0 * u(rng), 0.0, 3.0 * u(rng));
        const double angle = kPi * u(rng);
        const glm::dquat r = glm::angleAxis(angle, glm::dvec3(0, 1, 0));
        std::vector<glm::dvec3> moved;
        for (const glm::dvec3& q : points)
            moved.push_back(r * q + shift);
        const TransferredTrajectory t = transfer_trajectory(track_of(moved), segs, Ground::plane());
        for (std::size_t i = 0; i < points.size(); ++i) {
            CHECK(glm::length(t.points[i] - (r * base.points[i] + shift)) < 1e-9);
            CHECK(t.lift[i] == Approx(base.lift[i]).margin(1e-9));
            double d = t.yaw[i] - base.yaw[i] - angle;
            d -= 2 * kPi * std::round(d / (2 * kPi));
            CHECK(std::abs(d) < 1e-9);
        }
    }
}

TEST_CASE("jumps follow the Hermite arc and travel only during their execution", "[transfer]") {
    // A jump doodle from (0, 1, 0) to (0, 1, 1.2), arching 0.5 m over it.
    std::vector<glm::dvec3> pts;
    for (int i = 0; i <= 90; ++i) {
        const double w = i / 90.0;
        pts.push_back({0.0, 1.0 + 2.0 * w * (1 - w), 1.2 * w});
    }
    const smd::Track track = track_of(pts);
    PathSegment jump{0, 90, false, true};
    jump.travel_t0 = 0.3;
    jump.travel_t1 = 0.7;
    TrajectoryParams params;
    const TransferredTrajectory t = transfer_trajectory(track, std::span(&jump, 1), Ground::plane(), params);
    const double d = 1.2;
    CHECK(t.apex[0] == Approx(2.5 * d / 4.0));
    for (std::size_t i = 0; i <= 90; ++i) {
        const double time = track.samples[i].t;
        if (time <= 0.3) {
            CHECK(glm::length(t.points[i] - glm::dvec3(0, 0, 0)) < 1e-12);
            CHECK(t.lift[i] == 0.0);
        }
        if (time >= 0.7) {
            CHECK(glm::length(t.points[i] - glm::dvec3(0, 0, 1.2)) < 1e-12);
            CHECK(t.lift[i] == Approx(0.0).margin(1e-12));
        }
    }
    // Mid-flight: the apex α‖e − s‖/4 over the chord's middle.
    CHECK(t.points[45].z == Approx(0.6).margin(1e-9));
    CHECK(t.lift[45] == Approx(2.5 * d / 4.0).margin(1e-9));
    // The doodle's own apex: 0.5 m over its start.
    params.apex = JumpApex::doodle;
    const TransferredTrajectory u = transfer_trajectory(track, std::span(&jump, 1), Ground::plane(), params);
    CHECK(u.apex[0] == Approx(0.5).margin(1e-3));
    CHECK(u.lift[45] == Approx(0.5).margin(1e-3));
}

TEST_CASE("trajectory transfer projects onto terrain", "[transfer]") {
    const Ground hill = height_field(40, -5, 5, -5, 5, [](double x, double z) { return 0.1 * x + 0.05 * z; });
    const smd::Track track = track_of(line({-1, 2, -1}, {1, 2, 1}, 50));
    const PathSegment walk{0, 49};
    const TransferredTrajectory t = transfer_trajectory(track, std::span(&walk, 1), hill);
    for (const glm::dvec3& p : t.points)
        CHECK(p.y == Approx(0.1 * p.x + 0.05 * p.z).margin(1e-9));
    // Off the terrain: the samples keep the last height and are counted.
    const smd::Track off = track_of(line({4, 2, 0}, {8, 2, 0}, 41));
    const PathSegment w2{0, 40};
    TrajectoryParams raw;
    raw.path_smoothing = 0.0;
    const TransferredTrajectory o = transfer_trajectory(off, std::span(&w2, 1), hill, raw);
    CHECK(o.missed == 30);
    CHECK(o.points[40].y == Approx(o.points[10].y));
}

TEST_CASE("trajectory transfer rejects segments outside or across each other", "[transfer]") {
    const smd::Track track = track_of(line({0, 1, 0}, {0, 1, 1}, 10));
    std::vector<PathSegment> bad{{0, 10}};
    CHECK_THROWS_WITH(transfer_trajectory(track, bad, Ground::plane()), Catch::Contains("track has 10"));
    bad = {{0, 6}, {4, 9}};
    CHECK_THROWS_WITH(transfer_trajectory(track, bad, Ground::plane()), Catch::Contains("before the previous"));
}

TEST_CASE("sequence transfer on the mannequin covers the take and follows the path", "[transfer]") {
    const ActionClipSet& set = mannequin_clips();
    // 2 s idle, 3 m walk along +X in 3 s, 1 s idle, a jump of 1 m, 1 s idle (90 Hz).
    std::vector<glm::dvec3> pts = line({0, 1, 0}, {0, 1, 0}, 180);
    pts = concat(pts, line({0, 1, 0}, {3, 1, 0}, 270));
    pts = concat(pts, line({3, 1, 0}, {3, 1, 0}, 90));
    std::vector<glm::dvec3> jump;
    for (int i = 0; i < 90; ++i) {
        const double w = i / 89.0;
        jump.push_back({3 + w, 1 + 1.5 * w * (1 - w), 0});
    }
    pts = concat(pts, jump);
    pts = concat(pts, line({4, 1, 0}, {4, 1, 0}, 90));
    const smd::Track track = track_of(pts);
    const std::vector<smd::ActionSegment> actions{segment("Idle", 0, 179, track), segment("Walk", 180, 449, track),
                                                  segment("Idle", 450, 539, track), segment("Jump", 540, 629, track),
                                                  segment("Idle", 630, 719, track)};
    SequenceParams params;
    const Sequence seq = transfer_sequence(track, actions, set.clips, set.rig, Ground::plane(), params);
    CHECK(seq.clip.duration() == Approx(track.duration()).margin(1e-9));
    CHECK(seq.clip.rate_hz == Approx(30.0).margin(0.5));
    REQUIRE(seq.segments.size() == 5);
    // The walk is cut into cycles of the clip's stride along its 3 m.
    const double stride = set.clips.at("Walk").stride_m;
    REQUIRE(stride > 0.3);
    const double cycles = 3.0 / stride;
    const auto full = static_cast<std::size_t>(std::floor(cycles));
    const double fraction = cycles - double(full);
    CHECK(seq.segments[1].cycles == (fraction < params.min_cycle_fraction ? full : full + 1));
    if (fraction >= params.min_cycle_fraction) CHECK(seq.segments[1].last_cycle_fraction == Approx(fraction));
    CHECK(seq.transitions.size() == 4);

    const std::vector<std::vector<glm::dmat4>> world = world_frames(seq.clip, set.rig);
    const std::size_t hips = set.rig.partition.pelvis;
    auto hips_at = [&](double t) { return glm::dvec3(world[std::size_t(std::lround(t * seq.clip.rate_hz))][hips][3]); };
    // Idle at the start point, walk to x = 3, land the jump at x = 4, hips at a standing height.
    CHECK(std::abs(hips_at(1.0).x) < 0.15);
    CHECK(hips_at(5.5).x == Approx(3.0).margin(0.2));
    CHECK(hips_at(7.9).x == Approx(4.0).margin(0.2));
    for (double t : {1.0, 3.5, 5.5, 7.9})
        CHECK(hips_at(t).y > 0.6);
    // The character faces its walking direction (+X) on the walk: the hips' +Z points along +X.
    const glm::dvec3 forward = glm::dvec3(world[std::size_t(3.5 * seq.clip.rate_hz)][hips] * glm::dvec4(0, 0, 1, 0));
    CHECK(forward.x > 0.8);
    // No pops: across every transition window, no joint turns or the root moves much faster than in
    // the two segments around it (the clips are retimed to the doodle, so their own speeds vary).
    const double rate = seq.clip.rate_hz;
    const std::size_t joints = set.rig.skeleton.size();
    std::vector<double> turn(world.size(), 0.0), move(world.size(), 0.0);
    for (std::size_t f = 1; f < world.size(); ++f) {
        for (std::size_t j = 0; j < joints; ++j) {
            const glm::dquat a = glm::normalize(glm::quat_cast(glm::dmat3(world[f - 1][j])));
            const glm::dquat b = glm::normalize(glm::quat_cast(glm::dmat3(world[f][j])));
            turn[f] = std::max(turn[f], 2.0 * std::acos(std::min(1.0, std::abs(glm::dot(a, b)))) * rate);
        }
        move[f] = glm::length(glm::dvec3(world[f][hips][3]) - glm::dvec3(world[f - 1][hips][3])) * rate;
    }
    const double half = params.transition_window / 2.0;
    for (std::size_t k = 0; k + 1 < seq.segments.size(); ++k) {
        const double boundary = seq.segments[k].t1;
        double inside_turn = 0, outside_turn = 0, inside_move = 0, outside_move = 0;
        for (std::size_t f = 1; f < world.size(); ++f) {
            const double t = double(f) / rate;
            if (t < seq.segments[k].t0 || t > seq.segments[k + 1].t1) continue;
            const bool inside = std::abs(t - boundary) <= half + 1.0 / rate;
            (inside ? inside_turn : outside_turn) = std::max(inside ? inside_turn : outside_turn, turn[f]);
            (inside ? inside_move : outside_move) = std::max(inside ? inside_move : outside_move, move[f]);
        }
        INFO("boundary " << k << " at " << boundary << " s (" << seq.segments[k].action << " -> "
                         << seq.segments[k + 1].action << "): fastest turn " << inside_turn << " rad/s inside, "
                         << outside_turn << " around; root " << inside_move << " m/s inside, " << outside_move
                         << " around");
        CHECK(inside_turn <= 1.5 * outside_turn + 1.0);
        CHECK(inside_move <= 1.5 * outside_move + 0.5);
    }
}

TEST_CASE("a character standing one way that walks off another turns on the spot no faster than max_turn_rate",
          "[transfer]") {
    const ActionClipSet& set = mannequin_clips();
    // Walk 1.5 m along +Z, stand 1.5 s, walk 1.5 m at 150° from +Z (90 Hz): the facing steps by 150°.
    const double turn = 150.0 * std::numbers::pi / 180.0;
    const glm::dvec3 a(0, 1, 0), b(0, 1, 1.5), c = b + 1.5 * glm::dvec3(std::sin(turn), 0.0, std::cos(turn));
    std::vector<glm::dvec3> pts = line(a, b, 135);
    pts = concat(pts, line(b, b, 135));
    pts = concat(pts, line(b, c, 135));
    const smd::Track track = track_of(pts);
    const std::vector<smd::ActionSegment> actions{segment("Walk", 0, 134, track), segment("Idle", 135, 269, track),
                                                  segment("Walk", 270, 404, track)};
    const double boundary = actions[1].t1;
    // The hips' heading per output frame, unwrapped.
    const auto headings = [&](const SequenceParams& params) {
        const Sequence seq = transfer_sequence(track, actions, set.clips, set.rig, Ground::plane(), params);
        const std::vector<std::vector<glm::dmat4>> world = world_frames(seq.clip, set.rig);
        std::vector<double> h;
        h.reserve(world.size());
        for (const std::vector<glm::dmat4>& w : world) {
            const glm::dvec3 f(w[set.rig.partition.pelvis] * glm::dvec4(0, 0, 1, 0));
            double y = std::atan2(f.x, f.z);
            if (!h.empty()) y -= 2.0 * std::numbers::pi * std::round((y - h.back()) / (2.0 * std::numbers::pi));
            h.push_back(y);
        }
        return std::make_pair(h, seq.clip.rate_hz);
    };
    // The fastest heading change over the second boundary's window and a second before it.
    const auto fastest = [&](const std::vector<double>& h, double rate) {
        double m = 0.0;
        for (std::size_t f = 1; f < h.size(); ++f) {
            const double t = double(f) / rate;
            if (t > boundary - 1.0 && t < boundary + 0.15) m = std::max(m, std::abs(h[f] - h[f - 1]) * rate);
        }
        return m;
    };
    SequenceParams limited;
    SequenceParams box;
    box.max_turn_rate = 0.0;
    const auto [hl, rate] = headings(limited);
    const auto [hb, rate_box] = headings(box);
    INFO("fastest turn before the walk: " << fastest(hl, rate) << " rad/s limited, " << fastest(hb, rate_box)
                                          << " over the window alone");
    // The Idle's own sway turns the hips by well under 1 rad/s.
    CHECK(fastest(hl, rate) <= limited.max_turn_rate + 1.0);
    CHECK(fastest(hb, rate_box) > turn / limited.transition_window * 0.8); // the box alone pops
    // The turn starts earlier (on the spot) and ends where the window's does: from the window's end on
    // the two agree, and before the turn they agree too.
    const std::size_t end = std::size_t(std::lround((boundary + 0.2) * rate)), before = std::size_t(std::lround((boundary - 1.2) * rate));
    REQUIRE(hl.size() == hb.size());
    for (std::size_t f = end; f < std::min(hl.size(), end + 30); ++f)
        CHECK(hl[f] == Approx(hb[f]).margin(1e-6));
    CHECK(hl[before] == Approx(hb[before]).margin(1e-6));
    CHECK(std::abs(hl[end] - hl[before]) == Approx(turn).margin(0.35)); // the hips turned the walk's way
}

TEST_CASE("the sequence plan covers the take with pieces, cycles and transitions before any frame is rendered",
          "[transfer]") {
    const ActionClipSet& set = mannequin_clips();
    // 1 s idle, 3 m walk along +X in 3 s, a 1 s Stomp (Strong: a stylized clip), 1 s idle; 90 Hz.
    std::vector<glm::dvec3> pts = line({0, 1, 0}, {0, 1, 0}, 90);
    pts = concat(pts, line({0, 1, 0}, {3, 1, 0}, 270));
    pts = concat(pts, line({3, 1, 0}, {3, 1, 0}, 180));
    const smd::Track track = track_of(pts);
    std::vector<smd::ActionSegment> actions{segment("Idle", 0, 89, track), segment("Walk", 90, 359, track),
                                            segment("Stomp", 360, 449, track), segment("Idle", 450, 539, track)};
    actions[2].effort = smd::Effort{std::nullopt, std::nullopt, 1.0, std::nullopt};
    SequenceParams params;
    const SequencePlan plan = plan_sequence(track, actions, set.clips, set.rig, Ground::plane(), params);

    CHECK(plan.start_time == track.samples.front().t);
    CHECK(plan.end_time == track.samples.back().t);
    REQUIRE(plan.segments.size() == 4);
    REQUIRE(plan.clips.size() == 4);
    CHECK(plan.clips[1] == &set.clips.at("Walk"));
    // The pieces follow each other without gap or overlap from the first sample to the last.
    REQUIRE_FALSE(plan.pieces.empty());
    CHECK(plan.pieces.front().o0 == plan.start_time);
    CHECK(plan.pieces.back().o1 == plan.end_time);
    for (std::size_t i = 0; i + 1 < plan.pieces.size(); ++i) {
        CHECK(plan.pieces[i].o1 == plan.pieces[i + 1].o0);
        CHECK(plan.pieces[i].segment <= plan.pieces[i + 1].segment);
    }
    // Each segment's pieces are its cycles; the walk's cover its 3 m in strides.
    for (std::size_t k = 0; k < plan.segments.size(); ++k) {
        const auto n = std::count_if(plan.pieces.begin(), plan.pieces.end(),
                                     [&](const SequencePiece& p) { return p.segment == k; });
        CHECK(std::size_t(n) == plan.segments[k].cycles);
    }
    const double stride = set.clips.at("Walk").stride_m;
    CHECK(double(plan.segments[1].cycles) == Approx(std::ceil(3.0 / stride - params.min_cycle_fraction)));
    // One transition per boundary between segments, each played inside its pieces' source ranges.
    CHECK(plan.transitions.size() == 3);
    for (const SequencePiece& p : plan.pieces) {
        CHECK(p.s0 >= 0.0);
        CHECK(p.s0 < p.s1);
        CHECK(p.s1 <= p.clip->duration() + 1e-12);
    }
    // The Strong stomp plays a stylized clip the plan owns; neutral full cycles play the library's.
    const auto stomp = std::find_if(plan.pieces.begin(), plan.pieces.end(),
                                    [](const SequencePiece& p) { return p.segment == 2; });
    REQUIRE(stomp != plan.pieces.end());
    CHECK(stomp->clip != &set.clips.at("Stomp").clip);
    CHECK(std::any_of(plan.owned.begin(), plan.owned.end(),
                      [&](const std::unique_ptr<Clip>& c) { return c.get() == stomp->clip; }));
    // §5.4.3: the default library's Stomp is stylized with Weight's full motion scale (every bone:
    // the knee carries a stomp), not the partial one; the other actions with the partial one.
    CHECK(set.clips.at("Stomp").full_weight_scale);
    CHECK_FALSE(set.clips.at("Punch").full_weight_scale);
    {
        const ActionClip& c = set.clips.at("Stomp");
        StylizeParams sp = params.stylize_params;
        sp.rate_hz = params.fps;
        sp.weight_scale = ScaleMode::full;
        const Clip full = stylize(c.clip, set.rig.skeleton, set.rig.partition, c.stages, std::nullopt, 1.0, sp).clip;
        sp.weight_scale = ScaleMode::partial;
        const Clip partial = stylize(c.clip, set.rig.skeleton, set.rig.partition, c.stages, std::nullopt, 1.0, sp).clip;
        REQUIRE(stomp->clip->frames().size() == full.frames().size());
        bool same_as_full = true, same_as_partial = true;
        for (std::size_t i = 0; i < full.frames().size(); ++i) {
            same_as_full = same_as_full && stomp->clip->frames()[i].rotation == full.frames()[i].rotation;
            same_as_partial = same_as_partial && stomp->clip->frames()[i].rotation == partial.frames()[i].rotation;
        }
        CHECK(same_as_full);
        CHECK_FALSE(same_as_partial);
    }
    const auto walk = std::find_if(plan.pieces.begin(), plan.pieces.end(),
                                   [](const SequencePiece& p) { return p.segment == 1; });
    CHECK(walk->clip == &set.clips.at("Walk").clip); // a full cycle, neither stylized nor scaled
    // The trajectory is planned per sample; rendering the plan is transfer_sequence.
    CHECK(plan.trajectory.points.size() == track.size());
    const Sequence rendered = render_sequence(plan_sequence(track, actions, set.clips, set.rig, Ground::plane(), params),
                                              track, set.rig, params);
    const Sequence direct = transfer_sequence(track, actions, set.clips, set.rig, Ground::plane(), params);
    REQUIRE(rendered.clip.frames().size() == direct.clip.frames().size());
    for (std::size_t i = 0; i < direct.clip.frames().size(); ++i)
        CHECK(rendered.clip.frames()[i].rotation == direct.clip.frames()[i].rotation);
    CHECK(rendered.segments == plan.segments);
}

TEST_CASE("editing the action list changes the transferred sequence", "[transfer]") {
    const ActionClipSet& set = mannequin_clips();
    const smd::Track track = track_of(concat(line({0, 1, 0}, {0, 1, 0}, 90), line({0, 1, 0}, {0, 1, 0}, 180)));
    std::vector<smd::ActionSegment> actions{segment("Idle", 0, 89, track), segment("Punch", 90, 269, track)};
    const Sequence base = transfer_sequence(track, actions, set.clips, set.rig, Ground::plane());
    auto differs = [](const Clip& a, const Clip& b) {
        if (a.frame_count() != b.frame_count()) return true;
        for (std::size_t i = 0; i < a.frames().size(); ++i)
            if (glm::length(a.frames()[i].translation - b.frames()[i].translation) > 1e-6 ||
                std::abs(glm::dot(a.frames()[i].rotation, b.frames()[i].rotation)) < 1 - 1e-9)
                return true;
        return false;
    };
    // Renaming an action.
    auto renamed = actions;
    renamed[1].action = "Kick";
    CHECK(differs(base.clip, transfer_sequence(track, renamed, set.clips, set.rig, Ground::plane()).clip));
    // Moving a boundary.
    auto moved = actions;
    moved[0].last = 119;
    moved[1].first = 120;
    CHECK(differs(base.clip, transfer_sequence(track, moved, set.clips, set.rig, Ground::plane()).clip));
    // Changing the effort.
    auto sudden = actions;
    sudden[1].effort = smd::Effort{std::nullopt, 1.0, std::nullopt, std::nullopt};
    const Sequence s = transfer_sequence(track, sudden, set.clips, set.rig, Ground::plane());
    CHECK(differs(base.clip, s.clip));
    CHECK(s.clip.frame_count() == base.clip.frame_count()); // same take, same length
    // Same input, same output.
    CHECK_FALSE(differs(base.clip, transfer_sequence(track, actions, set.clips, set.rig, Ground::plane()).clip));
}

TEST_CASE("sequence transfer names what does not fit", "[transfer]") {
    const ActionClipSet& set = mannequin_clips();
    const smd::Track track = track_of(line({0, 1, 0}, {0, 1, 1}, 90));
    std::vector<smd::ActionSegment> actions{segment("Nope", 0, 89, track)};
    CHECK_THROWS_WITH(transfer_sequence(track, actions, set.clips, set.rig, Ground::plane()),
                      Catch::Contains("no clip for action 'Nope'"));
    actions = {segment("Walk", 0, 89, track)};
    actions[0].last = 95;
    CHECK_THROWS_WITH(transfer_sequence(track, actions, set.clips, set.rig, Ground::plane()),
                      Catch::Contains("outside the track"));
}

TEST_CASE("strides are measured from the clips", "[transfer]") {
    const ActionClipSet& set = mannequin_clips();
    // The mannequin's travelling clips state their stride in their keyframe files; the measured
    // root displacement agrees.
    const CharacterFile& file = set.character;
    for (const char* name : {"Walk", "Walk Back", "Side Walk Left", "Side Walk Right"}) {
        const ActionClip& c = set.clips.at(name);
        INFO(name);
        CHECK(c.stride_m > 0.3);
        CHECK(glm::length(c.travel) == Approx(1.0));
    }
    CHECK(set.clips.at("Walk").travel.z > 0.99);
    CHECK(set.clips.at("Walk Back").travel.z < -0.99);
    CHECK(set.clips.at("Side Walk Left").travel.x > 0.99);
    // An in-place walk (the root's travel removed) is measured from its planted feet instead.
    Clip in_place = set.clips.at("Walk").clip;
    const std::size_t hips = set.rig.partition.pelvis;
    const glm::dvec3 start = in_place.at(0, hips).translation;
    for (std::size_t f = 0; f < in_place.frame_count(); ++f) {
        in_place.at(f, hips).translation.x = start.x;
        in_place.at(f, hips).translation.z = start.z;
    }
    const StrideEstimate e = estimate_stride(in_place, file.skeleton, set.rig.partition, file.placement);
    CHECK(e.from_feet);
    CHECK(e.stride_m == Approx(set.clips.at("Walk").stride_m).epsilon(0.35));
}

TEST_CASE("enforced positioning walks to where the doodle went after an in-place action", "[transfer]") {
    const ActionClipSet& set = mannequin_clips();
    // A 3 s punch during which the hand drifts 1 m along +X, then 1 s of idle.
    std::vector<glm::dvec3> pts = line({0, 1, 0}, {1, 1, 0}, 270);
    pts = concat(pts, line({1, 1, 0}, {1, 1, 0}, 90));
    const smd::Track track = track_of(pts);
    const std::vector<smd::ActionSegment> actions{segment("Punch", 0, 269, track), segment("Idle", 270, 359, track)};
    SequenceParams params;
    const Sequence merged = transfer_sequence(track, actions, set.clips, set.rig, Ground::plane(), params);
    params.enforce_positioning = true;
    const Sequence enforced = transfer_sequence(track, actions, set.clips, set.rig, Ground::plane(), params);
    REQUIRE(merged.segments.size() == 2);
    REQUIRE(enforced.segments.size() == 3);
    CHECK(enforced.segments[1].action == "Walk");
    // The walk takes what it needs at the clip's pace (1 m), at most half the punch.
    const ActionClip& walk = set.clips.at("Walk");
    const double needed = std::min(1.0 / (walk.stride_m / walk.clip.duration()), 1.5);
    CHECK(enforced.segments[1].t1 - enforced.segments[1].t0 == Approx(needed).margin(0.05));
    const auto end_x = [&](const Sequence& s) { return s.trajectory.points.back().x; };
    CHECK(end_x(merged) == Approx(0.0).margin(1e-9));
    CHECK(end_x(enforced) == Approx(1.0).margin(1e-9));
    // The punch itself still stands at its first point.
    CHECK(std::abs(enforced.trajectory.points[100].x) < 1e-9);
}

TEST_CASE("random action sequences on the mannequin have no pops at their transitions", "[transfer]") {
    const ActionClipSet& set = mannequin_clips();
    std::vector<std::string> names;
    for (const auto& [name, clip] : set.clips)
        names.push_back(name);
    std::mt19937_64 rng(2024);
    std::uniform_int_distribution<std::size_t> pick(0, names.size() - 1);
    std::uniform_int_distribution<std::size_t> length(60, 200); // samples at 90 Hz
    const std::size_t hips = set.rig.partition.pelvis;
    for (int trial = 0; trial < 6; ++trial) {
        // A doodle that wanders along +Z (so travelling actions have a path), segment by segment.
        std::vector<glm::dvec3> pts;
        std::vector<std::pair<std::string, std::pair<std::size_t, std::size_t>>> plan;
        for (int k = 0; k < 6; ++k) {
            const std::size_t n = length(rng);
            const std::size_t first = pts.size();
            const glm::dvec3 start = pts.empty() ? glm::dvec3(0, 1, 0) : pts.back();
            for (std::size_t i = 1; i <= n; ++i)
                pts.push_back(start + glm::dvec3(0.2 * std::sin(0.05 * double(i)), 0.0, 0.01 * double(i)));
            plan.push_back({names[pick(rng)], {first, pts.size() - 1}});
        }
        const smd::Track track = track_of(pts);
        std::vector<smd::ActionSegment> actions;
        for (const auto& [name, range] : plan)
            actions.push_back(segment(name, range.first, range.second, track));
        SequenceParams params;
        const Sequence seq = transfer_sequence(track, actions, set.clips, set.rig, Ground::plane(), params);
        const std::vector<std::vector<glm::dmat4>> world = world_frames(seq.clip, set.rig);
        const double rate = seq.clip.rate_hz;
        std::vector<double> turn(world.size(), 0.0), move(world.size(), 0.0);
        for (std::size_t f = 1; f < world.size(); ++f) {
            for (std::size_t j = 0; j < set.rig.skeleton.size(); ++j) {
                const glm::dquat a = glm::normalize(glm::quat_cast(glm::dmat3(world[f - 1][j])));
                const glm::dquat b = glm::normalize(glm::quat_cast(glm::dmat3(world[f][j])));
                turn[f] = std::max(turn[f], 2.0 * std::acos(std::min(1.0, std::abs(glm::dot(a, b)))) * rate);
            }
            move[f] = glm::length(glm::dvec3(world[f][hips][3]) - glm::dvec3(world[f - 1][hips][3])) * rate;
        }
        for (std::size_t k = 0; k + 1 < seq.segments.size(); ++k) {
            const double boundary = seq.segments[k].t1, half = params.transition_window / 2.0;
            double inside_turn = 0, outside_turn = 0, inside_move = 0, outside_move = 0;
            for (std::size_t f = 1; f < world.size(); ++f) {
                const double t = double(f) / rate;
                if (t < seq.segments[k].t0 || t > seq.segments[k + 1].t1) continue;
                const bool inside = std::abs(t - boundary) <= half + 1.0 / rate;
                double& tt = inside ? inside_turn : outside_turn;
                double& mm = inside ? inside_move : outside_move;
                tt = std::max(tt, turn[f]);
                mm = std::max(mm, move[f]);
            }
            INFO("trial " << trial << ", " << seq.segments[k].action << " -> " << seq.segments[k + 1].action << " at "
                          << boundary << " s: turn " << inside_turn << " rad/s inside, " << outside_turn
                          << " around; root " << inside_move << " m/s inside, " << outside_move << " around");
            CHECK(inside_turn <= 1.5 * outside_turn + 1.0);
            CHECK(inside_move <= 1.5 * outside_move + 0.5);
        }
    }
}
