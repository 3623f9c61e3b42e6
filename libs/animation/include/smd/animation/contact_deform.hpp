#pragma once
// Contact-preserving trajectory deformation (thesis §6.2.2, "Adapting independent animations",
// eq. 6.4–6.7): a bone's trajectory {p_i} is bent so that it passes through contact targets at given
// frames while every interior point keeps, as far as it can, its coordinates (α_i, β_i) in the frame
// of its two neighbours — α_i = dot(p_i − p_{i−1}, A_i), β_i = ‖(p_i − p_{i−1}) × A_i‖ with
// A_i = unit(p_{i+1} − p_{i−1}) — an as-rigid-as-possible edit. The thesis minimizes
//     L = Σ_i ‖(α_i⁰, β_i⁰) − (α_i, β_i)‖² + γ Σ_c ‖p_{t_c} − target_c‖²
// by fixed-step gradient descent; here it is solved as the nonlinear least-squares problem it is, by
// damped Gauss–Newton (Levenberg–Marquardt) with a Cholesky solve of the normal
// equations (Eigen), with the descent kept for comparison (docs/benchmarks.md).
//
// Decisions (§6.2.2 is silent): (α, β) are invariant under rigid motions of the whole curve, so L alone
// lets the whole trajectory slide to the target: the first and last points are anchored (weight
// `anchor`), so the edit is local to the clip it deforms. And (α, β) do not fix a point's angle about
// its neighbours' chord, so L has a continuum of minima (each point free to swing about A_i): a
// small term μ Σ ‖p_i − p_i⁰‖² (`rest`) picks the one that moves the trajectory least, which makes the
// problem well posed (Gauss–Newton then converges in a few steps) and keeps the edit equivariant
// under rigid motions of the scene.

#include <cstddef>
#include <span>
#include <vector>

#include <glm/vec3.hpp>

namespace smd::animation {

struct ContactTarget {
    std::size_t frame = 0; // index into the trajectory
    glm::dvec3 target{0.0};
};

struct ContactDeformParams {
    double gamma = 100.0;    // γ of eq. 6.7: weight of the contact term
    double anchor = 100.0;   // weight of the first and last points staying where they were
    double rest = 0.01;      // μ: weight of every point staying where it was
    std::size_t max_iterations = 50;
    double tolerance = 1e-3; // stop when a step lowers the cost by less than this fraction
    // Gradient descent only (eq. 6.7's "p_j = p_j − ε ∇L_j"): the step ε.
    double step = 0.05;
};

struct ContactDeformResult {
    std::vector<glm::dvec3> points;
    double initial_cost = 0.0;
    double cost = 0.0;          // L at the result
    double contact_error = 0.0; // largest ‖p_{t_c} − target_c‖, m
    std::size_t iterations = 0;
};

// Eq. 6.7 at `points` (with the anchor and rest terms), for `original`'s (α, β).
double contact_cost(std::span<const glm::dvec3> original, std::span<const glm::dvec3> points,
                    std::span<const ContactTarget> targets, const ContactDeformParams& params);

// Gauss–Newton (Levenberg–Marquardt) on eq. 6.7. Throws smd::Error for fewer than 3 points, a target
// frame outside the trajectory, or non-finite input.
ContactDeformResult deform_to_contacts(std::span<const glm::dvec3> points, std::span<const ContactTarget> targets,
                                       const ContactDeformParams& params = {});

// The thesis's fixed-step gradient descent on the same cost, for comparison.
ContactDeformResult deform_to_contacts_descent(std::span<const glm::dvec3> points,
                                               std::span<const ContactTarget> targets,
                                               const ContactDeformParams& params = {});

// Linked constraints (§6.2.2): n constraints sharing one target p_j, either their mean or one of them.
enum class LinkPolicy { mean, first };
glm::dvec3 linked_target(std::span<const glm::dvec3> targets, LinkPolicy policy);

} // namespace smd::animation
