#include <smd/story/placement.hpp>

#include <smd/animation/sequence_transfer.hpp>
#include <smd/animation/trajectory_transfer.hpp>
#include <smd/error.hpp>
#include <smd/recognition/pattern.hpp>
#include <smd/validate.hpp>

#include <glm/gtc/quaternion.hpp>
#include <glm/gtx/quaternion.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <string_view>
#include <utility>

namespace smd::story {
namespace {

namespace an = smd::animation;
namespace rc = smd::recognition;

constexpr glm::dvec3 kUp{0.0, 1.0, 0.0};

glm::dvec3 horizontal(glm::dvec3 v) {
    v.y = 0.0;
    return v;
}
double wrap(double angle) { return angle - 2.0 * std::numbers::pi * std::round(angle / (2.0 * std::numbers::pi)); }
glm::dvec3 forward_of(double yaw) { return {std::sin(yaw), 0.0, std::cos(yaw)}; }
glm::dquat turn(double yaw) { return glm::angleAxis(yaw, kUp); }

const an::ActionClipSet& clips_for(const an::SceneCast& cast, const std::string& id) {
    if (const auto it = cast.by_track.find(id); it != cast.by_track.end() && it->second != nullptr) return *it->second;
    if (cast.fallback == nullptr) throw Error("place_interactions: no character plays track '" + id + "'");
    return *cast.fallback;
}

// Where the character of track `id` stands (ground point) and faces at every sample, as
// transfer_scene will play the list: "unknown" segments play Idle there too.
an::TransferredTrajectory where_it_stands(const Track& track, const TrackActions& actions, const an::SceneCast& cast,
                                          const an::Ground& ground, const an::SceneParams& scene,
                                          const std::string& idle) {
    const an::ActionClipSet& clips = clips_for(cast, track.id);
    std::vector<ActionSegment> segments = actions.actions;
    for (ActionSegment& s : segments)
        if (clips.clips.count(s.action) == 0) s.action = idle;
    an::SequenceParams sequence = scene.sequence;
    sequence.fps = clips.fps;
    sequence.scene_start = std::numeric_limits<double>::quiet_NaN();
    sequence.scene_end = std::numeric_limits<double>::quiet_NaN();
    an::SequencePlan plan = an::plan_sequence(track, segments, clips.clips, clips.rig, ground, sequence);
    return std::move(plan.trajectory);
}


// One implicit walk leg (§6.4): the pattern's minimal word stretched over the leg's duration (its
// length at `speed`, else the least the pattern can fill), aimed and scaled at `to` (eq. 6.8), the
// prop turned gradually (eq. 6.9). The samples after `from`, times from `from.t` at the take's rate.
std::vector<Sample> walk_leg(const rc::Pattern& pattern, const Sample& from, const glm::dvec3& to, double speed,
                             const rc::SynthParams& synth, const std::string& action) {
    const double length = glm::length(horizontal(to - from.p));
    rc::ActionRequest request;
    request.target = glm::dvec3(to.x, from.p.y, to.z);
    request.cyclic = true;
    request.name = action;
    const double wanted = length / speed;
    const auto limit = static_cast<std::size_t>(std::ceil(3.0 * synth.rate_hz)); // 3 s more at most
    for (std::size_t extra = 0; extra <= limit; ++extra) {
        request.duration = wanted + double(extra) / synth.rate_hz;
        Track leg;
        try {
            leg = rc::synthesize_action(pattern, request, synth, rc::Pose{from.p, from.q});
        } catch (const Error& e) {
            if (std::string_view(e.what()).find("too sharp") == std::string_view::npos)
                continue; // too short, or not fillable at this length: one sample longer
            // A turn too sharp to spread over the leg (eq. 6.9): the prop turns at the leg's start.
            rc::SynthParams rigid = synth;
            rigid.smooth_orientation = false;
            try {
                leg = rc::synthesize_action(pattern, request, rigid, rc::Pose{from.p, from.q});
            } catch (const Error&) {
                continue;
            }
        }
        std::vector<Sample> out(leg.samples.begin() + 1, leg.samples.end());
        for (Sample& s : out)
            s.t += from.t;
        return out;
    }
    throw Error("place_interactions: the '" + action + "' pattern cannot draw a walk of " + std::to_string(length) +
                " m at " + std::to_string(synth.rate_hz) + " Hz");
}

struct RoleWalk {
    std::vector<Sample> samples; // the outward walk (after the start sample), empty: no walk
    std::string action;          // the walk it plays
    std::string back_action;     // the return's
    bool turned_back = false;    // the return turned by π (then it plays `action` again)
    bool round = false;          // through the approach point (not one straight leg)
    double distance = 0.0;
};

// The outward walk of a mover from take sample `from` (where its character stands at `stands`,
// facing `faces`) to the place `place` facing `goal`, and how it returns.
RoleWalk plan_walk(const Sample& from, const glm::dvec3& stands, double faces, const glm::dvec3& place, double goal,
                   const Library& library, const an::ActionClipSet& clips, const PlacementParams& params,
                   const rc::SynthParams& synth, bool round) {
    RoleWalk w;
    const glm::dvec3 v = horizontal(place - stands);
    w.distance = glm::length(v);
    const double facing_error = std::abs(wrap(faces - goal));
    if (w.distance < params.min_distance && facing_error < params.min_turn) return w;

    const ActionSpec* walk = library.find_action(params.walk);
    const ActionSpec* back = params.walk_back.empty() ? nullptr : library.find_action(params.walk_back);
    if (walk == nullptr) throw Error("place_interactions: the library has no '" + params.walk + "' action to walk with");
    const rc::Pattern forward = rc::Pattern::compile(walk->pattern, walk->name);
    // Path facing turns a walking character so that its clip's travel direction follows the path:
    // it faces the path's heading minus the clip's travel heading (a few degrees for a Walk that
    // drifts, π for a Walk Back).
    const auto travel_yaw = [&](const ActionSpec* a) {
        const auto it = a == nullptr ? clips.clips.end() : clips.clips.find(a->name);
        if (it == clips.clips.end()) return a == back ? std::numbers::pi : 0.0;
        const glm::dvec3 t = horizontal(it->second.travel);
        return glm::length(t) > 1e-9 ? an::heading_of(t) : 0.0;
    };
    const double tau = travel_yaw(walk), tau_back = travel_yaw(back);
    // The take-space displacement the character's path follows (the trajectory transfer takes the
    // running offset back over a walk, so the walk's last sample is where the character ends).
    const glm::dvec3 target = from.p + (place - stands) * glm::dvec3(1.0, 0.0, 1.0);
    w.turned_back = params.turn_back || back == nullptr;
    const bool long_enough = w.distance >= 0.1 || facing_error < params.min_turn;
    const auto along = [&](glm::dvec3 d, double travel) {
        return w.distance > 1e-9 && std::abs(wrap(an::heading_of(d) - travel - goal)) < params.min_turn;
    };
    if (!round && long_enough && along(v, tau)) { // straight ahead
        w.action = walk->name;
        w.samples = walk_leg(forward, from, target, params.walk_speed, synth, w.action);
    } else if (!round && long_enough && back != nullptr && along(v, tau_back)) { // straight behind: step back
        w.action = back->name;
        w.samples = walk_leg(rc::Pattern::compile(back->pattern, back->name), from, target, params.walk_speed, synth,
                             w.action);
    } else {
        w.action = walk->name;
        w.round = true;
        const double travel = tau;
        const rc::Pattern& pattern = forward;
        // The path: a cubic Bézier from here, leaving along the way the character faces (so that it
        // turns while it walks, not on the spot, and the reversed return ends facing as it began),
        // to the approach point, arriving along the goal's heading, then straight in. One straight
        // walk of the path's length is synthesized along the first heading and bent onto it: each
        // sample's place along the walk goes to the same arc length on the path, its sideways part
        // and the prop turned with the path's tangent, so the strokes stay what the prop did (a
        // Walk, read as one) while the path curves.
        const glm::dvec3 arrive = forward_of(goal + travel);
        const glm::dvec3 approach = target - arrive * params.run_in;
        const double span = glm::length(horizontal(approach - from.p));
        const double k = std::clamp(0.35 * span, 0.1, 0.5);
        const glm::dvec3 f = forward_of(faces + travel);
        const glm::dvec3 c0 = from.p, c1 = from.p + f * k, c2 = approach - arrive * k, c3 = approach;
        constexpr std::size_t kSteps = 256;
        std::vector<glm::dvec3> path;
        path.reserve(kSteps + 2);
        for (std::size_t j = 0; j <= kSteps; ++j) {
            const double u = double(j) / double(kSteps), u1 = 1.0 - u;
            path.push_back(u1 * u1 * u1 * c0 + 3.0 * u1 * u1 * u * c1 + 3.0 * u1 * u * u * c2 + u * u * u * c3);
        }
        path.push_back(target);
        std::vector<double> arc(path.size(), 0.0);
        for (std::size_t j = 1; j < path.size(); ++j)
            arc[j] = arc[j - 1] + glm::length(horizontal(path[j] - path[j - 1]));
        const double total = arc.back();
        const double h0 = an::heading_of(f);
        std::vector<Sample> straight = walk_leg(pattern, from, from.p + f * total, params.walk_speed, synth, w.action);
        std::size_t seg = 1;
        for (Sample& x : straight) {
            const glm::dvec3 d = x.p - from.p;
            const double s = std::clamp(glm::dot(horizontal(d), f), 0.0, total);
            const glm::dvec3 side = d - f * glm::dot(horizontal(d), f); // sideways and vertical
            while (seg + 1 < arc.size() && arc[seg] < s)
                ++seg;
            const double len = std::max(arc[seg] - arc[seg - 1], 1e-12);
            const double w01 = std::clamp((s - arc[seg - 1]) / len, 0.0, 1.0);
            const glm::dvec3 on = path[seg - 1] + (path[seg] - path[seg - 1]) * w01;
            const glm::dvec3 tangent = horizontal(path[seg] - path[seg - 1]);
            const glm::dquat bend = turn(glm::length(tangent) > 1e-12 ? wrap(an::heading_of(tangent) - h0) : 0.0);
            x.p = glm::dvec3(on.x, from.p.y, on.z) + bend * side;
            x.q = glm::normalize(bend * x.q);
        }
        straight.back().p = target; // the walk ends on its place (to rounding)
        w.samples = std::move(straight);
    }
    if (w.turned_back)
        w.back_action = w.action;
    else
        w.back_action = w.action == walk->name ? back->name : walk->name;
    return w;
}

// The return (§6.2.2): the outward walk reversed (turned by π about +Y when `turned`), moved so that
// it starts at `start` and ends at `end` (the offsets blended along it), its orientations corrected
// the same way. Times from start.t at `h`.
std::vector<Sample> return_walk(const Sample& before, const std::vector<Sample>& outward, bool turned,
                                const Sample& start, const Sample& end, double h) {
    // The outward path with its start sample: W[0] = before, W[n] = outward.back().
    std::vector<Sample> w;
    w.reserve(outward.size() + 1);
    w.push_back(before);
    w.insert(w.end(), outward.begin(), outward.end());
    const std::size_t n = w.size() - 1;
    const glm::dquat flip = turned ? turn(std::numbers::pi) : glm::dquat(1.0, 0.0, 0.0, 0.0);
    const glm::dvec3 off0 = start.p - w[n].p, off1 = end.p - w[0].p;
    const glm::dquat c0 = glm::normalize(start.q * glm::inverse(flip * w[n].q));
    const glm::dquat c1 = glm::normalize(end.q * glm::inverse(flip * w[0].q));
    std::vector<Sample> out;
    out.reserve(n);
    for (std::size_t j = 1; j <= n; ++j) {
        const double s = double(j) / double(n);
        const Sample& src = w[n - j];
        Sample x;
        x.t = start.t + double(j) * h;
        x.p = src.p + off0 + (off1 - off0) * s;
        x.q = glm::normalize(glm::slerp(c0, c1, s) * flip * src.q);
        out.push_back(x);
    }
    return out;
}

// A block of samples and the segments over them, to put in a track.
struct Block {
    std::vector<Sample> samples;
    std::vector<std::pair<std::string, std::size_t>> runs; // (action, sample count), in order
};

void add_run(Block& b, const std::vector<Sample>& samples, const std::string& action) {
    if (samples.empty()) return;
    b.samples.insert(b.samples.end(), samples.begin(), samples.end());
    b.runs.emplace_back(action, samples.size());
}

// Holds `pose` for samples until the block has `count` samples, as `action`.
void pad(Block& b, const Sample& pose, std::size_t count, double t0, double h, const std::string& action) {
    if (b.samples.size() >= count) return;
    const std::size_t holds = count - b.samples.size();
    std::vector<Sample> still(holds, pose);
    const std::size_t first = b.samples.size() + 1;
    for (std::size_t j = 0; j < holds; ++j)
        still[j].t = t0 + double(first + j) * h;
    add_run(b, still, action);
}

ActionSegment make_segment(const std::string& action, std::size_t first, std::size_t last, const Track& track) {
    ActionSegment s;
    s.action = action;
    s.first = first;
    s.last = last;
    s.t0 = track.samples[first].t;
    s.t1 = track.samples[last].t;
    return s;
}

// Inserts `block` after sample `after`; samples after it move by `delta` s, segments after it by
// the block's size and `delta`. A segment running across `after` is cut there (its second part
// keeps its action).
void insert_block(Track& track, TrackActions& actions, std::size_t after, const Block& block, double delta) {
    const std::size_t m = block.samples.size();
    std::vector<ActionSegment> out;
    out.reserve(actions.actions.size() + block.runs.size() + 1);
    bool placed = false;
    auto place_block = [&] {
        std::size_t at = after + 1;
        for (const auto& [action, count] : block.runs) {
            ActionSegment s;
            s.action = action;
            s.first = at;
            s.last = at + count - 1;
            s.t0 = block.samples[at - after - 1].t;
            s.t1 = block.samples[s.last - after - 1].t;
            out.push_back(s);
            at += count;
        }
        placed = true;
    };
    for (ActionSegment s : actions.actions) {
        if (s.last <= after) {
            out.push_back(s);
            continue;
        }
        if (s.first <= after) { // runs across: cut
            ActionSegment head = s;
            head.last = after;
            head.t1 = track.samples[after].t;
            out.push_back(head);
            s.first = after + 1;
            s.t0 = track.samples[after + 1].t;
        }
        if (!placed) place_block();
        s.first += m;
        s.last += m;
        s.t0 += delta;
        s.t1 += delta;
        out.push_back(s);
    }
    if (!placed) place_block();
    for (std::size_t i = after + 1; i < track.samples.size(); ++i)
        track.samples[i].t += delta;
    track.samples.insert(track.samples.begin() + static_cast<std::ptrdiff_t>(after + 1), block.samples.begin(),
                         block.samples.end());
    actions.actions = std::move(out);
    actions.token_stream.clear(); // the tokens no longer match the samples
}

// Replaces samples [first, first + block size) by `block` (same count); segments over them are
// replaced by the block's, the segment they cut into keeps the rest.
void replace_block(Track& track, TrackActions& actions, std::size_t first, const Block& block) {
    const std::size_t m = block.samples.size();
    const std::size_t last = first + m - 1;
    for (std::size_t j = 0; j < m; ++j) {
        const double t = track.samples[first + j].t;
        track.samples[first + j] = block.samples[j];
        track.samples[first + j].t = t;
    }
    std::vector<ActionSegment> out;
    out.reserve(actions.actions.size() + block.runs.size() + 1);
    bool placed = false;
    auto place_block = [&] {
        std::size_t at = first;
        for (const auto& [action, count] : block.runs) {
            out.push_back(make_segment(action, at, at + count - 1, track));
            at += count;
        }
        placed = true;
    };
    for (const ActionSegment& s : actions.actions) {
        if (s.last < first) {
            out.push_back(s);
            continue;
        }
        if (s.first > last) {
            if (!placed) place_block();
            out.push_back(s);
            continue;
        }
        if (s.first < first) {
            ActionSegment head = s;
            head.last = first - 1;
            head.t1 = track.samples[head.last].t;
            out.push_back(head);
        }
        if (!placed) place_block();
        if (s.last > last) {
            ActionSegment tail = make_segment(s.action, last + 1, s.last, track);
            tail.effort = s.effort;
            tail.match = s.match;
            tail.distance = s.distance;
            out.push_back(tail);
        }
    }
    if (!placed) place_block();
    actions.actions = std::move(out);
    actions.token_stream.clear();
}

// Moves a part, samples [first, last], rigidly to where the walk left the prop (`at`): turned about
// +Y through its first sample so that its first prop heading is the walk's last, and translated
// horizontally there, so the doodle stays continuous.
void move_part(Track& track, std::size_t first, std::size_t last, const Sample& at) {
    const auto heading = [](const glm::dquat& q) { return an::heading_of(q * glm::dvec3(0.0, 0.0, 1.0)); };
    const glm::dquat r = turn(wrap(heading(at.q) - heading(track.samples[first].q)));
    const glm::dvec3 pivot = track.samples[first].p;
    const glm::dvec3 shift = horizontal(at.p - pivot);
    for (std::size_t i = first; i <= last; ++i) {
        Sample& s = track.samples[i];
        s.p = pivot + r * (s.p - pivot) + shift;
        s.q = glm::normalize(r * s.q);
    }
}

// Where the character of `track` stands and faces once `walk` has been played from sample `a` (the
// trajectory transfer's own reading: path smoothing, tangent window and the clip's travel all count).
std::pair<glm::dvec3, double> after_walk(const Track& track, const TrackActions& actions, std::size_t a,
                                         const RoleWalk& walk, double h, const an::SceneCast& cast,
                                         const an::Ground& ground, const an::SceneParams& scene,
                                         const std::string& idle) {
    Track t;
    t.id = track.id;
    t.samples.assign(track.samples.begin(), track.samples.begin() + static_cast<std::ptrdiff_t>(a + 1));
    TrackActions ta;
    ta.id = track.id;
    for (const ActionSegment& s : actions.actions) {
        if (s.first > a) break;
        ActionSegment c = s;
        if (c.last > a) {
            c.last = a;
            c.t1 = t.samples[a].t;
        }
        ta.actions.push_back(c);
    }
    t.samples.insert(t.samples.end(), walk.samples.begin(), walk.samples.end());
    ta.actions.push_back(make_segment(walk.action, a + 1, t.samples.size() - 1, t));
    const std::size_t hold = static_cast<std::size_t>(std::ceil(0.4 / h));
    Sample still = t.samples.back();
    for (std::size_t j = 1; j <= hold; ++j) {
        still.t = walk.samples.back().t + double(j) * h;
        t.samples.push_back(still);
    }
    ta.actions.push_back(make_segment(idle, t.samples.size() - hold, t.samples.size() - 1, t));
    const an::TransferredTrajectory stands = where_it_stands(t, ta, cast, ground, scene, idle);
    return {stands.points.back(), stands.yaw.back()};
}
} // namespace

Placement place_interactions(const Take& take, const ActionList& actions, const Library& library,
                             const an::SceneCast& cast, const an::Ground& ground, const an::SceneParams& scene,
                             const PlacementParams& params) {
    validate_actions(actions, take, scene.actions_source.empty() ? "action list" : scene.actions_source);
    if (library.find_action(params.idle) == nullptr)
        throw Error("place_interactions: the library has no '" + params.idle + "' action to wait with");
    Placement out{take, actions, {}, {}};
    const double h = 1.0 / take.rate_hz;
    rc::SynthParams synth = params.synth;
    synth.rate_hz = take.rate_hz;

    // In time order; each one placed moves the later ones.
    std::vector<std::size_t> order(out.actions.interactions.size());
    for (std::size_t k = 0; k < order.size(); ++k)
        order[k] = k;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
        return out.actions.interactions[x].t0 < out.actions.interactions[y].t0;
    });
    double busy_until = -std::numeric_limits<double>::infinity(); // the last placed interaction's end
    for (const std::size_t index : order) {
        const InteractionOccurrence o = out.actions.interactions[index];
        const auto spec = std::find_if(library.interactions.begin(), library.interactions.end(),
                                       [&](const InteractionSpec& s) { return s.name == o.interaction; });
        if (spec == library.interactions.end() || spec->placement.empty()) continue;
        if (!params.all && spec->method != "placement") continue;
        const std::string what = "interaction '" + o.interaction + "' at " + std::to_string(o.t0) + " s";
        if (o.tracks.size() != spec->roles.size()) {
            out.warnings.push_back(what + ": " + std::to_string(o.tracks.size()) + " tracks for " +
                                   std::to_string(spec->roles.size()) + " roles; not placed");
            continue;
        }
        if (o.t0 < busy_until) {
            out.warnings.push_back(what + ": overlaps the interaction placed before it; not placed");
            continue;
        }
        // Each role's track, segment and where its character stands and faces.
        struct Role {
            Track* track = nullptr;
            TrackActions* actions = nullptr;
            std::size_t segment = 0, first = 0, last = 0;
            an::TransferredTrajectory stands;
        };
        std::vector<Role> roles(o.tracks.size());
        bool ok = true;
        for (std::size_t r = 0; r < roles.size() && ok; ++r) {
            Track* track = out.take.find(o.tracks[r]);
            const auto found = std::find_if(out.actions.tracks.begin(), out.actions.tracks.end(),
                                            [&](const TrackActions& t) { return t.id == o.tracks[r]; });
            const std::optional<std::size_t> seg =
                track != nullptr && found != out.actions.tracks.end()
                    ? an::role_segment(found->actions, spec->roles[r].action, o.t0, o.t1)
                    : std::nullopt;
            if (!seg) {
                out.warnings.push_back(what + ": track '" + o.tracks[r] + "' plays no '" + spec->roles[r].action +
                                       "' there; not placed");
                ok = false;
                break;
            }
            roles[r].track = track;
            roles[r].actions = &*found;
            roles[r].segment = *seg;
            roles[r].first = found->actions[*seg].first;
            roles[r].last = found->actions[*seg].last;
            if (roles[r].first == 0) {
                out.warnings.push_back(what + ": track '" + o.tracks[r] +
                                       "' begins with it, so there is nowhere to walk from; not placed");
                ok = false;
                break;
            }
            roles[r].stands = where_it_stands(*track, *found, cast, ground, scene, params.idle);
        }
        if (!ok) continue;
        for (std::size_t r = 0; r < roles.size(); ++r)
            for (std::size_t q = r + 1; q < roles.size(); ++q)
                if (roles[r].track == roles[q].track) ok = false;
        if (!ok) {
            out.warnings.push_back(what + ": one track plays two of its roles; not placed");
            continue;
        }

        // eq. 6.1–6.3: each mover's place d_k = P¹ + I₀¹I₀ᵏ (turned into role 0's facing) and facing.
        const Role& ref = roles[0];
        const glm::dvec3 p_ref = ref.stands.points[ref.first];
        const double yaw_ref = ref.stands.yaw[ref.first];
        PlacedInteraction placed;
        placed.interaction = o.interaction;
        placed.index = index;
        placed.tracks = o.tracks;
        placed.roles.resize(roles.size());
        std::vector<RoleWalk> walks(roles.size());
        std::size_t longest = 0;
        for (std::size_t r = 0; r < roles.size(); ++r) {
            placed.roles[r].track = o.tracks[r];
            if (r == 0) continue;
            const auto p = std::find_if(spec->placement.begin(), spec->placement.end(),
                                        [&](const RolePlacement& x) { return std::size_t(x.role) == r; });
            const glm::dvec3 offset(p->offset[0], 0.0, p->offset[2]);
            const glm::dvec3 place = p_ref + turn(yaw_ref) * offset;
            const double goal = yaw_ref + p->yaw;
            const std::size_t a = roles[r].first - 1;
            // Planned, then played by the trajectory transfer and corrected by what it missed (the
            // path's smoothing and the walk's last strokes bend the final heading by some degrees).
            glm::dvec3 aim_place = place;
            double aim_goal = goal;
            bool round = false;
            for (int attempt = 0; attempt < 10; ++attempt) {
                walks[r] = plan_walk(roles[r].track->samples[a], roles[r].stands.points[a], roles[r].stands.yaw[a],
                                     aim_place, aim_goal, library, clips_for(cast, o.tracks[r]), params, synth, round);
                if (walks[r].samples.empty()) break;
                const auto [at, faces] =
                    after_walk(*roles[r].track, *roles[r].actions, a, walks[r], h, cast, ground, scene, params.idle);
                const double yaw_error = wrap(faces - goal);
                const glm::dvec3 miss = horizontal(at - place);
                if (std::abs(yaw_error) < 0.01 && glm::length(miss) < 0.005) break;
                if (!walks[r].round && std::abs(yaw_error) > params.min_turn) {
                    round = true; // a straight leg cannot turn: go round
                    aim_place = place;
                    aim_goal = goal;
                    continue;
                }
                aim_goal -= yaw_error;
                aim_place -= miss;
            }
            walks[r].distance = glm::length(horizontal(place - roles[r].stands.points[a]));
            longest = std::max(longest, walks[r].samples.size());
            placed.roles[r].distance = walks[r].distance;
            placed.roles[r].walk_seconds = double(walks[r].samples.size()) * h;
            placed.roles[r].walk_action = walks[r].samples.empty() ? "" : walks[r].action;
        }
        if (longest == 0) continue; // everyone is where the interaction wants them
        const std::size_t m = longest;
        const double delta = double(m) * h;
        placed.delta = delta;
        double walks_start = std::numeric_limits<double>::infinity();
        for (const Role& role : roles)
            walks_start = std::min(walks_start, role.track->samples[role.first - 1].t);
        placed.walks_start = walks_start;

        if (params.time == PlacementTime::shorten) {
            bool fits = true;
            for (const Role& role : roles)
                fits = fits && role.last >= role.first + 2 * m + 2;
            if (!fits) {
                out.warnings.push_back(what + ": its parts are too short to give the walks " +
                                       std::to_string(2.0 * delta) + " s; the others wait instead");
            } else {
                for (std::size_t r = 0; r < roles.size(); ++r) {
                    Role& role = roles[r];
                    Track& track = *role.track;
                    const Sample before = track.samples[role.first - 1];
                    const Sample role_end = track.samples[role.last];
                    Block outward;
                    add_run(outward, walks[r].samples, walks[r].action);
                    const Sample rest = outward.samples.empty() ? before : outward.samples.back();
                    pad(outward, rest, m, before.t, h, params.idle);
                    // The part that still plays, moved to the place.
                    const std::size_t keep0 = role.first + m, keep1 = role.last - m;
                    const bool moves = r > 0 && !walks[r].samples.empty();
                    if (moves) move_part(track, keep0, keep1, rest);
                    Block back;
                    if (moves)
                        add_run(back,
                                return_walk(before, walks[r].samples, walks[r].turned_back, track.samples[keep1],
                                            role_end, h),
                                walks[r].back_action);
                    pad(back, moves ? role_end : track.samples[keep1], m, track.samples[keep1].t, h, params.idle);
                    replace_block(track, *role.actions, role.first, outward);
                    replace_block(track, *role.actions, keep1 + 1, back);
                    if (moves) {
                        placed.roles[r].walk_first = role.first;
                        placed.roles[r].walk_last = role.first + walks[r].samples.size() - 1;
                    }
                }
                out.actions.interactions[index].t0 += delta;
                out.actions.interactions[index].t1 -= delta;
                busy_until = out.actions.interactions[index].t1;
                out.placed.push_back(std::move(placed));
                continue;
            }
        }

        // Waiting (the thesis's choice): δt before the parts, δt after, everything later 2δt later.
        const double t_off = 2.0 * delta;
        placed.t_off = t_off;
        std::vector<const Track*> in_it;
        in_it.reserve(roles.size());
        for (std::size_t r = 0; r < roles.size(); ++r) {
            Role& role = roles[r];
            Track& track = *role.track;
            in_it.push_back(&track);
            const std::size_t a = role.first - 1;
            const Sample before = track.samples[a];
            Block outward;
            add_run(outward, walks[r].samples, walks[r].action);
            const Sample rest = outward.samples.empty() ? before : outward.samples.back();
            pad(outward, rest, m, before.t, h, params.idle);
            // The part, moved to the place (turned so the prop faces as the walk left it).
            const Sample role_end = track.samples[role.last]; // where the return ends: the part's own end
            const bool moves = r > 0 && !walks[r].samples.empty();
            if (moves) move_part(track, role.first, role.last, rest);
            insert_block(track, *role.actions, a, outward, delta);
            if (moves) {
                placed.roles[r].walk_first = a + 1;
                placed.roles[r].walk_last = a + walks[r].samples.size();
            }
            const std::size_t last = role.last + m; // the part's last sample, moved
            Block back;
            if (moves)
                add_run(back, return_walk(before, walks[r].samples, walks[r].turned_back, track.samples[last], role_end, h),
                        walks[r].back_action);
            pad(back, moves ? role_end : track.samples[last], m, track.samples[last].t, h, params.idle);
            insert_block(track, *role.actions, last, back, delta);
        }
        // Everyone else waits 2δt once it ends what it was doing when the walks began.
        for (Track& track : out.take.tracks) {
            if (std::find(in_it.begin(), in_it.end(), &track) != in_it.end() || track.samples.empty()) continue;
            TrackActions* list = nullptr;
            for (TrackActions& t : out.actions.tracks)
                if (t.id == track.id) list = &t;
            if (track.samples.front().t > walks_start) { // starts later: all of it moves
                for (Sample& s : track.samples)
                    s.t += t_off;
                if (list != nullptr)
                    for (ActionSegment& s : list->actions) {
                        s.t0 += t_off;
                        s.t1 += t_off;
                    }
                continue;
            }
            if (track.samples.back().t <= walks_start) continue; // over before
            std::size_t after = 0;
            while (after + 1 < track.samples.size() && track.samples[after + 1].t <= walks_start)
                ++after;
            if (list != nullptr)
                for (const ActionSegment& s : list->actions)
                    if (s.first <= after && after <= s.last) after = s.last;
            if (after + 1 >= track.samples.size()) continue; // its last action: nothing comes after
            Block wait;
            pad(wait, track.samples[after], 2 * m, track.samples[after].t, h, params.idle);
            if (list != nullptr) {
                insert_block(track, *list, after, wait, t_off);
            } else {
                TrackActions none;
                insert_block(track, none, after, wait, t_off);
            }
        }
        // The interactions: this one δt later, every later one 2δt.
        for (std::size_t k = 0; k < out.actions.interactions.size(); ++k) {
            InteractionOccurrence& x = out.actions.interactions[k];
            if (k == index) {
                x.t0 += delta;
                x.t1 += delta;
            } else if (x.t0 >= walks_start) {
                x.t0 += t_off;
                x.t1 += t_off;
            }
        }
        busy_until = out.actions.interactions[index].t1 + delta;
        out.placed.push_back(std::move(placed));
    }
    for (PlacedInteraction& p : out.placed) {
        p.t0 = out.actions.interactions[p.index].t0;
        p.t1 = out.actions.interactions[p.index].t1;
    }
    validate_actions(out.actions, out.take, "the placed action list");
    return out;
}

} // namespace smd::story
