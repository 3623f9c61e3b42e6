// Bone capsules (capsule_mesh.hpp): the mesh is closed, consistently wound counter-clockwise from
// outside with outward unit normals and the volume of a capsule, rigidly skinned; capsule_gap is exact
// on hand cases and symmetric, and agrees with a brute-force sampling reference on random segments.
#include <smd/animation/capsule_mesh.hpp>
#include <smd/animation/pose.hpp>
#include <smd/error.hpp>

#include <catch2/catch.hpp>
#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <tuple>
#include <utility>
#include <vector>

using namespace smd::animation;

namespace {

constexpr double pi = std::numbers::pi;

double capsule_volume(double r, double length) { return pi * r * r * length + 4.0 / 3.0 * pi * r * r * r; }

double signed_volume(const SkinnedMesh& mesh) {
    double v = 0.0;
    for (std::size_t i = 0; i + 2 < mesh.indices.size(); i += 3) {
        const glm::dvec3 a(mesh.positions[mesh.indices[i]]), b(mesh.positions[mesh.indices[i + 1]]),
            c(mesh.positions[mesh.indices[i + 2]]);
        v += glm::dot(a, glm::cross(b, c)) / 6.0;
    }
    return v;
}

glm::dvec3 closest_on_segment(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b) {
    const glm::dvec3 d = b - a;
    const double dd = glm::dot(d, d);
    return dd > 0.0 ? a + d * std::clamp(glm::dot(p - a, d) / dd, 0.0, 1.0) : a;
}

// A root at `origin` turned and scaled, with one child bone of the given offset.
Skeleton one_bone(const glm::dvec3& origin, const glm::dquat& turn, const glm::dvec3& offset, double scale = 1.0) {
    Skeleton s;
    s.name = "bone";
    Joint root{"root", -1, {}, glm::dmat4(1.0)};
    root.rest.translation = origin;
    root.rest.rotation = turn;
    root.rest.scale = glm::dvec3(scale);
    Joint tip{"tip", 0, {}, glm::dmat4(1.0)};
    tip.rest.translation = offset;
    s.joints = {root, tip};
    return s;
}

// Brute force: the minimum over dense samples of p of the exact point–segment distance to q.
double sampled_gap(const WorldCapsule& p, const WorldCapsule& q, int samples) {
    double best = 1e300;
    for (int i = 0; i <= samples; ++i) {
        const glm::dvec3 x = p.a + (p.b - p.a) * (double(i) / samples);
        best = std::min(best, glm::length(x - closest_on_segment(x, q.a, q.b)));
    }
    return best - p.radius - q.radius;
}

} // namespace

TEST_CASE("capsules: one per bone, radius proportional to the model-space length", "[capsule]") {
    Skeleton s = one_bone({1, 2, 3}, glm::angleAxis(0.7, glm::dvec3(0, 0, 1)), {0, 50, 0}, 0.01);
    Joint twin{"twin", 0, {}, glm::dmat4(1.0)}; // zero-length bone: skipped
    s.joints.push_back(twin);
    Joint side{"side", 1, {}, glm::dmat4(1.0)};
    side.rest.translation = {30, 0, 40};
    s.joints.push_back(side);
    const std::vector<Capsule> capsules = bone_capsules(s, 0.1);
    REQUIRE(capsules.size() == 2);
    CHECK(capsules[0].joint == 0);
    CHECK(capsules[0].b == glm::dvec3(0, 50, 0));
    CHECK(capsules[0].radius == Approx(0.05)); // 50 units under a 0.01 scale = 0.5 m
    CHECK(capsules[1].joint == 1);
    CHECK(capsules[1].radius == Approx(0.05));
    CHECK_THROWS_AS(bone_capsules(s, -1.0), smd::Error);
}

TEST_CASE("capsules: the mesh is closed, wound outward, with unit outward normals and the right volume", "[capsule]") {
    const glm::dvec3 offset{0.3, -0.2, 0.5};
    const Skeleton s = one_bone({0.5, 1.0, -0.2}, glm::angleAxis(1.1, glm::normalize(glm::dvec3(1, 2, 3))), offset);
    const std::vector<glm::dvec3> joints = joint_positions(s, rest_pose(s));
    const double r = 0.08, length = glm::length(offset);
    const std::vector<Capsule> capsules{{0, glm::dvec3(0.0), offset, r}};
    for (const auto& [segments, rings, tolerance] :
         std::vector<std::tuple<int, int, double>>{{12, 4, 0.07}, {48, 16, 0.005}, {3, 1, 0.7}}) {
        INFO(segments << " segments, " << rings << " rings");
        CapsuleMeshOptions options;
        options.segments = segments;
        options.rings = rings;
        const SkinnedMesh mesh = capsule_mesh(s, capsules, options);
        REQUIRE(mesh.positions.size() == std::size_t(2 + 2 * rings * segments));
        REQUIRE(mesh.normals.size() == mesh.positions.size());
        REQUIRE(mesh.joints.size() == mesh.positions.size());
        REQUIRE(mesh.weights.size() == mesh.positions.size());
        REQUIRE(mesh.indices.size() % 3 == 0);
        for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
            const glm::dvec3 p(mesh.positions[i]), n(mesh.normals[i]);
            CHECK(glm::length(n) == Approx(1.0).margin(1e-6));
            const glm::dvec3 axis_point = closest_on_segment(p, joints[0], joints[1]);
            CHECK(glm::length(p - axis_point) == Approx(r).margin(1e-6)); // on the surface
            CHECK(glm::dot(n, p - axis_point) > 0.99 * r);                // outward
            const glm::vec4 w = mesh.weights[i];
            CHECK(w.x + w.y + w.z + w.w == Approx(1.0));
            CHECK(mesh.joints[i][0] == 0);
        }
        // Closed and consistently wound: every directed edge once, its reverse once.
        std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
        for (std::size_t t = 0; t < mesh.indices.size(); t += 3)
            for (int e = 0; e < 3; ++e)
                ++edges[{mesh.indices[t + e], mesh.indices[t + (e + 1) % 3]}];
        bool closed = true;
        for (const auto& [edge, count] : edges)
            closed = closed && count == 1 && edges.count({edge.second, edge.first}) == 1;
        CHECK(closed);
        // Counter-clockwise from outside: each face normal agrees with its vertices' normals.
        std::size_t inward = 0;
        for (std::size_t t = 0; t < mesh.indices.size(); t += 3) {
            const glm::dvec3 a(mesh.positions[mesh.indices[t]]), b(mesh.positions[mesh.indices[t + 1]]),
                c(mesh.positions[mesh.indices[t + 2]]);
            const glm::dvec3 n = glm::dvec3(mesh.normals[mesh.indices[t]]) +
                                 glm::dvec3(mesh.normals[mesh.indices[t + 1]]) +
                                 glm::dvec3(mesh.normals[mesh.indices[t + 2]]);
            if (glm::dot(glm::cross(b - a, c - a), n) <= 0.0) ++inward;
        }
        CHECK(inward == 0);
        const double volume = signed_volume(mesh);
        CHECK(volume > 0.0);
        CHECK(std::abs(volume - capsule_volume(r, length)) <= tolerance * capsule_volume(r, length));
    }
}

TEST_CASE("capsules: several bones in bind pose, indices and joints per capsule", "[capsule]") {
    Skeleton s = one_bone({0, 1, 0}, glm::dquat(1, 0, 0, 0), {0, 0.5, 0});
    Joint hand{"hand", 1, {}, glm::dmat4(1.0)};
    hand.rest.translation = {0.4, 0, 0};
    hand.rest.rotation = glm::angleAxis(0.5, glm::dvec3(0, 1, 0));
    s.joints.push_back(hand);
    Joint finger{"finger", 2, {}, glm::dmat4(1.0)};
    finger.rest.translation = {0.1, 0, 0};
    s.joints.push_back(finger);
    const std::vector<Capsule> capsules = bone_capsules(s);
    REQUIRE(capsules.size() == 3);
    CapsuleMeshOptions options;
    options.color = {1, 0, 0, 1};
    const SkinnedMesh mesh = capsule_mesh(s, capsules, options);
    CHECK(mesh.color == glm::vec4(1, 0, 0, 1));
    CHECK(mesh.name == "capsules");
    const std::size_t per = 2 + 2 * 4 * 12;
    REQUIRE(mesh.positions.size() == 3 * per);
    for (std::size_t c = 0; c < 3; ++c)
        CHECK(mesh.joints[c * per + 5][0] == capsules[c].joint);
    for (std::uint32_t i : mesh.indices)
        CHECK(i < mesh.positions.size());
    double expected = 0.0;
    for (const Capsule& c : capsules)
        expected += capsule_volume(c.radius, glm::length(c.b - c.a));
    CHECK(signed_volume(mesh) == Approx(expected).epsilon(0.07));
    // The finger capsule sits between the hand and finger joints of the rest pose (hand turned).
    const std::vector<glm::dvec3> p = joint_positions(s, rest_pose(s));
    const glm::dvec3 top(mesh.positions[2 * per]); // first vertex of capsule 2: the pole at its b end
    CHECK(glm::length(top - p[3]) == Approx(capsules[2].radius).margin(1e-6));
    CHECK_THROWS_AS(capsule_mesh(s, capsules, CapsuleMeshOptions{2, 4, {}, "bad"}), smd::Error);
    const std::vector<Capsule> outside{{9, {}, {0, 1, 0}, 0.1}};
    CHECK_THROWS_AS(capsule_mesh(s, outside), smd::Error);
}

TEST_CASE("capsules: world capsules follow the pose", "[capsule]") {
    const Skeleton s = one_bone({0, 1, 0}, glm::dquat(1, 0, 0, 0), {0, 0.5, 0});
    const std::vector<Capsule> capsules = bone_capsules(s);
    std::vector<Transform> pose = rest_pose(s);
    pose[0].rotation = glm::angleAxis(pi / 2, glm::dvec3(0, 0, 1));
    const std::vector<glm::dmat4> world = forward_kinematics(s, pose);
    const std::vector<WorldCapsule> w = world_capsules(world, capsules);
    REQUIRE(w.size() == 1);
    CHECK(glm::length(w[0].a - glm::dvec3(0, 1, 0)) < 1e-12);
    CHECK(glm::length(w[0].b - glm::dvec3(-0.5, 1, 0)) < 1e-12);
    CHECK(w[0].radius == capsules[0].radius);
}

TEST_CASE("capsules: capsule_gap on hand-computed cases", "[capsule]") {
    auto cap = [](glm::dvec3 a, glm::dvec3 b, double r) { return WorldCapsule{0, a, b, r}; };
    // Parallel, side by side: 2 apart, radii 0.5 and 0.25.
    CHECK(capsule_gap(cap({0, 0, 0}, {1, 0, 0}, 0.5), cap({0, 2, 0}, {1, 2, 0}, 0.25)) == Approx(1.25));
    // Parallel and shifted (overlapping projections) and disjoint along the axis.
    CHECK(capsule_gap(cap({0, 0, 0}, {2, 0, 0}, 0), cap({1, 1, 0}, {5, 1, 0}, 0)) == Approx(1.0));
    CHECK(capsule_gap(cap({0, 0, 0}, {1, 0, 0}, 0), cap({4, 4, 0}, {6, 4, 0}, 0)) == Approx(5.0));
    // Collinear, disjoint; collinear overlapping.
    CHECK(capsule_gap(cap({0, 0, 0}, {1, 0, 0}, 0.1), cap({3, 0, 0}, {4, 0, 0}, 0.1)) == Approx(1.8));
    CHECK(capsule_gap(cap({0, 0, 0}, {2, 0, 0}, 0.1), cap({1, 0, 0}, {4, 0, 0}, 0.1)) == Approx(-0.2));
    // Perpendicular skew lines whose closest points are interior: distance 3.
    CHECK(capsule_gap(cap({-1, 0, 0}, {1, 0, 0}, 0.5), cap({0, -1, 3}, {0, 1, 3}, 0.5)) == Approx(2.0));
    // Perpendicular, closest points at an endpoint of one.
    CHECK(capsule_gap(cap({-1, 0, 0}, {1, 0, 0}, 0), cap({3, -1, 0}, {3, 1, 0}, 0)) == Approx(2.0));
    // Crossing: overlap by the sum of the radii.
    CHECK(capsule_gap(cap({-1, 0, 0}, {1, 0, 0}, 0.2), cap({0, -1, 0}, {0, 1, 0}, 0.3)) == Approx(-0.5));
    // Degenerate segments: point–point and point–segment.
    CHECK(capsule_gap(cap({1, 2, 3}, {1, 2, 3}, 0.5), cap({1, 2, 7}, {1, 2, 7}, 0.5)) == Approx(3.0));
    CHECK(capsule_gap(cap({0.5, 3, 0}, {0.5, 3, 0}, 0), cap({0, 0, 0}, {1, 0, 0}, 1)) == Approx(2.0));
    CHECK(capsule_gap(cap({0, 0, 0}, {1, 0, 0}, 1), cap({0.5, 3, 0}, {0.5, 3, 0}, 0)) == Approx(2.0));
}

TEST_CASE("capsules: capsule_gap is symmetric and matches brute-force sampling", "[capsule]") {
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    auto point = [&] { return glm::dvec3(u(rng), u(rng), u(rng)); };
    const int samples = 4000;
    for (int trial = 0; trial < 300; ++trial) {
        INFO("trial " << trial);
        WorldCapsule p{0, point(), point(), 0.1 * std::abs(u(rng))};
        WorldCapsule q{1, point(), point(), 0.1 * std::abs(u(rng))};
        switch (trial % 6) {
        case 1: q.b = q.a + (p.b - p.a) * 0.7; break;                   // parallel
        case 2: q.b = q.a + (p.b - p.a) * (0.5 + 1e-9 * u(rng)); break; // nearly parallel
        case 3: q.b = q.a; break;                                       // q is a point
        case 4: p.b = p.a + 1e-13 * point(); break;                     // p is almost a point
        case 5: q.a = p.a + (p.b - p.a) * 0.3; break;                   // touching
        default: break;
        }
        const double gap = capsule_gap(p, q);
        CHECK(gap == capsule_gap(q, p));
        // Sampling can only overestimate, by at most half a sample step of p.
        const double reference = sampled_gap(p, q, samples);
        CHECK(gap <= reference + 1e-12);
        CHECK(gap >= reference - glm::length(p.b - p.a) / samples - 1e-12);
    }
}
