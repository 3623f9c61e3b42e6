// The ground of trajectory transfer (ground.hpp): Möller–Trumbore against an independent Cramer
// solve, the BVH against brute force over every triangle, edges and vertices, projection from below
// and outside the footprint, planes, translation invariance, and read_ground on hand-made glTF files
// (tests/data/ground: scene.gltf has a translated quad with a rotated and scaled child strip, a fan
// placed by a matrix, a LINES primitive and a node outside the scene) and on a real character.
#include <smd/animation/gltf.hpp>
#include <smd/animation/ground.hpp>
#include <smd/error.hpp>

#include <catch2/catch.hpp>

#include "test_support.hpp"
#include <glm/geometric.hpp>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <vector>

using namespace smd::animation;

namespace {

const std::string data_dir = std::string(SMD_TEST_DATA_DIR) + "/ground/";
constexpr double not_a_number = std::numeric_limits<double>::quiet_NaN();

glm::dvec3 random_point(std::mt19937_64& rng, double lo, double hi) {
    std::uniform_real_distribution<double> u(lo, hi);
    return {u(rng), u(rng), u(rng)};
}

double det3(const glm::dvec3& c0, const glm::dvec3& c1, const glm::dvec3& c2) {
    return glm::dot(c0, glm::cross(c1, c2));
}

// origin + t·d = a + u·e1 + v·e2 solved by Cramer's rule: columns (−d, e1, e2), right side origin − a.
struct Solve {
    bool ok = false;
    double t = 0.0, u = 0.0, v = 0.0;
};
Solve cramer(const glm::dvec3& origin, const glm::dvec3& d, const Triangle& tri) {
    const glm::dvec3 e1 = tri.b - tri.a;
    const glm::dvec3 e2 = tri.c - tri.a;
    const glm::dvec3 r = origin - tri.a;
    const double det = det3(-d, e1, e2);
    if (std::abs(det) < 1e-9) return {};
    return {true, det3(r, e1, e2) / det, det3(-d, r, e2) / det, det3(-d, e1, r) / det};
}

// Brute force over every triangle: the closest hit (first index on ties), with intersect().
std::optional<RayHit> brute_raycast(const Ground& g, const glm::dvec3& origin, const glm::dvec3& direction) {
    std::optional<RayHit> best;
    for (std::size_t i = 0; i < g.triangles().size(); ++i) {
        std::optional<RayHit> hit = intersect(origin, direction, g.triangles()[i]);
        if (hit && (!best || hit->t < best->t)) {
            hit->triangle = i;
            best = hit;
        }
    }
    return best;
}

std::optional<RayHit> brute_project(const Ground& g, const glm::dvec3& p) {
    if (auto hit = brute_raycast(g, p, {0.0, -1.0, 0.0})) return hit;
    return brute_raycast(g, p, {0.0, 1.0, 0.0});
}

// A bumpy terrain: a few random sines.
Ground random_terrain(std::mt19937_64& rng, std::size_t n, double x0, double x1, double z0, double z1) {
    std::uniform_real_distribution<double> amp(0.1, 2.0), freq(0.2, 3.0), phase(0.0, 6.283);
    const double a1 = amp(rng), a2 = amp(rng), f1 = freq(rng), f2 = freq(rng), p1 = phase(rng), p2 = phase(rng);
    return height_field(n, x0, x1, z0, z1, [=](double x, double z) {
        return a1 * std::sin(f1 * x + p1) + a2 * std::cos(f2 * z + p2) + 0.3 * std::sin(x * z);
    });
}

// A soup of random triangles (overlapping, any orientation, a few degenerate).
Ground random_soup(std::mt19937_64& rng, std::size_t count) {
    std::vector<Triangle> tris;
    std::uniform_real_distribution<double> size(0.05, 3.0);
    for (std::size_t i = 0; i < count; ++i) {
        const glm::dvec3 a = random_point(rng, -10.0, 10.0);
        const double s = size(rng);
        Triangle t{a, a + random_point(rng, -s, s), a + random_point(rng, -s, s)};
        if (i % 37 == 0) t.c = t.a + 2.0 * (t.b - t.a); // degenerate: collinear
        if (i % 53 == 0) t.b = t.a;                     // degenerate: repeated vertex
        tris.push_back(t);
    }
    return Ground::mesh(std::move(tris), "soup");
}

void require_same(const std::optional<RayHit>& bvh, const std::optional<RayHit>& brute) {
    REQUIRE(bvh.has_value() == brute.has_value());
    if (!bvh) return;
    REQUIRE(bvh->t == brute->t);
    REQUIRE(bvh->triangle == brute->triangle);
    REQUIRE(glm::length(bvh->point - brute->point) == 0.0);
}

std::string error_of(const std::string& path) {
    try {
        read_ground(path);
    } catch (const smd::Error& e) {
        return e.what();
    }
    return "";
}

} // namespace

TEST_CASE("Möller–Trumbore hits the point it was aimed at", "[ground]") {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (int k = 0; k < 2000; ++k) {
        const Triangle tri{random_point(rng, -5, 5), random_point(rng, -5, 5), random_point(rng, -5, 5)};
        const glm::dvec3 e1 = tri.b - tri.a, e2 = tri.c - tri.a;
        if (glm::length(glm::cross(e1, e2)) < 1e-3) continue;
        double u = unit(rng), v = unit(rng);
        if (u + v > 1.0) {
            u = 1.0 - u;
            v = 1.0 - v;
        }
        const glm::dvec3 target = tri.a + u * e1 + v * e2;
        glm::dvec3 d = random_point(rng, -1, 1);
        if (glm::length(d) < 1e-2) continue;
        const glm::dvec3 n = glm::normalize(glm::cross(e1, e2));
        if (std::abs(glm::dot(glm::normalize(d), n)) < 1e-2) continue; // nearly parallel: ill-conditioned
        const double t0 = 0.1 + 10.0 * unit(rng);
        const glm::dvec3 origin = target - t0 * d;
        const std::optional<RayHit> hit = intersect(origin, d, tri);
        REQUIRE(hit);
        CHECK(hit->t == Approx(t0).epsilon(1e-9));
        CHECK(glm::length(hit->point - target) < 1e-8);
        CHECK(glm::length(hit->normal) == Approx(1.0));
        CHECK(std::abs(glm::dot(hit->normal, n)) == Approx(1.0));
        CHECK(glm::dot(hit->normal, d) <= 0.0); // faces the ray
        // Behind the origin: no hit (t ≥ 0 only); the back face is hit too.
        CHECK_FALSE(intersect(target + t0 * d, d, tri));
        const std::optional<RayHit> back = intersect(target + t0 * d, -d, tri);
        REQUIRE(back);
        CHECK(back->t == Approx(t0).epsilon(1e-9));
    }
}

TEST_CASE("Möller–Trumbore agrees with a Cramer solve on random rays", "[ground]") {
    std::mt19937_64 rng(11);
    int hits = 0, misses = 0;
    for (int k = 0; k < 20000; ++k) {
        const Triangle tri{random_point(rng, -3, 3), random_point(rng, -3, 3), random_point(rng, -3, 3)};
        const glm::dvec3 origin = random_point(rng, -6, 6);
        // Aimed near the triangle (barycentrics in [−0.5, 1.5]), so that hits and misses are common.
        std::uniform_real_distribution<double> around(-0.5, 1.5);
        const glm::dvec3 aim = tri.a + around(rng) * (tri.b - tri.a) + around(rng) * (tri.c - tri.a);
        const glm::dvec3 d = (aim - origin) * (k % 2 == 0 ? 1.0 : -0.3);
        const Solve s = cramer(origin, d, tri);
        const std::optional<RayHit> hit = intersect(origin, d, tri);
        if (!s.ok) continue; // (nearly) parallel or degenerate: either answer is fine
        constexpr double margin = 1e-6;
        const bool clearly_in = s.u > margin && s.v > margin && s.u + s.v < 1 - margin && s.t > margin;
        const bool clearly_out = s.u < -margin || s.v < -margin || s.u + s.v > 1 + margin || s.t < -margin;
        if (clearly_in) {
            ++hits;
            REQUIRE(hit);
            CHECK(hit->t == Approx(s.t).epsilon(1e-7).margin(1e-9));
        } else if (clearly_out) {
            ++misses;
            CHECK_FALSE(hit);
        }
    }
    CHECK(hits > 1000);
    CHECK(misses > 1000);
}

TEST_CASE("Möller–Trumbore rejects parallel rays, degenerate triangles and NaN", "[ground]") {
    const Triangle tri{{0, 0, 0}, {1, 0, 0}, {0, 0, 1}};
    CHECK_FALSE(intersect({0.2, 1, 0.2}, {1, 0, 0}, tri)); // parallel above
    CHECK_FALSE(intersect({0.2, 0, 0.2}, {1, 0, 0}, tri)); // parallel in the plane
    CHECK_FALSE(intersect({0.2, 1, 0.2}, {0, 0, 0}, tri)); // no direction
    CHECK_FALSE(intersect({0.2, 1, 0.2}, {0, -1, 0}, Triangle{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}));
    CHECK_FALSE(intersect({0.2, 1, 0.2}, {0, -1, 0}, Triangle{{0, 0, 0}, {0, 0, 0}, {0, 0, 1}}));
    CHECK_FALSE(intersect({not_a_number, 1, 0.2}, {0, -1, 0}, tri));
    CHECK_FALSE(intersect({0.2, 1, 0.2}, {0, not_a_number, 0}, tri));
    CHECK_FALSE(intersect({0.2, 1, 0.2}, {0, -1, 0}, Triangle{{0, not_a_number, 0}, {1, 0, 0}, {0, 0, 1}}));
    // Scale-free: a millimetre triangle and a kilometre one are both hit.
    CHECK(intersect({0.0002, 1, 0.0002}, {0, -1, 0}, Triangle{{0, 0, 0}, {1e-3, 0, 0}, {0, 0, 1e-3}}));
    CHECK(intersect({200, 1, 200}, {0, -1, 0}, Triangle{{0, 0, 0}, {1e3, 0, 0}, {0, 0, 1e3}}));
    // The hit lies on the ray and in the triangle's plane.
    const std::optional<RayHit> hit = intersect({0.25, 2, 0.25}, {0, -4, 0}, tri);
    REQUIRE(hit);
    CHECK(hit->t == Approx(0.5));
    CHECK(hit->point.y == Approx(0.0).margin(1e-15));
    CHECK(hit->normal == glm::dvec3(0, 1, 0));
}

TEST_CASE("The BVH gives brute force's hit on random terrains", "[ground]") {
    std::mt19937_64 rng(3);
    for (int terrain = 0; terrain < 6; ++terrain) {
        const std::size_t n = std::size_t(5 + 9 * terrain);
        const Ground g = random_terrain(rng, n, -4.0, 6.0, -3.0, 5.0);
        REQUIRE(g.triangle_count() == 2 * n * n);
        REQUIRE(g.node_count() > 0);
        std::uniform_real_distribution<double> x(-5.0, 7.0), y(-6.0, 6.0), z(-4.0, 6.0);
        for (int k = 0; k < 1500; ++k) {
            const glm::dvec3 p(x(rng), y(rng), z(rng)); // some outside the footprint, some under the terrain
            const std::optional<RayHit> bvh = g.project_hit(p);
            require_same(bvh, brute_project(g, p));
            const std::optional<glm::dvec3> projected = g.project(p);
            REQUIRE(projected.has_value() == bvh.has_value());
            if (projected) CHECK(*projected == glm::dvec3(p.x, bvh->point.y, p.z));
        }
    }
}

TEST_CASE("The BVH gives brute force's hit for random rays on triangle soups", "[ground]") {
    std::mt19937_64 rng(5);
    for (const std::size_t count : {1u, 2u, 3u, 17u, 200u, 1500u}) {
        const Ground g = random_soup(rng, count);
        for (int k = 0; k < 600; ++k) {
            const glm::dvec3 origin = random_point(rng, -14.0, 14.0);
            glm::dvec3 d = random_point(rng, -1.0, 1.0);
            if (k % 5 == 0) d = {0.0, -1.0, 0.0}; // axis-aligned: flat slabs in the box test
            if (k % 7 == 0) d = {1.0, 0.0, 0.0};
            require_same(g.raycast(origin, d), brute_raycast(g, origin, d));
            require_same(g.project_hit(origin), brute_project(g, origin));
        }
    }
}

TEST_CASE("raycast honours t_max and rejects bad rays", "[ground]") {
    const Ground g = height_field(4, 0.0, 4.0, 0.0, 4.0, [](double, double) { return 1.0; });
    CHECK(g.raycast({1.5, 3.0, 1.5}, {0, -1, 0}, 2.0));
    CHECK(g.raycast({1.5, 3.0, 1.5}, {0, -1, 0}, 2.0)->t == Approx(2.0));
    CHECK_FALSE(g.raycast({1.5, 3.0, 1.5}, {0, -1, 0}, 1.999));
    CHECK(g.raycast({1.5, 3.0, 1.5}, {0, -2, 0})->t == Approx(1.0)); // t in direction units
    CHECK_FALSE(g.raycast({1.5, 3.0, 1.5}, {0, 0, 0}));
    CHECK_FALSE(g.raycast({1.5, 3.0, 1.5}, {0, -1, 0}, -1.0));
    CHECK_FALSE(g.raycast({1.5, 3.0, 1.5}, {0, -1, 0}, not_a_number));
    CHECK_FALSE(g.raycast({not_a_number, 3.0, 1.5}, {0, -1, 0}));
    CHECK_FALSE(g.raycast({1.5, 3.0, 1.5}, {0, -1, not_a_number}));
    CHECK_FALSE(g.project({1.5, not_a_number, 1.5}));
    CHECK_FALSE(g.project({std::numeric_limits<double>::infinity(), 3.0, 1.5}));
    CHECK(g.bounds().min == glm::dvec3(0, 1, 0));
    CHECK(g.bounds().max == glm::dvec3(4, 1, 4));
}

TEST_CASE("Vertical rays through shared edges and vertices hit", "[ground]") {
    // Awkward coordinates (not representable exactly) and a slope, so rounding is in play.
    const double x0 = -1.3, x1 = 2.7, z0 = 0.1, z1 = 3.7;
    const std::size_t n = 7;
    const auto h = [](double x, double z) { return 0.3 * x - 0.7 * z + 0.1; };
    const Ground g = height_field(n, x0, x1, z0, z1, h);
    int checked = 0;
    for (std::size_t i = 0; i <= n; ++i)
        for (std::size_t j = 0; j <= n; ++j) {
            const double x = i == n ? x1 : x0 + (x1 - x0) * double(i) / double(n);
            const double z = j == n ? z1 : z0 + (z1 - z0) * double(j) / double(n);
            const double xn = i == n ? x : x0 + (x1 - x0) * double(i + 1) / double(n);
            const double zn = j == n ? z : z0 + (z1 - z0) * double(j + 1) / double(n);
            // The vertex, the middle of the edges along x and z, and of the cell's diagonal.
            for (const glm::dvec3 p :
                 {glm::dvec3(x, 5, z), glm::dvec3((x + xn) / 2, 5, z), glm::dvec3(x, 5, (z + zn) / 2),
                  glm::dvec3((x + xn) / 2, 5, (z + zn) / 2), glm::dvec3(x + (xn - x) * 0.3, 5, zn - (zn - z) * 0.3)}) {
                const std::optional<glm::dvec3> q = g.project(p);
                REQUIRE(q);
                CHECK(q->y == Approx(h(p.x, p.z)).margin(1e-12));
                ++checked;
            }
        }
    CHECK(checked == 5 * 64);
    // A fan of 12 triangles around a vertex at an irrational position: the ray through it hits.
    const glm::dvec3 centre(0.1 * std::sqrt(2.0), 0.37, std::sqrt(3.0));
    std::vector<Triangle> fan;
    for (int k = 0; k < 12; ++k) {
        const double a0 = 2 * M_PI * k / 12, a1 = 2 * M_PI * (k + 1) / 12;
        fan.push_back({centre, centre + glm::dvec3(std::cos(a0), 0.1 * k, std::sin(a0)),
                       centre + glm::dvec3(std::cos(a1), 0.1 * (k + 1), std::sin(a1))});
    }
    const Ground f = Ground::mesh(fan, "fan");
    const std::optional<glm::dvec3> q = f.project({centre.x, 4.0, centre.z});
    REQUIRE(q);
    CHECK(q->y == Approx(centre.y));
    // The outer border of the footprint is inside too.
    CHECK(g.project({x0, 0.0, z0}));
    CHECK(g.project({x1, 0.0, (z0 + z1) / 2}));
}

TEST_CASE("Points under the terrain project upwards, outside the footprint not at all", "[ground]") {
    const auto h = [](double x, double z) { return 2.0 + std::sin(x) * std::cos(z); };
    const Ground g = height_field(20, -3.0, 3.0, -3.0, 3.0, h);
    const std::optional<RayHit> up = g.project_hit({0.5, -10.0, 0.25});
    REQUIRE(up);
    CHECK(up->point.y == Approx(h(0.5, 0.25)).epsilon(1e-2));
    CHECK(up->normal.y < 0.0); // faces the ray, which goes up
    const std::optional<RayHit> down = g.project_hit({0.5, 10.0, 0.25});
    REQUIRE(down);
    CHECK(down->point.y == Approx(up->point.y).epsilon(1e-12));
    CHECK(down->normal.y > 0.0);
    CHECK_FALSE(g.project({3.01, 1.0, 0.0}));
    CHECK_FALSE(g.project({0.0, 1.0, -3.5}));
    CHECK_FALSE(g.project({100.0, 1.0, 100.0}));
    // Two layers (a bridge over a valley): from between them, the lower one; from under both, the lower.
    std::vector<Triangle> layers = {{{0, 0, 0}, {1, 0, 0}, {0, 0, 1}}, {{0, 3, 0}, {1, 3, 0}, {0, 3, 1}}};
    const Ground two = Ground::mesh(layers);
    CHECK(two.project({0.2, 5.0, 0.2})->y == 3.0);
    CHECK(two.project({0.2, 2.0, 0.2})->y == 0.0);
    CHECK(two.project({0.2, -2.0, 0.2})->y == 0.0);
    CHECK(two.project({0.2, 3.0, 0.2})->y == 3.0); // on the surface: t = 0
}

TEST_CASE("A plane projects everything onto its height", "[ground]") {
    const Ground zero;
    CHECK(zero.is_plane());
    CHECK(zero.project({3, 4, 5}) == glm::dvec3(3, 0, 5));
    const Ground g = Ground::plane(1.5);
    CHECK(g.is_plane());
    CHECK(g.triangle_count() == 0);
    CHECK(g.plane_height() == 1.5);
    CHECK(g.project({-3, 10, 7}) == glm::dvec3(-3, 1.5, 7));
    CHECK(g.project({-3, -10, 7}) == glm::dvec3(-3, 1.5, 7));
    CHECK(g.project_hit({-3, -10, 7})->normal == glm::dvec3(0, -1, 0));
    CHECK(g.project_hit({-3, -10, 7})->triangle == Ground::no_triangle);
    CHECK(g.project_hit({0, 4.5, 0})->t == 3.0);
    CHECK_FALSE(g.project({not_a_number, 0, 0}));
    const std::optional<RayHit> hit = g.raycast({0, 3.5, 0}, {1, -1, 0});
    REQUIRE(hit);
    CHECK(hit->t == 2.0);
    CHECK(hit->point == glm::dvec3(2, 1.5, 0));
    CHECK_FALSE(g.raycast({0, 3.5, 0}, {1, 1, 0}));
    CHECK_FALSE(g.raycast({0, 3.5, 0}, {1, 0, 0}));
    CHECK_FALSE(g.raycast({0, 3.5, 0}, {1, -1, 0}, 1.0));
    CHECK(std::isinf(g.bounds().min.x));
    CHECK(g.bounds().min.y == 1.5);
    CHECK_THROWS_AS(Ground::plane(not_a_number), smd::Error);
    // The same plane as a mesh gives the same projections inside it.
    const Ground quad = Ground::mesh(
        {{{-10, 1.5, -10}, {10, 1.5, -10}, {-10, 1.5, 10}}, {{10, 1.5, -10}, {10, 1.5, 10}, {-10, 1.5, 10}}});
    CHECK(quad.project({-3, 10, 7}) == g.project({-3, 10, 7}));
}

TEST_CASE("Projection commutes with translation", "[ground]") {
    std::mt19937_64 rng(17);
    const Ground g = random_terrain(rng, 24, -5.0, 5.0, -5.0, 5.0);
    const glm::dvec3 shift(1000.25, -37.5, -2000.125);
    std::vector<Triangle> moved = g.triangles();
    for (Triangle& t : moved) {
        t.a += shift;
        t.b += shift;
        t.c += shift;
    }
    const Ground h = Ground::mesh(std::move(moved), "moved");
    std::uniform_real_distribution<double> xz(-4.9, 4.9), y(-5.0, 5.0);
    for (int k = 0; k < 2000; ++k) {
        const glm::dvec3 p(xz(rng), y(rng), xz(rng));
        const std::optional<glm::dvec3> a = g.project(p);
        const std::optional<glm::dvec3> b = h.project(p + shift);
        REQUIRE(a);
        REQUIRE(b);
        CHECK(glm::length(*b - (*a + shift)) < 1e-9);
    }
}

TEST_CASE("Ground::mesh and height_field reject bad input", "[ground]") {
    CHECK_THROWS_WITH(Ground::mesh({{{0, 0, 0}, {1, not_a_number, 0}, {0, 0, 1}}}, "t.glb"),
                      Catch::Contains("t.glb") && Catch::Contains("triangle 0"));
    CHECK_THROWS_AS(height_field(0, 0, 1, 0, 1, [](double, double) { return 0.0; }), smd::Error);
    CHECK_THROWS_AS(height_field(3, 1, 0, 0, 1, [](double, double) { return 0.0; }), smd::Error);
    CHECK_THROWS_AS(height_field(3, 0, 1, 0, 1, [](double, double) { return not_a_number; }), smd::Error);
    // Only degenerate triangles: kept for their indices, never hit.
    const Ground flat = Ground::mesh({{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}});
    CHECK(flat.triangle_count() == 1);
    CHECK(flat.node_count() == 0);
    CHECK_FALSE(flat.project({0.5, 1, 0}));
    const Ground empty = Ground::mesh({});
    CHECK_FALSE(empty.is_plane());
    CHECK_FALSE(empty.project({0, 0, 0}));
    // Many triangles at one spot (every centroid equal) still build a usable tree.
    std::vector<Triangle> same(300, Triangle{{0, 0, 0}, {1, 0, 0}, {0, 0, 1}});
    same.push_back({{0, 1, 0}, {1, 1, 0}, {0, 1, 1}});
    const Ground stack = Ground::mesh(same);
    CHECK(stack.project({0.2, 5, 0.2})->y == 1.0);
    CHECK(stack.project_hit({0.2, 0.5, 0.2})->triangle == 0); // ties go to the first triangle
}

TEST_CASE("read_ground reads a scene's triangles in world space", "[ground]") {
    const GroundFile file = read_ground(data_dir + "scene.gltf");
    const Ground& g = file.ground;
    CHECK_FALSE(g.is_plane());
    CHECK(g.source() == data_dir + "scene.gltf");
    // quad (2, indexed) + strip (2) + fan (4); the LINES primitive is skipped, the hidden node too.
    CHECK(g.triangle_count() == 8);
    REQUIRE(file.warnings.size() == 1);
    CHECK_THAT(file.warnings[0], Catch::Contains("scene.gltf") && Catch::Contains("mesh 2") &&
                                     Catch::Contains("primitive 1: skipped") && Catch::Contains("LINES"));
    // The quad: translated to x in [10, 11], z in [0, 1], y = 1.
    CHECK(g.project({10.5, 5, 0.5})->y == Approx(1.0));
    // Its child: T(0, 0.5, 0) R_y(90°) S(2) under the parent's translation: x in [10, 12], z in [−2, 0], y = 1.5.
    CHECK(g.project({11.0, 5, -1.0})->y == Approx(1.5));
    CHECK(g.project({11.9, 5, -1.9})->y == Approx(1.5));
    CHECK_FALSE(g.project({11.5, 1.2, 0.5})); // right of the quad (x > 11), beside the child (z > 0)
    // The fan, placed by a matrix: x in [−5, −4], z in [0, 1], y = 0.25, all four triangles.
    for (const glm::dvec3 p :
         {glm::dvec3(-4.5, 3, 0.1), glm::dvec3(-4.9, 3, 0.5), glm::dvec3(-4.5, 3, 0.9), glm::dvec3(-4.1, 3, 0.5)})
        CHECK(g.project(p)->y == Approx(0.25));
    // Not in the scene.
    CHECK_FALSE(g.project({100.5, 5, 0.5}));
    CHECK(g.bounds().min.x == Approx(-5.0));
    CHECK(g.bounds().max.x == Approx(12.0));
    CHECK(g.bounds().min.z == Approx(-2.0));
}

TEST_CASE("read_ground names the file on bad input", "[ground]") {
    const std::string truncated = error_of(data_dir + "truncated.gltf");
    CHECK_THAT(truncated,
               Catch::Contains("truncated.gltf") && Catch::Contains("line ") && Catch::Contains("not valid JSON"));
    const std::string lines = error_of(data_dir + "lines_only.gltf");
    CHECK_THAT(lines, Catch::Contains("lines_only.gltf") && Catch::Contains("no triangles"));
    const std::string index = error_of(data_dir + "bad_index.gltf");
    CHECK_THAT(index, Catch::Contains("bad_index.gltf") && Catch::Contains("mesh 0") && Catch::Contains("accessor 1"));
    const std::string missing = error_of(data_dir + "does_not_exist.glb");
    CHECK_THAT(missing, Catch::Contains("does_not_exist.glb"));
    // A binary file cut short.
    const std::filesystem::path glb = std::string(SMD_TEST_DATA_DIR) + "/gltf/arm.glb";
    if (std::filesystem::exists(glb)) {
        std::ifstream in(glb, std::ios::binary);
        const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        const std::filesystem::path cut = std::filesystem::temp_directory_path() / "smd_test_ground_cut.glb";
        std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() * 2 / 3);
        CHECK_THAT(error_of(cut.string()), Catch::Contains("smd_test_ground_cut.glb") && Catch::Contains("truncated"));
        std::filesystem::remove(cut);
    }
}

// read_ground loads through the character reader's loader (gltf_load.cpp): the same container and
// JSON checks, the same resource policy, the same messages — including the two refusals the
// readers once worded differently (a "glT" start that is not the GLB magic; tinygltf's blank error
// lines, now left out by both).
TEST_CASE("read_ground and read_gltf share one loader", "[ground]") {
    const std::string dir = smd::test::scratch_dir("ground_loader");
    const auto write = [&](const std::string& name, const std::string& bytes) {
        std::ofstream(dir + "/" + name, std::ios::binary) << bytes;
        return dir + "/" + name;
    };
    const auto gltf_error = [](const std::string& path) { return smd::test::error_of([&] { (void)read_gltf(path); }); };
    const std::string asset = R"("asset": {"version": "2.0"})";
    const std::string glb_json = "{" + asset + "}  "; // 4-aligned
    std::string glb("glTF\x02\0\0\0", 8);
    const auto le32 = [](std::uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
    glb += le32(std::uint32_t(12 + 8 + glb_json.size())) + le32(std::uint32_t(glb_json.size())) + "JSON" + glb_json +
           "tail"; // 4 bytes more than the header declares
    const std::vector<std::string> same = {
        write("empty.gltf", ""),
        write("syntax.gltf", "{" + asset + ",, }"),
        write("old.gltf", R"({"asset": {"version": "1.0"}})"),
        write("draco.gltf", "{" + asset + R"(, "extensionsRequired": ["KHR_draco_mesh_compression"]})"),
        write("escape.gltf", "{" + asset + R"(, "buffers": [{"uri": "../x.bin", "byteLength": 4}]})"),
        write("absent.gltf", "{" + asset + R"(, "buffers": [{"uri": "absent.bin", "byteLength": 4}]})"),
        write("stride.gltf", "{" + asset + R"(, "buffers": [{"uri": "data:application/octet-stream;base64,AAAAAAAAAAA=",
            "byteLength": 8}], "bufferViews": [{"buffer": 0, "byteLength": 8, "byteStride": 2}]})"),
        write("trailing.glb", glb),
    };
    for (const std::string& path : same) {
        INFO(path);
        const std::string message = error_of(path);
        CHECK_THAT(message, Catch::Contains(path));
        CHECK(message == gltf_error(path));
    }
    CHECK_THAT(error_of(dir + "/absent.gltf"), Catch::EndsWith("cannot load glTF: File not found : absent.bin"));
    CHECK_THAT(error_of(dir + "/trailing.glb"), Catch::Contains("GLB header") && Catch::Contains("(trailing data)"));

    const std::string magic = write("magic.gltf", "glTx{" + asset + "}");
    CHECK_THAT(gltf_error(magic), Catch::Contains("GLB header: truncated or corrupt GLB magic"));
    CHECK(error_of(magic) == gltf_error(magic));
    const std::string blank =
        write("blank.gltf", "{" + asset + R"(, "buffers": [{"uri": "a\n\nb.bin", "byteLength": 4}]})");
    CHECK_THAT(gltf_error(blank), Catch::EndsWith("File not found : a; b.bin"));
    CHECK(error_of(blank) == gltf_error(blank));
}

TEST_CASE("read_ground reads a real character", "[ground]") {
    const std::filesystem::path dir = std::string(SMD_SHARED_DATA_DIR) + "/gltf";
    const std::filesystem::path robot = dir / "threejs_RobotExpressive" / "RobotExpressive.glb";
    if (!std::filesystem::exists(robot)) {
        SMD_SKIP(robot.string() << " is absent");
    }
    const GroundFile file = read_ground(robot.string());
    const Ground& g = file.ground;
    CHECK(g.triangle_count() > 1000);
    CHECK(g.node_count() > 0);
    const Bounds b = g.bounds();
    CHECK(b.max.y > b.min.y);
    // Straight down through the middle of its bounds, from above: something is hit, inside the bounds.
    const glm::dvec3 top((b.min.x + b.max.x) / 2, b.max.y + 1.0, (b.min.z + b.max.z) / 2);
    const std::optional<glm::dvec3> q = g.project(top);
    REQUIRE(q);
    CHECK(q->y <= b.max.y);
    CHECK(q->y >= b.min.y);
    require_same(g.project_hit(top), brute_project(g, top));
    // Every other shared character reads too.
    for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
        if (entry.path().extension() != ".glb") continue;
        INFO(entry.path().string());
        try {
            const GroundFile other = read_ground(entry.path().string());
            CHECK(other.ground.triangle_count() > 100);
        } catch (const smd::Error& e) {
            // Only a Draco-compressed one (there is one) may be refused, naming the extension.
            CHECK_THAT(e.what(), Catch::Contains("KHR_draco_mesh_compression"));
        }
    }
}
