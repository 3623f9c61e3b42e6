#pragma once
// Method 2 of thesis §6.2.2, "adapting independent animations": two characters of a rendered scene,
// each playing its own role's clip, are edited so that a joint of one touches a joint of the other at
// the contact's time. Per moving character, the contact joint's world trajectory over its role's
// segment is deformed as-rigidly-as-possible to pass through the target at the contact frame
// (deform_to_contacts, eq. 6.4–6.7), then followed frame by frame by inverse kinematics (FABRIK on
// the chain of the joint's ancestors, apply_chain_positions), so the edit is local to the segment,
// smooth, and exact at the contact.
//
// Decisions (§6.2.2 is silent on them, docs/decisions.md#622-interaction-transfer):
// - The target lies on the segment between the two joints at the contact frame (linked constraints:
//   λ = 0.5 their mean, λ = 0 or 1 the one joint the other reaches). When a character cannot reach
//   it with its longest chain, λ moves in steps of `lambda_step` towards the character that cannot,
//   nearest the asked λ first, until both can.
// - The chain: the joint and its ancestors up to the shortest one whose root is within
//   `reach_margin` of its length from the target and whose joint moves by at most `spread` of that
//   length (so a lean is spread over the spine instead of cranking one joint), never the skeleton's
//   root (it carries the root motion: rotating it would lift the feet), at least two bones.

#include <smd/animation/clip.hpp>
#include <smd/animation/contact_deform.hpp>
#include <smd/animation/skeleton.hpp>

#include <glm/mat4x4.hpp>

#include <cstddef>
#include <span>
#include <vector>

namespace smd::animation {

// One character of a rendered scene, as the adaptation edits it.
struct ContactActor {
    const Skeleton* skeleton = nullptr;
    glm::dmat4 placement{1.0}; // world matrix of the skeleton's roots (the character's placement node)
    Clip* clip = nullptr;      // its animation: frame f at f / rate_hz output seconds
};

struct ContactEnd {
    std::size_t actor = 0; // index into the actors
    std::size_t joint = 0;
    // Output seconds the joint's chain may be edited over (its role's segment); widened to hold the
    // contact's frame with a frame to spare on each side.
    double window0 = 0.0, window1 = 0.0;
};

struct ContactRequest {
    ContactEnd a, b;
    double t = 0.0;      // output seconds
    double lambda = 0.5; // where along a → b the joints meet: 0 = where a's is, 1 = where b's is
};

struct InteractionContactParams {
    ContactDeformParams deform;
    double reach_margin = 0.97; // of a chain's length: how far from its root a target may be
    double spread = 0.5;        // of a chain's length: how far its end may be moved
    double lambda_step = 0.05;
    double ik_tolerance = 1e-4; // m
};

struct ContactOutcome {
    std::size_t frame = 0; // the contact's frame (t rounded to one)
    double t = 0.0;        // its time: frame / rate_hz
    double distance_before = 0.0, distance_after = 0.0; // m between the two joints at that frame
    double lambda = 0.5;   // where they met
    bool reachable = true; // false: some λ was out of both characters' reach; they got as close as they could
    std::size_t chain_a = 0, chain_b = 0; // joints in each mover's chain (0: it did not move)
};

// Edits the actors' clips in place. Throws smd::Error for actors without skeleton or clip, joints
// outside their skeleton, a time outside either clip, or the two ends on one actor.
ContactOutcome apply_contact(std::span<const ContactActor> actors, const ContactRequest& request,
                             const InteractionContactParams& params = {});

} // namespace smd::animation
