// Ground speed (issue target: 16 000 projections against 100 000 triangles well under 100 ms on one
// core): building the BVH of a 100 000-triangle terrain (224 × 224 quads, a little more), and
// projecting 16 000 doodle points onto it, some from under the terrain (the upward fallback) and
// some outside its footprint. Counters: projections per second and the total time of the 16 000.
#include <smd/animation/ground.hpp>

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

namespace {

using namespace smd::animation;

constexpr std::size_t cells = 224; // 2 · 224² = 100 352 triangles
constexpr std::size_t points = 16000;

double terrain_height(double x, double z) {
    return 3.0 * std::sin(0.05 * x) * std::cos(0.07 * z) + 0.5 * std::sin(0.9 * x + 0.4 * z);
}

Ground terrain() { return height_field(cells, -100.0, 100.0, -100.0, 100.0, terrain_height); }

// A doodle-like walk over the terrain: a smooth random path, heights around the ground, a tenth of
// the points below it and a few beyond the border.
std::vector<glm::dvec3> doodle() {
    std::mt19937_64 rng(42);
    std::normal_distribution<double> turn(0.0, 0.05), bump(0.0, 0.3);
    std::vector<glm::dvec3> out;
    out.reserve(points);
    glm::dvec3 p(-90.0, 0.0, -90.0);
    double heading = 0.7;
    for (std::size_t i = 0; i < points; ++i) {
        heading += turn(rng);
        p.x += 0.15 * std::cos(heading);
        p.z += 0.15 * std::sin(heading);
        if (std::abs(p.x) > 101.0 || std::abs(p.z) > 101.0) heading = std::atan2(-p.z, -p.x); // back inside
        const double above = i % 10 == 0 ? -1.0 : 1.5;
        out.emplace_back(p.x, terrain_height(p.x, p.z) + above + bump(rng), p.z);
    }
    return out;
}

void BM_GroundBuild100k(benchmark::State& state) {
    std::vector<Triangle> triangles = terrain().triangles();
    for (auto _ : state) {
        Ground g = Ground::mesh(triangles, "bench");
        benchmark::DoNotOptimize(g.node_count());
    }
    state.counters["triangles"] = double(triangles.size());
    state.counters["triangles/s"] =
        benchmark::Counter(double(triangles.size()), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_GroundBuild100k)->Unit(benchmark::kMillisecond);

void BM_GroundProject16k(benchmark::State& state) {
    const Ground g = terrain();
    const std::vector<glm::dvec3> doodle_points = doodle();
    std::size_t projected = 0;
    for (auto _ : state) {
        projected = 0;
        for (const glm::dvec3& p : doodle_points) {
            const std::optional<glm::dvec3> q = g.project(p);
            projected += q.has_value();
            benchmark::DoNotOptimize(q);
        }
    }
    state.counters["triangles"] = double(g.triangle_count());
    state.counters["projected"] = double(projected);
    state.counters["projections/s"] =
        benchmark::Counter(double(doodle_points.size()), benchmark::Counter::kIsIterationInvariantRate);
    // The time of all 16 000 projections (one iteration), printed in seconds with an SI prefix.
    state.counters["total"] =
        benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_GroundProject16k)->Unit(benchmark::kMillisecond);

} // namespace
