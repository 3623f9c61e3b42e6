// FABRIK with pole vectors, and applying a solved chain to a skeleton pose (ik.hpp).

#include <smd/animation/ik.hpp>
#include <smd/animation/pose.hpp>
#include <smd/error.hpp>

#include <catch2/catch.hpp>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include <cmath>
#include <random>
#include <vector>

using namespace smd::animation;

namespace {

std::vector<double> bone_lengths(const std::vector<glm::dvec3>& p) {
    std::vector<double> out;
    for (std::size_t i = 0; i + 1 < p.size(); ++i)
        out.push_back(glm::length(p[i + 1] - p[i]));
    return out;
}

double total_length(const std::vector<glm::dvec3>& p) {
    double total = 0.0;
    for (const double l : bone_lengths(p))
        total += l;
    return total;
}

glm::dvec3 random_unit(std::mt19937_64& rng) {
    std::normal_distribution<double> n(0.0, 1.0);
    for (;;) {
        const glm::dvec3 v(n(rng), n(rng), n(rng));
        if (glm::length(v) > 1e-6) return glm::normalize(v);
    }
}

// A random chain of `joints` joints with bone lengths in [0.1, 0.6], starting at `root`.
std::vector<glm::dvec3> random_chain(std::mt19937_64& rng, std::size_t joints, glm::dvec3 root = glm::dvec3(0.0)) {
    std::uniform_real_distribution<double> length(0.1, 0.6);
    std::vector<glm::dvec3> p{root};
    for (std::size_t i = 1; i < joints; ++i)
        p.push_back(p.back() + random_unit(rng) * length(rng));
    return p;
}

bool all_finite(const std::vector<glm::dvec3>& p) {
    for (const glm::dvec3& v : p)
        if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) return false;
    return true;
}

void check_lengths(const std::vector<glm::dvec3>& before, const std::vector<glm::dvec3>& after) {
    const std::vector<double> a = bone_lengths(before);
    const std::vector<double> b = bone_lengths(after);
    REQUIRE(a.size() == b.size());
    for (std::size_t i = 0; i < a.size(); ++i)
        CHECK(std::abs(a[i] - b[i]) < 1e-9);
}

// Signed distance of p from the plane through (a, b, c) and which side of the a–b axis it is on
// relative to c (> 0: same side as c).
struct PlaneSide {
    double distance;
    double side;
};
PlaneSide plane_side(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c, const glm::dvec3& p) {
    const glm::dvec3 axis = glm::normalize(b - a);
    const glm::dvec3 normal = glm::normalize(glm::cross(b - a, c - a));
    const auto perp = [&](const glm::dvec3& v) { return v - glm::dot(v, axis) * axis; };
    return {glm::dot(p - a, normal), glm::dot(perp(p - a), perp(c - a))};
}

// A leg: hips (root) → UpLeg → Leg → Foot → Toe, rest pose straight down with a slight knee bend,
// a non-trivial rest rotation on the upper leg and a uniform scale on the hips.
Skeleton leg_skeleton() {
    Skeleton s;
    s.name = "leg";
    Joint hips{"Hips", -1, {}, glm::dmat4(1.0)};
    hips.rest.translation = {0.0, 1.0, 0.0};
    hips.rest.scale = glm::dvec3(1.5);
    s.joints.push_back(hips);
    Joint up{"LeftUpLeg", 0, {}, glm::dmat4(1.0)};
    up.rest.translation = {0.1, -0.05, 0.0};
    up.rest.rotation = glm::angleAxis(0.3, glm::normalize(glm::dvec3(0.2, 1.0, 0.1)));
    s.joints.push_back(up);
    Joint leg{"LeftLeg", 1, {}, glm::dmat4(1.0)};
    leg.rest.translation = {0.0, -0.42, 0.01};
    leg.rest.rotation = glm::angleAxis(-0.05, glm::dvec3(1, 0, 0));
    s.joints.push_back(leg);
    Joint foot{"LeftFoot", 2, {}, glm::dmat4(1.0)};
    foot.rest.translation = {0.0, -0.40, 0.0};
    foot.rest.rotation = glm::angleAxis(0.2, glm::dvec3(0, 0, 1));
    s.joints.push_back(foot);
    Joint toe{"LeftToeBase", 3, {}, glm::dmat4(1.0)};
    toe.rest.translation = {0.0, -0.05, 0.12};
    s.joints.push_back(toe);
    return s;
}

std::vector<glm::dmat4> fk_at(const Skeleton& skeleton, const std::vector<Transform>& pose, const glm::dmat4& root) {
    std::vector<glm::dmat4> world(skeleton.size());
    forward_kinematics(skeleton, pose, world, root);
    return world;
}

glm::dvec3 position(const std::vector<glm::dmat4>& world, std::size_t joint) { return glm::dvec3(world[joint][3]); }

glm::dquat world_rotation(const std::vector<glm::dmat4>& world, std::size_t joint) {
    return from_matrix(world[joint]).rotation;
}

} // namespace

TEST_CASE("FABRIK reaches reachable targets and keeps bone lengths", "[ik]") {
    std::mt19937_64 rng(20110101);
    std::uniform_int_distribution<std::size_t> joint_count(3, 8);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    FabrikOptions options;
    options.max_iterations = 1000; // targets near the root of a folded chain converge slowly
    const int trials = 300;
    int converged = 0;
    for (int trial = 0; trial < trials; ++trial) {
        const std::vector<glm::dvec3> before = random_chain(rng, joint_count(rng), glm::dvec3(0.3, -0.2, 1.0));
        // Targets up to 95% of the reach (a chain can always reach them when its longest bone is
        // shorter than the sum of the others; otherwise only an annulus is reachable).
        const std::vector<double> lengths = bone_lengths(before);
        const double longest = *std::max_element(lengths.begin(), lengths.end());
        const double total = total_length(before);
        const double inner = std::max(0.0, 2.0 * longest - total);
        const double radius = inner + (0.95 * total - inner) * unit(rng);
        const glm::dvec3 target = before[0] + random_unit(rng) * radius;
        std::vector<glm::dvec3> p = before;
        const IkResult result = solve_fabrik(p, target, options);
        CHECK(result.reachable);
        CHECK(p[0] == before[0]);
        CHECK(glm::length(p.back() - target) < 1e-4);
        CHECK(result.error == Approx(glm::length(p.back() - target)).margin(1e-12));
        check_lengths(before, p);
        if (result.converged) ++converged;
    }
    CHECK(converged == trials);

    SECTION("a single bone reaches the points at its length") {
        std::vector<glm::dvec3> p{{0, 0, 0}, {0, 0.5, 0}};
        const IkResult result = solve_fabrik(p, {0.3, 0.0, 0.4}, options);
        CHECK(result.converged);
        CHECK(glm::length(p[1] - glm::dvec3(0.3, 0.0, 0.4)) < 1e-12);
    }
}

TEST_CASE("FABRIK converges for limbs with the default options", "[ik]") {
    // Two-bone limbs moved by what the operators ask of them (a foot raised or shifted by up to
    // 15 cm): the default tolerance and iteration budget suffice.
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    int tried = 0;
    while (tried < 200) {
        const std::vector<glm::dvec3> before = random_chain(rng, 3);
        const std::vector<double> l = bone_lengths(before);
        const glm::dvec3 target = before[2] + 0.15 * glm::dvec3(unit(rng), unit(rng), unit(rng));
        const double distance = glm::length(target - before[0]);
        if (distance > 0.98 * (l[0] + l[1]) || distance < std::abs(l[0] - l[1]) + 0.1) continue;
        ++tried;
        std::vector<glm::dvec3> p = before;
        const IkResult result = solve_fabrik(p, target, FabrikOptions{});
        CHECK(result.converged);
        CHECK(result.error <= FabrikOptions{}.tolerance);
        check_lengths(before, p);
    }
}

TEST_CASE("a nearly straight leg lifted by millimetres converges at once", "[ik]") {
    // Near full extension plain FABRIK needs hundreds of passes per millimetre; the two-bone fold of
    // the initial guess solves it exactly, with or without a pole, on the knee's side.
    for (const double knee_offset : {0.0, 0.0005, 0.002, 0.02}) {
        for (const double lift : {0.0001, 0.001, 0.01, 0.1}) {
            for (const bool with_pole : {true, false}) {
                if (!with_pole && knee_offset == 0.0) continue; // no side to bend to
                INFO("knee offset " << knee_offset << ", lift " << lift << ", pole " << with_pole);
                std::vector<glm::dvec3> p{{0, 1, 0}, {0, 0.55, knee_offset}, {0, 0.1, 0}};
                const std::vector<glm::dvec3> before = p;
                FabrikOptions options;
                if (with_pole) options.pole = glm::dvec3(0, 0.5, 1);
                const IkResult result = solve_fabrik(p, {0, 0.1 + lift, 0.0}, options);
                CHECK(result.converged);
                CHECK(result.iterations <= 1);
                check_lengths(before, p);
                CHECK(p[1].z > knee_offset);
                CHECK(std::abs(p[1].x) < 1e-12);
            }
        }
    }
}

TEST_CASE("an unreachable target straightens the chain towards it", "[ik]") {
    std::mt19937_64 rng(42);
    for (int trial = 0; trial < 50; ++trial) {
        const std::vector<glm::dvec3> before = random_chain(rng, 2 + static_cast<std::size_t>(trial % 5));
        const double total = total_length(before);
        const glm::dvec3 direction = random_unit(rng);
        const glm::dvec3 target = before[0] + direction * (total * 1.5 + 0.1);
        std::vector<glm::dvec3> p = before;
        const IkResult result = solve_fabrik(p, target, FabrikOptions{});
        CHECK_FALSE(result.reachable);
        CHECK_FALSE(result.converged);
        check_lengths(before, p);
        // Every joint on the ray from the root towards the target, the effector at full reach.
        for (std::size_t i = 1; i < p.size(); ++i) {
            const glm::dvec3 offset = p[i] - p[0];
            CHECK(glm::length(glm::cross(offset, direction)) < 1e-9);
            CHECK(glm::dot(offset, direction) > 0.0);
        }
        CHECK(glm::length(p.back() - p[0]) == Approx(total).epsilon(1e-12));
        CHECK(result.error == Approx(glm::length(target - before[0]) - total).epsilon(1e-9));
    }
}

TEST_CASE("a pole puts the middle joint in the plane of root, effector and pole, on its side", "[ik]") {
    std::mt19937_64 rng(1234);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    FabrikOptions options;
    options.max_iterations = 1000;
    for (int trial = 0; trial < 100; ++trial) {
        const std::vector<glm::dvec3> before = random_chain(rng, 3);
        const std::vector<double> l = bone_lengths(before);
        const double inner = std::abs(l[0] - l[1]);
        const double radius = inner + 0.05 + (0.9 * (l[0] + l[1]) - inner - 0.05) * unit(rng);
        const glm::dvec3 target = before[0] + random_unit(rng) * radius;
        options.pole = before[0] + random_unit(rng) * 2.0;
        std::vector<glm::dvec3> p = before;
        const IkResult result = solve_fabrik(p, target, options);
        CHECK(result.converged);
        check_lengths(before, p);
        const PlaneSide s = plane_side(p[0], p[2], *options.pole, p[1]);
        CHECK(std::abs(s.distance) < 1e-9);
        CHECK(s.side > 0.0);
    }

    SECTION("a straight leg bends its knee towards the pole") {
        // Hip above a straight leg, target straight up from the foot: FABRIK alone cannot leave the
        // line; the pole decides the side.
        std::vector<glm::dvec3> p{{0, 1, 0}, {0, 0.55, 0}, {0, 0.1, 0}};
        const std::vector<glm::dvec3> before = p;
        options.pole = glm::dvec3(0, 0.5, 1.0); // knee forward (+Z)
        const IkResult result = solve_fabrik(p, {0, 0.2, 0}, options);
        CHECK(result.converged);
        check_lengths(before, p);
        CHECK(p[1].z > 0.05);
        CHECK(std::abs(p[1].x) < 1e-9);
    }

    SECTION("longer chains: the mean bend lies in the pole plane") {
        for (int trial = 0; trial < 30; ++trial) {
            const std::vector<glm::dvec3> before = random_chain(rng, 5);
            const double total = total_length(before);
            const glm::dvec3 target = before[0] + random_unit(rng) * (0.3 + 0.4 * unit(rng)) * total;
            options.pole = before[0] + random_unit(rng) * 2.0;
            std::vector<glm::dvec3> p = before;
            const IkResult result = solve_fabrik(p, target, options);
            CHECK(result.converged);
            check_lengths(before, p);
            const glm::dvec3 mean = (p[1] + p[2] + p[3]) / 3.0;
            const PlaneSide s = plane_side(p[0], p[4], *options.pole, mean);
            CHECK(std::abs(s.distance) < 1e-9);
            CHECK(s.side > 0.0);
        }
    }
}

TEST_CASE("degenerate chains and targets give finite results", "[ik]") {
    FabrikOptions options;
    options.pole = glm::dvec3(0, 0, 1);

    SECTION("a single joint") {
        std::vector<glm::dvec3> p{{1, 2, 3}};
        const IkResult result = solve_fabrik(p, {1, 2, 3}, options);
        CHECK(result.converged);
        CHECK(p[0] == glm::dvec3(1, 2, 3));
        CHECK_FALSE(solve_fabrik(p, {1, 2, 4}, options).converged);
        CHECK(p[0] == glm::dvec3(1, 2, 3));
    }
    SECTION("an empty chain") {
        std::vector<glm::dvec3> p;
        CHECK_FALSE(solve_fabrik(p, {0, 0, 0}, options).converged);
    }
    SECTION("all joints at one point") {
        std::vector<glm::dvec3> p(4, glm::dvec3(0.5));
        const IkResult result = solve_fabrik(p, {0.5, 0.5, 0.5}, options);
        CHECK(result.converged);
        CHECK(all_finite(p));
        std::vector<glm::dvec3> q(4, glm::dvec3(0.5));
        const IkResult far = solve_fabrik(q, {2, 0, 0}, options);
        CHECK_FALSE(far.converged);
        CHECK(all_finite(q));
        for (const glm::dvec3& v : q)
            CHECK(v == glm::dvec3(0.5));
    }
    SECTION("zero-length bones in the middle of the chain") {
        std::vector<glm::dvec3> p{{0, 0, 0}, {0, 1, 0}, {0, 1, 0}, {0, 2, 0}, {0, 2, 0}};
        const std::vector<glm::dvec3> before = p;
        const IkResult result = solve_fabrik(p, {1, 1, 0}, options);
        CHECK(result.converged);
        CHECK(all_finite(p));
        check_lengths(before, p);
    }
    SECTION("target on the root") {
        std::vector<glm::dvec3> p{{0, 0, 0}, {0, 1, 0}, {0, 2, 0}};
        const std::vector<glm::dvec3> before = p;
        const IkResult result = solve_fabrik(p, {0, 0, 0}, options);
        CHECK(all_finite(p));
        check_lengths(before, p);
        CHECK(result.converged);
    }
    SECTION("pole on the root–effector axis is ignored") {
        std::vector<glm::dvec3> p{{0, 0, 0}, {0.3, 0.5, 0}, {0, 1, 0}};
        options.pole = glm::dvec3(0, 3, 0);
        const IkResult result = solve_fabrik(p, {0, 0.9, 0}, options);
        CHECK(result.converged);
        CHECK(all_finite(p));
    }
    SECTION("non-finite input leaves the chain unchanged") {
        std::vector<glm::dvec3> p{{0, 0, 0}, {0, 1, 0}};
        const std::vector<glm::dvec3> before = p;
        CHECK_FALSE(solve_fabrik(p, {std::nan(""), 0, 0}, options).converged);
        CHECK(p == before);
        options.pole = glm::dvec3(INFINITY, 0, 0);
        CHECK_FALSE(solve_fabrik(p, {0, 0.5, 0.5}, options).converged);
        CHECK(p == before);
    }
}

TEST_CASE("applying a solved chain to a pose reproduces it through FK", "[ik]") {
    const Skeleton skeleton = leg_skeleton();
    const std::vector<std::size_t> chain{1, 2, 3};
    const glm::dmat4 placement =
        to_matrix(Transform{{2.0, 0.0, -1.0}, glm::angleAxis(0.7, glm::dvec3(0, 1, 0)), {1, 1, 1}});
    std::mt19937_64 rng(99);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    for (int trial = 0; trial < 50; ++trial) {
        std::vector<Transform> pose = rest_pose(skeleton);
        const std::vector<glm::dmat4> world_before = [&] {
            std::vector<glm::dmat4> w(skeleton.size());
            forward_kinematics(skeleton, pose, w, placement);
            return w;
        }();
        std::vector<glm::dvec3> p;
        for (const std::size_t j : chain)
            p.push_back(position(world_before, j));
        const glm::dvec3 target =
            p.back() + glm::dvec3(0.3 * unit(rng), 0.15 + 0.3 * std::abs(unit(rng)), 0.3 * unit(rng));
        FabrikOptions options;
        options.pole = p[1] + glm::dvec3(placement * glm::dvec4(0, 0, 1, 0));
        const IkResult result = solve_fabrik(p, target, options);
        REQUIRE(result.converged);

        const bool keep = trial % 2 == 0;
        apply_chain_positions(skeleton, pose, chain, p, keep, placement);
        std::vector<glm::dmat4> world(skeleton.size());
        forward_kinematics(skeleton, pose, world, placement);
        for (std::size_t k = 0; k < chain.size(); ++k)
            CHECK(glm::length(position(world, chain[k]) - p[k]) < 1e-6);
        // Only chain rotations changed; translations and scales are the rest ones.
        for (std::size_t j = 0; j < skeleton.size(); ++j) {
            CHECK(pose[j].translation == skeleton.joints[j].rest.translation);
            CHECK(pose[j].scale == skeleton.joints[j].rest.scale);
            CHECK(glm::length(pose[j].rotation) == Approx(1.0));
        }
        if (keep) {
            const glm::dquat before = world_rotation(world_before, 3);
            const glm::dquat after = world_rotation(world, 3);
            CHECK(std::abs(glm::dot(before, after)) == Approx(1.0).margin(1e-12));
            // The toe keeps its offset from the foot (the foot stays flat).
            CHECK(glm::length((position(world, 4) - position(world, 3)) -
                              (position(world_before, 4) - position(world_before, 3))) < 1e-9);
        }
    }
}

TEST_CASE("solve_chain_ik moves the foot to the target and keeps it flat", "[ik]") {
    const Skeleton skeleton = leg_skeleton();
    const std::vector<std::size_t> chain{1, 2, 3};
    std::vector<Transform> pose = rest_pose(skeleton);
    const std::vector<glm::dmat4> before = forward_kinematics(skeleton, pose);
    // Thesis §5.4.2: the contact target keeps the new horizontal position and the old height; here
    // the foot is raised by 12 cm and moved forward.
    const glm::dvec3 target = position(before, 3) + glm::dvec3(0.0, 0.12, 0.08);
    ChainIkOptions options;
    options.fabrik.pole = position(before, 2) + glm::dvec3(0, 0, 1);
    const IkResult result = solve_chain_ik(skeleton, pose, chain, target, options);
    CHECK(result.converged);
    const std::vector<glm::dmat4> after = forward_kinematics(skeleton, pose);
    CHECK(glm::length(position(after, 3) - target) < 1e-5);
    CHECK(position(after, 1) == position(before, 1));
    CHECK(std::abs(glm::dot(world_rotation(before, 3), world_rotation(after, 3))) == Approx(1.0).margin(1e-12));
    CHECK(position(after, 2).z > position(before, 2).z); // knee went forward, towards the pole
    CHECK(glm::length(position(after, 2) - position(after, 1)) ==
          Approx(glm::length(position(before, 2) - position(before, 1))).epsilon(1e-12));
}

TEST_CASE("an end effector fixed in the last joint's frame: the joint chain's solution, and any offset reached",
          "[ik]") {
    // {UpLeg, Leg} with the foot's place in the shin's frame as the effector solves exactly as
    // {UpLeg, Leg, Foot} does (the same FABRIK positions, the same turns), under a root placement.
    const Skeleton skeleton = leg_skeleton();
    const glm::dmat4 root = glm::translate(glm::dmat4(1.0), glm::dvec3(0.3, 0.0, -2.0)) *
                            glm::mat4_cast(glm::angleAxis(0.7, glm::dvec3(0, 1, 0)));
    std::mt19937_64 rng(21);
    std::uniform_real_distribution<double> u(-0.25, 0.25);
    for (int trial = 0; trial < 50; ++trial) {
        std::vector<Transform> joints = rest_pose(skeleton), point = joints;
        const std::vector<glm::dmat4> before = fk_at(skeleton, joints, root);
        const glm::dvec3 target = position(before, 3) + glm::dvec3(u(rng), u(rng) + 0.35, u(rng));
        FabrikOptions options;
        options.pole = position(before, 2) + glm::dvec3(root * glm::dvec4(0, 0, 1, 0));
        ChainIkOptions chain_options;
        chain_options.fabrik = options;
        const std::vector<std::size_t> leg{1, 2, 3}, shin{1, 2};
        const IkResult a = solve_chain_ik(skeleton, joints, leg, target, chain_options, root);
        const IkResult b = solve_chain_ik_to_point(skeleton, point, shin, skeleton.joints[3].rest.translation, target,
                                                   options, root);
        CHECK(a.converged);
        CHECK(b.converged);
        const std::vector<glm::dmat4> wa = fk_at(skeleton, joints, root);
        const std::vector<glm::dmat4> wb = fk_at(skeleton, point, root);
        for (std::size_t j = 0; j < 4; ++j)
            CHECK(glm::length(position(wa, j) - position(wb, j)) < 1e-12);
    }
    // A helper's place beside the shin's end (a root-level IK foot): reached, bones kept.
    const glm::dvec3 offset{0.04, -0.41, 0.03};
    for (int trial = 0; trial < 50; ++trial) {
        std::vector<Transform> pose = rest_pose(skeleton);
        const std::vector<glm::dmat4> before = fk_at(skeleton, pose, root);
        const glm::dvec3 end = glm::dvec3(before[2] * glm::dvec4(offset, 1.0));
        const glm::dvec3 target = end + glm::dvec3(u(rng), u(rng) + 0.35, u(rng));
        const IkResult r = solve_chain_ik_to_point(skeleton, pose, std::vector<std::size_t>{1, 2}, offset, target, {}, root);
        INFO("trial " << trial);
        CHECK(r.converged);
        const std::vector<glm::dmat4> after = fk_at(skeleton, pose, root);
        CHECK(glm::length(glm::dvec3(after[2] * glm::dvec4(offset, 1.0)) - target) < 1e-5);
        CHECK(position(after, 1) == position(before, 1));
        CHECK(glm::length(position(after, 2) - position(after, 1)) ==
              Approx(glm::length(position(before, 2) - position(before, 1))).epsilon(1e-12));
    }
    // An empty chain does nothing; a chain that is not a path is rejected.
    std::vector<Transform> pose = rest_pose(skeleton);
    CHECK_FALSE(solve_chain_ik_to_point(skeleton, pose, std::vector<std::size_t>{}, offset, {}, {}).converged);
    CHECK_THROWS_AS(solve_chain_ik_to_point(skeleton, pose, std::vector<std::size_t>{2, 1}, offset, {}, {}), smd::Error);
}

TEST_CASE("chains that are not ancestor paths are rejected", "[ik]") {
    const Skeleton skeleton = leg_skeleton();
    std::vector<Transform> pose = rest_pose(skeleton);
    const std::vector<glm::dvec3> p(3, glm::dvec3(0.0));
    const std::vector<std::size_t> reversed{3, 2, 1};
    CHECK_THROWS_AS(apply_chain_positions(skeleton, pose, reversed, p, false), smd::Error);
    const std::vector<std::size_t> outside{1, 2, 9};
    CHECK_THROWS_AS(apply_chain_positions(skeleton, pose, outside, p, false), smd::Error);
    const std::vector<std::size_t> skipping{1, 3}; // ancestors need not be parents
    const std::vector<glm::dvec3> two{glm::dvec3(0.0), glm::dvec3(0.0)};
    CHECK_NOTHROW(apply_chain_positions(skeleton, pose, skipping, two, false));
    const std::vector<std::size_t> chain{1, 2, 3};
    CHECK_THROWS_WITH(apply_chain_positions(skeleton, pose, chain, two, false), Catch::Contains("2 positions"));
    std::vector<Transform> short_pose(2);
    CHECK_THROWS_AS(solve_chain_ik(skeleton, short_pose, chain, glm::dvec3(0.0), ChainIkOptions{}), smd::Error);
}
