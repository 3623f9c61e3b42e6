// apply_contact: thesis §6.2.2 method 2 — a contact between two characters' joints held by deforming
// each mover's joint trajectory (deform_to_contacts) and following it by IK.
#include <smd/animation/interaction_contacts.hpp>

#include "operators_internal.hpp"

#include <smd/animation/ik.hpp>
#include <smd/animation/pose.hpp>
#include <smd/error.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

namespace smd::animation {

namespace {

// A chain to move one joint: its ancestors (never the skeleton's root) and the joint, root first.
struct Chain {
    std::vector<std::size_t> joints;
    double reach = 0.0;   // its length at the contact frame
    double excess = 0.0;  // how far the target is beyond reach_margin × reach from its root (≤ 0: reachable)
};

std::vector<glm::dvec3> world_positions(const ContactActor& actor, std::size_t frame, std::vector<glm::dmat4>& buffer) {
    buffer.resize(actor.skeleton->size());
    forward_kinematics(*actor.skeleton, actor.clip->frame(frame), buffer, actor.placement);
    std::vector<glm::dvec3> out;
    out.reserve(buffer.size());
    for (const glm::dmat4& m : buffer)
        out.emplace_back(m[3]);
    return out;
}

// The chains that can move `joint`, shortest first: 2, 3, ... bones, up to the child of the root.
std::vector<Chain> candidate_chains(const Skeleton& skeleton, std::size_t joint, std::span<const glm::dvec3> world,
                                    const glm::dvec3& target, double margin) {
    std::vector<std::size_t> ancestors; // parent first
    for (int p = skeleton.joints[joint].parent; p >= 0 && skeleton.joints[std::size_t(p)].parent >= 0;
         p = skeleton.joints[std::size_t(p)].parent)
        ancestors.push_back(std::size_t(p));
    // A leaf close to its parent (a palm on the hand: its bone shorter than half the parent's) moves
    // with the parent, which keeps its local pose while the grandparent turns them together, so the
    // short bone never folds over (a flipping wrist).
    bool leaf = true;
    for (const Joint& j : skeleton.joints)
        leaf = leaf && j.parent != static_cast<int>(joint);
    if (leaf && ancestors.size() >= 2) {
        const double own = glm::length(world[joint] - world[ancestors[0]]);
        const double parent = glm::length(world[ancestors[0]] - world[ancestors[1]]);
        if (own < 0.5 * parent) ancestors.erase(ancestors.begin());
    }
    std::vector<Chain> out;
    for (std::size_t k = std::min<std::size_t>(2, ancestors.size()); k <= ancestors.size() && k > 0; ++k) {
        Chain c;
        for (std::size_t i = k; i-- > 0;)
            c.joints.push_back(ancestors[i]);
        c.joints.push_back(joint);
        for (std::size_t i = 0; i + 1 < c.joints.size(); ++i)
            c.reach += glm::length(world[c.joints[i + 1]] - world[c.joints[i]]);
        c.excess = glm::length(target - world[c.joints.front()]) - margin * c.reach;
        out.push_back(std::move(c));
    }
    return out;
}

struct Mover {
    std::size_t actor = 0;
    std::size_t joint = 0;
    double window0 = 0.0, window1 = 0.0;
    std::vector<glm::dvec3> world; // every joint at the contact frame
};

// How far `target` is out of the mover's reach (≤ 0: within), by its longest chain.
double excess(const Mover& m, const ContactActor& actor, const glm::dvec3& target, double margin) {
    const std::vector<Chain> chains = candidate_chains(*actor.skeleton, m.joint, m.world, target, margin);
    if (chains.empty()) return glm::length(target - m.world[m.joint]); // nothing can move it
    return chains.back().excess;
}

// Moves the mover's joint through `target` at `frame`; returns the chain's joint count.
std::size_t move_joint(const ContactActor& actor, const Mover& m, std::size_t frame, const glm::dvec3& target,
                       const InteractionContactParams& params) {
    const std::vector<Chain> chains =
        candidate_chains(*actor.skeleton, m.joint, m.world, target, params.reach_margin);
    if (chains.empty()) return 0;
    const double move = glm::length(target - m.world[m.joint]);
    const Chain* chain = &chains.back();
    for (const Chain& c : chains)
        if (c.excess <= 0.0 && move <= params.spread * c.reach) {
            chain = &c;
            break;
        }
    const std::size_t frames = actor.clip->frame_count();
    const double rate = actor.clip->rate_hz;
    auto to_frame = [&](double t) {
        return std::size_t(std::clamp(std::llround(t * rate), 0LL, static_cast<long long>(frames - 1)));
    };
    const std::size_t f0 = std::min(to_frame(m.window0), frame - 1);
    const std::size_t f1 = std::max(to_frame(m.window1), frame + 1);
    // The joint's path over the window, deformed to pass through the target (eq. 6.4–6.7).
    std::vector<glm::dmat4> buffer;
    std::vector<glm::dvec3> path;
    for (std::size_t f = f0; f <= f1; ++f)
        path.push_back(world_positions(actor, f, buffer)[m.joint]);
    const ContactTarget goal{frame - f0, target};
    ContactDeformResult deformed = deform_to_contacts(path, std::span<const ContactTarget>(&goal, 1), params.deform);
    // The edit eases in and out: its displacement ramps up smoothly (smoothstep) over the first and
    // last quarter of the window (never past the contact), so the clip leaves and rejoins its own
    // motion without a change of speed at the anchors.
    const double ramp = std::max(1.0, 0.25 * double(f1 - f0));
    for (std::size_t f = f0; f <= f1; ++f) {
        const double in = std::min(1.0, double(f - f0) / std::min(ramp, std::max(1.0, double(frame - f0))));
        const double out = std::min(1.0, double(f1 - f) / std::min(ramp, std::max(1.0, double(f1 - frame))));
        deformed.points[f - f0] =
            path[f - f0] + detail::smoothstep(std::min(in, out)) * (deformed.points[f - f0] - path[f - f0]);
    }
    // Exact at the contact: what the deformation left (within its tolerance) is added back as a
    // smooth bump, 1 at the contact and 0 at the window's ends, so the path keeps no kink.
    const glm::dvec3 left = target - deformed.points[frame - f0];
    for (std::size_t f = f0; f <= f1; ++f) {
        const double span = f <= frame ? double(frame - f0) : double(f1 - frame);
        const double u = span > 0.0 ? (f <= frame ? double(frame - f) : double(f - frame)) / span : 0.0;
        deformed.points[f - f0] += 0.5 * (1.0 + std::cos(3.14159265358979323846 * u)) * left;
    }
    ChainIkOptions ik;
    ik.fabrik.tolerance = params.ik_tolerance;
    ik.keep_end_orientation = false;
    // Each frame bends the chain on the side the clip bends it there (its middle joint as the pole),
    // so the solution follows the clip instead of flipping between FABRIK's configurations.
    const std::size_t middle = chain->joints[(chain->joints.size() - 1) / 2];
    for (std::size_t f = f0 + 1; f < f1; ++f) { // the window's ends stay as they were (anchored)
        ik.fabrik.pole = world_positions(actor, f, buffer)[middle];
        solve_chain_ik(*actor.skeleton, actor.clip->frame(f), chain->joints, deformed.points[f - f0], ik,
                       actor.placement);
    }
    return chain->joints.size();
}

void check_end(std::span<const ContactActor> actors, const ContactEnd& end, const char* which) {
    if (end.actor >= actors.size())
        throw Error(std::string("contact end ") + which + ": no character " + std::to_string(end.actor));
    const ContactActor& a = actors[end.actor];
    if (!a.skeleton || !a.clip) throw Error(std::string("contact end ") + which + ": a character without clip");
    if (end.joint >= a.skeleton->size() || a.clip->joint_count() != a.skeleton->size())
        throw Error(std::string("contact end ") + which + ": joint " + std::to_string(end.joint) +
                    " is not in the character's skeleton");
    if (a.clip->frame_count() < 3 || !(a.clip->rate_hz > 0.0))
        throw Error(std::string("contact end ") + which + ": the clip has fewer than 3 frames");
    if (!std::isfinite(end.window0) || !std::isfinite(end.window1))
        throw Error(std::string("contact end ") + which + ": a window that is not finite");
}

} // namespace

ContactOutcome apply_contact(std::span<const ContactActor> actors, const ContactRequest& request,
                             const InteractionContactParams& params) {
    check_end(actors, request.a, "a");
    check_end(actors, request.b, "b");
    if (request.a.actor == request.b.actor) throw Error("a contact joins two different characters");
    const ContactActor& A = actors[request.a.actor];
    const ContactActor& B = actors[request.b.actor];
    if (A.clip->rate_hz != B.clip->rate_hz || A.clip->frame_count() != B.clip->frame_count())
        throw Error("the characters of a contact play clips of different rates or lengths");
    const double rate = A.clip->rate_hz;
    const std::size_t frames = A.clip->frame_count();
    if (!std::isfinite(request.t) || request.t < -0.5 / rate || request.t > (double(frames) - 0.5) / rate)
        throw Error("contact time " + std::to_string(request.t) + " s is outside the scene (0–" +
                    std::to_string(double(frames - 1) / rate) + " s)");
    ContactOutcome out;
    // A frame to spare on each side, for the deformation's anchors.
    out.frame = std::clamp<std::size_t>(std::size_t(std::llround(std::max(0.0, request.t) * rate)), 1, frames - 2);
    out.t = double(out.frame) / rate;

    std::vector<glm::dmat4> buffer;
    Mover a{request.a.actor, request.a.joint, request.a.window0, request.a.window1, world_positions(A, out.frame, buffer)};
    Mover b{request.b.actor, request.b.joint, request.b.window0, request.b.window1, world_positions(B, out.frame, buffer)};
    const glm::dvec3 pa = a.world[a.joint], pb = b.world[b.joint];
    out.distance_before = glm::length(pb - pa);

    // λ nearest the asked one at which both can reach the target.
    const double lambda0 = std::clamp(request.lambda, 0.0, 1.0);
    const double step = params.lambda_step > 0.0 ? params.lambda_step : 0.05;
    std::vector<double> grid{lambda0};
    const auto steps = static_cast<std::size_t>(std::ceil(1.0 / step - 1e-9));
    for (std::size_t k = 0; k <= steps; ++k)
        grid.push_back(std::min(double(k) * step, 1.0));
    std::stable_sort(grid.begin(), grid.end(),
                     [&](double x, double y) { return std::abs(x - lambda0) < std::abs(y - lambda0); });
    constexpr double still = 1e-9;
    auto worst = [&](double l) {
        const glm::dvec3 target = pa + l * (pb - pa);
        double w = -std::numeric_limits<double>::infinity();
        if (l > still) w = std::max(w, excess(a, A, target, params.reach_margin));
        if (l < 1.0 - still) w = std::max(w, excess(b, B, target, params.reach_margin));
        return w;
    };
    std::optional<double> chosen;
    double best = std::numeric_limits<double>::infinity(), best_lambda = lambda0;
    for (const double l : grid) {
        const double w = worst(l);
        if (w <= 0.0) {
            chosen = l;
            break;
        }
        if (w < best) {
            best = w;
            best_lambda = l;
        }
    }
    out.reachable = chosen.has_value();
    out.lambda = chosen.value_or(best_lambda);
    const glm::dvec3 target = pa + out.lambda * (pb - pa);
    if (out.lambda > still) out.chain_a = move_joint(A, a, out.frame, target, params);
    if (out.lambda < 1.0 - still) out.chain_b = move_joint(B, b, out.frame, target, params);
    out.distance_after = glm::length(world_positions(B, out.frame, buffer)[b.joint] -
                                     world_positions(A, out.frame, buffer)[a.joint]);
    return out;
}

} // namespace smd::animation
