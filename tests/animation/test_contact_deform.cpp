// Contact-preserving trajectory deformation (thesis §6.2.2, eq. 6.4–6.7): a slap's hand path bent
// through a cheek it misses, as rigidly as possible — the contact reached, the ends anchored, the
// shape's (α, β) kept away from the contact, rigid motions commuting with the edit — and Gauss–Newton
// against the thesis's fixed-step descent on the same problem.
#include <smd/animation/contact_deform.hpp>
#include <smd/error.hpp>

#include <catch2/catch.hpp>

#include <glm/gtc/quaternion.hpp>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

using namespace smd::animation;

namespace {

// A hand's swing: an arc of radius 0.6 m in a tilted plane, 61 frames.
std::vector<glm::dvec3> swing() {
    std::vector<glm::dvec3> p;
    for (int i = 0; i <= 60; ++i) {
        const double a = -1.2 + 2.4 * i / 60.0;
        p.emplace_back(0.6 * std::sin(a), 1.4 + 0.1 * std::sin(2.0 * a), 0.6 * std::cos(a) - 0.3);
    }
    return p;
}

double second_difference(const std::vector<glm::dvec3>& p) {
    double worst = 0.0;
    for (std::size_t i = 1; i + 1 < p.size(); ++i)
        worst = std::max(worst, glm::length(p[i + 1] - 2.0 * p[i] + p[i - 1]));
    return worst;
}

} // namespace

TEST_CASE("contact deformation: nothing to do leaves the trajectory as it is", "[contact]") {
    const std::vector<glm::dvec3> p = swing();
    const std::vector<ContactTarget> on_path = {{30, p[30]}};
    const ContactDeformResult r = deform_to_contacts(p, on_path);
    CHECK(r.initial_cost < 1e-18);
    for (std::size_t i = 0; i < p.size(); ++i)
        CHECK(glm::length(r.points[i] - p[i]) < 1e-9);
}

TEST_CASE("contact deformation: the hand reaches a cheek 8 cm off its path, the ends stay", "[contact]") {
    const std::vector<glm::dvec3> p = swing();
    const glm::dvec3 cheek = p[36] + glm::dvec3(0.03, 0.05, 0.06);
    ContactDeformParams params;
    params.gamma = 1e4;
    params.anchor = 1e4;
    const ContactDeformResult r = deform_to_contacts(p, std::vector<ContactTarget>{{36, cheek}}, params);
    INFO("iterations " << r.iterations << ", cost " << r.initial_cost << " -> " << r.cost);
    CHECK(r.contact_error < 0.002);
    CHECK(glm::length(r.points.front() - p.front()) < 0.002);
    CHECK(glm::length(r.points.back() - p.back()) < 0.002);
    CHECK(r.cost < 1e-2 * r.initial_cost);
    CHECK(r.iterations < 30);
    // The pull bends the path at the contact, not elsewhere: its sharpest bend is a fraction of the
    // offset, and far from the contact the shape is the swing's.
    CHECK(second_difference(r.points) < 0.25 * glm::length(cheek - p[36]));
    for (std::size_t i = 1; i + 1 < 12; ++i)
        CHECK(glm::length((r.points[i + 1] - 2.0 * r.points[i] + r.points[i - 1]) - (p[i + 1] - 2.0 * p[i] + p[i - 1])) <
              1e-3);
    // Every point moves less than the contact's own offset (the edit spreads, it does not overshoot).
    for (std::size_t i = 0; i < p.size(); ++i)
        CHECK(glm::length(r.points[i] - p[i]) < glm::length(cheek - p[36]) + 0.01);
}

TEST_CASE("contact deformation commutes with rigid motions of the scene", "[contact]") {
    const std::vector<glm::dvec3> p = swing();
    const glm::dvec3 cheek = p[20] + glm::dvec3(-0.04, 0.03, 0.05);
    const glm::dquat q = glm::angleAxis(0.7, glm::normalize(glm::dvec3(0.3, 1.0, -0.2)));
    const glm::dvec3 shift(2.0, -0.5, 1.0);
    std::vector<glm::dvec3> moved;
    for (const glm::dvec3& x : p)
        moved.push_back(q * x + shift);
    const std::vector<ContactTarget> target = {{20, cheek}}, moved_target = {{20, q * cheek + shift}};
    const ContactDeformResult a = deform_to_contacts(p, target);
    const ContactDeformResult b = deform_to_contacts(moved, moved_target);
    // The cost is invariant: a's result moved costs, in the moved scene, exactly what it cost.
    std::vector<glm::dvec3> a_moved;
    for (const glm::dvec3& x : a.points)
        a_moved.push_back(q * x + shift);
    CHECK(contact_cost(moved, a_moved, moved_target, ContactDeformParams{}) == Approx(a.cost).epsilon(1e-6));
    // And the solver finds the same edit there, to the tolerance it stops at (the valley of equal
    // (α, β) is flat: a few millimetres along it cost almost nothing).
    CHECK(b.cost == Approx(a.cost).epsilon(0.05));
    CHECK(b.contact_error < 0.005);
    for (std::size_t i = 0; i < p.size(); ++i)
        CHECK(glm::length(b.points[i] - a_moved[i]) < 0.005);
}

TEST_CASE("contact deformation: Gauss-Newton against the thesis's gradient descent", "[contact]") {
    const std::vector<glm::dvec3> p = swing();
    const std::vector<ContactTarget> contact = {{36, p[36] + glm::dvec3(0.03, 0.05, 0.06)}};
    ContactDeformParams params; // γ = anchor = 100
    const ContactDeformResult gn = deform_to_contacts(p, contact, params);
    // The descent at its largest stable step, given 50 times more iterations.
    params.max_iterations = 2000;
    params.step = 0.002;
    const ContactDeformResult gd = deform_to_contacts_descent(p, contact, params);
    INFO("Gauss-Newton: " << gn.iterations << " iterations, cost " << gn.cost << ", contact " << gn.contact_error
                          << " m; descent: " << gd.iterations << " iterations, cost " << gd.cost << ", contact "
                          << gd.contact_error << " m");
    CHECK(gn.cost <= gd.cost * 1.0001);
    CHECK(gd.cost < gd.initial_cost); // the descent does go down, slowly
    CHECK(gn.iterations * 20 < gd.iterations);
    // Both minimize the same cost: contact_cost agrees with what they report.
    CHECK(contact_cost(p, gn.points, contact, ContactDeformParams{}) == Approx(gn.cost).epsilon(1e-9));
}

TEST_CASE("contact deformation refuses what it cannot do; linked targets", "[contact]") {
    const std::vector<glm::dvec3> p = swing();
    CHECK_THROWS_AS(deform_to_contacts(std::vector<glm::dvec3>(p.begin(), p.begin() + 2), {}), smd::Error);
    CHECK_THROWS_AS(deform_to_contacts(p, std::vector<ContactTarget>{{61, p[0]}}), smd::Error);
    std::vector<glm::dvec3> bad = p;
    bad[5].x = std::nan("");
    CHECK_THROWS_AS(deform_to_contacts(bad, {}), smd::Error);
    const std::vector<glm::dvec3> targets = {{0, 0, 0}, {1, 2, 3}, {2, 4, 0}};
    CHECK(linked_target(targets, LinkPolicy::mean) == glm::dvec3(1, 2, 1));
    CHECK(linked_target(targets, LinkPolicy::first) == glm::dvec3(0, 0, 0));
    CHECK_THROWS_AS(linked_target({}, LinkPolicy::mean), smd::Error);
}
