// Effort-labelled gesture synthesis for the Laban classifiers (thesis §4.4.2 "Data Registration":
// 11 predefined 6-DoF patterns plus free-style curves, performed in the 8 Drives by 3 performers),
// rendered from §4.3's definitions through smd/effort_profile.hpp: Time as the time warp of the
// progress (Sudden: onset jerk impulse, short; Sustained: smooth bell, long), Weight as amplitude,
// speed bursts and the Euclidean / equi-affine parametrization of the path (1/6 power law), Space as
// windowed detours that add curvature and torsion. The shapes and every number are our choice.
#include <smd/laban/effort_synth.hpp>

#include <smd/effort_profile.hpp>
#include <smd/error.hpp>
#include <smd/io.hpp>
#include <smd/rotation.hpp>
#include <smd/tremor.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>

#include <glm/geometric.hpp>

namespace smd::laban {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr std::size_t kTableSize = 2048; // dense samples of a path for its arc-length tables

std::uint64_t mix(std::uint64_t x) noexcept { // splitmix64's finalizer
    x += 0x9e3779b97f4a7c15ull;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
}
std::uint64_t mix(std::uint64_t a, std::uint64_t b) noexcept { return mix(a ^ mix(b)); }

glm::dvec3 random_unit(std::mt19937_64& rng) {
    std::normal_distribution<double> n(0.0, 1.0);
    for (;;) {
        const glm::dvec3 v{n(rng), n(rng), n(rng)};
        if (const double l = glm::length(v); l > 1e-6) return v / l;
    }
}

// Uniform cubic B-spline point of 6 control points, p ∈ [0, 1] over its 3 segments (extrapolated
// polynomially outside, which the finite differences at the ends need).
glm::dvec3 bspline(const std::array<glm::dvec3, 6>& c, double p) {
    const double x = p * 3.0;
    const int seg = std::clamp(static_cast<int>(std::floor(x)), 0, 2);
    const double t = x - seg;
    const double t2 = t * t, t3 = t2 * t;
    const double b0 = (1.0 - 3.0 * t + 3.0 * t2 - t3) / 6.0;
    const double b1 = (4.0 - 6.0 * t2 + 3.0 * t3) / 6.0;
    const double b2 = (1.0 + 3.0 * t + 3.0 * t2 - 3.0 * t3) / 6.0;
    const double b3 = t3 / 6.0;
    const auto i = static_cast<std::size_t>(seg);
    return b0 * c[i] + b1 * c[i + 1] + b2 * c[i + 2] + b3 * c[i + 3];
}

struct FreeCurve {
    std::array<glm::dvec3, 6> points{};
    std::array<glm::dvec3, 6> turns{};
};

FreeCurve free_curve(std::uint64_t seed) {
    std::mt19937_64 rng(mix(seed, 0xf7eeull));
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    FreeCurve c;
    for (std::size_t i = 0; i < 6; ++i) {
        c.points[i] = {u(rng), u(rng), 0.4 * u(rng)};
        c.turns[i] = {0.4 * u(rng), 0.6 * u(rng), 0.6 * u(rng)};
    }
    return c;
}

// Seconds for a neutral Effort at tempo 1: a figurine drawn at hand-drawing speeds (a neutral circle of
// 0.17 m radius peaks near 1 m/s).
double neutral_duration(GestureShape shape) {
    switch (shape) {
    case GestureShape::line: return 1.2;
    case GestureShape::arc: return 1.35;
    case GestureShape::circle: return 1.95;
    case GestureShape::figure_eight: return 2.4;
    case GestureShape::spiral: return 2.7;
    case GestureShape::zigzag: return 2.1;
    case GestureShape::wave: return 1.95;
    case GestureShape::square: return 2.4;
    case GestureShape::triangle: return 2.1;
    case GestureShape::helix: return 2.7;
    case GestureShape::loop:
    case GestureShape::free: return 2.4;
    }
    return 2.0;
}

// The motion's path in the drawing frame: shape × size × amplitude plus the Indirect detours.
struct Path {
    GestureShape shape = GestureShape::line;
    FreeCurve free;
    double scale = 1.0;                  // m per unit of the shape
    double deviation = 0.0;              // detour amplitude, units of the shape
    double turn_scale = 1.0;             // × the shape's rotation
    glm::dvec3 reference{0.0, 0.0, 1.0}; // roughly the normal of the drawing plane
    std::array<glm::dvec3, 3> detour_turns{};
    std::array<double, 3> detour_cycles{};
    std::array<double, 3> detour_phases{};

    ShapePoint base(double p) const {
        if (shape != GestureShape::free) return shape_point(shape, p);
        return {bspline(free.points, p), bspline(free.turns, p)};
    }
    // The detours coil around the path (a helix about its tangent: curvature and torsion both rise),
    // in the frame of the tangent T and a reference axis r: b = T × r, n = b × T, both of length
    // sin∠(T, r), so the coil fades smoothly instead of flipping where T turns parallel to r.
    ShapePoint at(double p) const {
        ShapePoint sp = base(p);
        const double window = std::sin(kPi * std::clamp(p, 0.0, 1.0));
        glm::dvec3 offset{0.0}, turn{0.0};
        if (deviation > 0.0) {
            const double h = 1e-4;
            const glm::dvec3 d = (base(p + h).position - base(p - h).position) / (2.0 * h);
            const glm::dvec3 tangent = d / std::sqrt(glm::dot(d, d) + 0.04);
            const glm::dvec3 b = glm::cross(tangent, reference), n = glm::cross(b, tangent);
            for (std::size_t i = 0; i < 2; ++i) {
                const double phase = 2.0 * kPi * detour_cycles[i] * p + detour_phases[i];
                offset += (i == 0 ? 0.7 : 0.3) * (std::cos(phase) * n + std::sin(phase) * b);
            }
            const double w = std::sin(2.0 * kPi * detour_cycles[2] * p + detour_phases[2]);
            turn = w * detour_turns[0];
        }
        sp.position = scale * (sp.position + deviation * window * offset);
        sp.rotation = turn_scale * sp.rotation + 0.6 * deviation * window * turn;
        return sp;
    }
};

// Cumulative arc length of the path (Euclidean and equi-affine), normalized, on kTableSize points.
struct ArcTables {
    std::vector<double> euclidean, affine;
};

ArcTables arc_tables(const Path& path) {
    const std::size_t n = kTableSize;
    const double h = 1e-3;
    ArcTables t{std::vector<double>(n, 0.0), std::vector<double>(n, 0.0)};
    std::vector<double> density(n, 0.0);
    glm::dvec3 previous = path.at(0.0).position;
    for (std::size_t i = 0; i < n; ++i) {
        const double p = static_cast<double>(i) / static_cast<double>(n - 1);
        const glm::dvec3 f0 = path.at(p).position;
        const glm::dvec3 fp = path.at(p + h).position, fm = path.at(p - h).position;
        const glm::dvec3 fpp = path.at(p + 2.0 * h).position, fmm = path.at(p - 2.0 * h).position;
        const glm::dvec3 d1 = (fp - fm) / (2.0 * h);
        const glm::dvec3 d2 = (fp - 2.0 * f0 + fm) / (h * h);
        const glm::dvec3 d3 = (fpp - 2.0 * fp + 2.0 * fm - fmm) / (2.0 * h * h * h);
        density[i] = std::pow(std::abs(glm::dot(d1, glm::cross(d2, d3))), 1.0 / 6.0);
        if (i > 0) {
            t.euclidean[i] = t.euclidean[i - 1] + glm::length(f0 - previous);
            t.affine[i] = t.affine[i - 1] + 0.5 * (density[i] + density[i - 1]) / static_cast<double>(n - 1);
        }
        previous = f0;
    }
    const auto normalize = [](std::vector<double>& v) {
        const double total = v.back();
        if (!(total > 1e-12)) return false;
        for (double& x : v)
            x /= total;
        return true;
    };
    if (!normalize(t.euclidean)) { // a point, not a path: progress is the parameter
        for (std::size_t i = 0; i < n; ++i)
            t.euclidean[i] = static_cast<double>(i) / static_cast<double>(n - 1);
    }
    if (!normalize(t.affine)) t.affine = t.euclidean; // planar: no equi-affine length to follow
    return t;
}

// The parameter p where the normalized cumulative table reaches `fraction`.
double invert(const std::vector<double>& table, double fraction) {
    fraction = std::clamp(fraction, 0.0, 1.0);
    const auto it = std::lower_bound(table.begin(), table.end(), fraction);
    const std::size_t n = table.size();
    if (it == table.begin()) return 0.0;
    if (it == table.end()) return 1.0;
    const auto i = static_cast<std::size_t>(it - table.begin());
    const double a = table[i - 1], b = table[i];
    const double w = b > a ? (fraction - a) / (b - a) : 0.0;
    return (static_cast<double>(i - 1) + w) / static_cast<double>(n - 1);
}

std::size_t drive_index(const Drive& d) {
    const auto& all = all_drives();
    for (std::size_t i = 0; i < all.size(); ++i)
        if (all[i] == d) return i;
    throw Error("a Drive's factors must each be +1 or -1");
}

int sign_of(const std::optional<double>& v) {
    if (!v) return 0;
    if (*v == 1.0) return 1;
    if (*v == -1.0) return -1;
    return 0;
}

} // namespace

const std::array<Drive, 8>& all_drives() {
    static const std::array<Drive, 8> drives{
        {{1, 1, 1}, {1, 1, -1}, {1, -1, 1}, {1, -1, -1}, {-1, 1, 1}, {-1, 1, -1}, {-1, -1, 1}, {-1, -1, -1}}};
    return drives;
}

std::string drive_name(const Drive& drive) {
    static const std::array<const char*, 8> names{"punch", "dab", "press", "glide", "slash", "flick", "wring", "float"};
    return names[drive_index(drive)];
}

Effort to_effort(const Drive& drive) {
    drive_index(drive); // validates
    Effort e;
    e.space = static_cast<double>(drive.space);
    e.time = static_cast<double>(drive.time);
    e.weight = static_cast<double>(drive.weight);
    return e;
}

const std::array<GestureShape, 11>& pattern_shapes() {
    static const std::array<GestureShape, 11> shapes{
        GestureShape::line,     GestureShape::arc,    GestureShape::circle, GestureShape::figure_eight,
        GestureShape::spiral,   GestureShape::zigzag, GestureShape::wave,   GestureShape::square,
        GestureShape::triangle, GestureShape::helix,  GestureShape::loop};
    return shapes;
}

std::string shape_name(GestureShape shape) {
    switch (shape) {
    case GestureShape::line: return "line";
    case GestureShape::arc: return "arc";
    case GestureShape::circle: return "circle";
    case GestureShape::figure_eight: return "figure-eight";
    case GestureShape::spiral: return "spiral";
    case GestureShape::zigzag: return "zigzag";
    case GestureShape::wave: return "wave";
    case GestureShape::square: return "square";
    case GestureShape::triangle: return "triangle";
    case GestureShape::helix: return "helix";
    case GestureShape::loop: return "loop";
    case GestureShape::free: return "free";
    }
    return "free";
}

ShapePoint shape_point(GestureShape shape, double p, std::uint64_t free_seed) {
    const double a = 2.0 * kPi * p;
    ShapePoint s;
    switch (shape) {
    case GestureShape::line:
        s.position = {2.0 * p - 1.0, 0.1 * std::sin(kPi * p), 0.06 * std::sin(a)};
        s.rotation = {0.6 * p, 0.0, 0.0};
        break;
    case GestureShape::arc:
        s.position = {-std::cos(kPi * p), std::sin(kPi * p) - 0.5, 0.2 * std::sin(a)};
        s.rotation = {0.0, 0.8 * p, 0.0};
        break;
    case GestureShape::circle:
        s.position = {std::cos(a), std::sin(a), 0.15 * std::sin(2.0 * a)};
        s.rotation = {0.0, 0.0, 0.8 * p};
        break;
    case GestureShape::figure_eight:
        s.position = {std::sin(a), 0.5 * std::sin(2.0 * a), 0.2 * std::cos(a)};
        s.rotation = {0.0, 0.0, 0.5 * std::sin(a)};
        break;
    case GestureShape::spiral: {
        const double r = 0.2 + 0.8 * p;
        s.position = {r * std::cos(2.0 * a), r * std::sin(2.0 * a), 0.4 * p - 0.2};
        s.rotation = {0.0, 1.0 * p, 0.0};
        break;
    }
    case GestureShape::zigzag: {
        // Rounded triangle wave: four strokes, corners softened by the arcsine of a clipped sine.
        const double y = (2.0 / kPi) * std::asin(0.97 * std::sin(2.0 * kPi * 2.0 * p - kPi / 2.0));
        s.position = {2.0 * p - 1.0, 0.5 * y, 0.1 * std::sin(kPi * p)};
        s.rotation = {0.3 * y, 0.0, 0.0};
        break;
    }
    case GestureShape::wave:
        s.position = {2.0 * p - 1.0, 0.4 * std::sin(1.5 * a), 0.15 * std::cos(a)};
        s.rotation = {0.4 * std::sin(1.5 * a), 0.0, 0.0};
        break;
    case GestureShape::square: {
        // Rounded square: tanh flattens the circle's sides and keeps every derivative bounded.
        const double c = std::cos(a), sn = std::sin(a), k = 2.5;
        s.position = {std::tanh(k * c) / std::tanh(k), std::tanh(k * sn) / std::tanh(k), 0.15 * sn};
        s.rotation = {0.0, 0.0, 1.2 * p};
        break;
    }
    case GestureShape::triangle: {
        const double r = 0.8 + 0.2 * std::cos(3.0 * a);
        s.position = {r * std::cos(a), r * std::sin(a), 0.15 * std::sin(3.0 * a + 0.5)};
        s.rotation = {0.0, 0.0, 1.0 * p};
        break;
    }
    case GestureShape::helix:
        s.position = {0.6 * std::cos(2.0 * a), 2.0 * p - 1.0, 0.6 * std::sin(2.0 * a)};
        s.rotation = {0.0, 1.5 * p, 0.0};
        break;
    case GestureShape::loop: {
        const double b = 3.0 * a;
        s.position = {2.0 * p - 1.0 - 0.3 * std::sin(b), 0.3 * (1.0 - std::cos(b)), 0.1 * std::sin(a)};
        s.rotation = {0.8 * p, 0.0, 0.0};
        break;
    }
    case GestureShape::free: {
        const FreeCurve c = free_curve(free_seed);
        s.position = bspline(c.points, p);
        s.rotation = bspline(c.turns, p);
        break;
    }
    }
    return s;
}

Performer make_performer(std::size_t index, std::uint64_t seed) {
    std::mt19937_64 rng(mix(mix(seed, 0x9e7f0ull), index));
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const auto range = [&](double lo, double hi) { return lo + (hi - lo) * u(rng); };
    Performer p;
    p.id = "p" + std::to_string(index + 1);
    p.size = range(0.12, 0.22);
    p.tempo = range(0.8, 1.25);
    p.tremor = range(0.3e-4, 0.8e-4);
    p.angular_tremor = range(0.3e-3, 0.8e-3);
    p.tremor_hz = range(4.0, 7.0);
    const glm::dquat yaw = glm::angleAxis(range(-kPi, kPi), glm::dvec3{0.0, 1.0, 0.0});
    p.grip = glm::normalize(yaw * quat_from_rotation_vector(range(0.0, 0.4) * random_unit(rng)));
    p.plane = glm::normalize(quat_from_rotation_vector(range(0.0, 0.3) * random_unit(rng)));
    p.origin = {range(-0.3, 0.3), range(0.9, 1.3), range(0.2, 0.5)};
    p.rate_jitter = range(0.0, 0.02);
    return p;
}

Gesture render_gesture(const Performer& performer, GestureShape shape, const Effort& effort, std::uint64_t seed,
                       const GestureParams& params) {
    if (!(params.rate_hz > 0.0) || !std::isfinite(params.rate_hz))
        throw Error("gesture rate must be positive (got " + std::to_string(params.rate_hz) + ")");
    if (!(params.padding_s >= 0.0) || !std::isfinite(params.padding_s))
        throw Error("gesture padding must be non-negative (got " + std::to_string(params.padding_s) + ")");
    const EffortRendering r = effort_rendering(effort);
    std::mt19937_64 rng(mix(seed, 0x6e57ull));
    std::uniform_real_distribution<double> u(0.0, 1.0), sym(-1.0, 1.0);

    Path path;
    path.shape = shape;
    if (shape == GestureShape::free) path.free = free_curve(mix(seed, 0xc0ffeeull));
    const double size_jitter = 1.0 + 0.08 * sym(rng);
    const double duration_jitter = 1.0 + 0.08 * sym(rng);
    const glm::dquat plane = glm::normalize(performer.plane * quat_from_rotation_vector(0.1 * u(rng) * random_unit(rng)));
    path.scale = performer.size * size_jitter * r.amplitude_scale;
    path.turn_scale = r.amplitude_scale;
    path.deviation = r.deviation;
    if (shape == GestureShape::helix) path.reference = {0.0, 1.0, 0.0};
    for (std::size_t i = 0; i < 3; ++i) {
        path.detour_turns[i] = random_unit(rng);
        path.detour_cycles[i] = (i == 1 ? 5.0 : 3.0) + 2.0 * u(rng);
        path.detour_phases[i] = 2.0 * kPi * u(rng);
    }
    // A band of [hz − 1, hz + 1] (at least 0.5 Hz) about the performer's tremor frequency.
    const double lo_hz = std::max(0.5, performer.tremor_hz - 1.0), hi_hz = performer.tremor_hz + 1.0;
    const Tremor tremor(rng, performer.tremor, lo_hz, hi_hz);
    const Tremor angular_tremor(rng, performer.angular_tremor, lo_hz, hi_hz);
    const ArcTables tables = arc_tables(path);

    const double motion = neutral_duration(shape) * performer.tempo * r.duration_factor * duration_jitter;
    const double t0 = params.padding_s;
    const double t1 = t0 + motion;
    const double dt = 1.0 / params.rate_hz;
    const auto n = static_cast<std::size_t>(std::ceil((t1 + params.padding_s) / dt)) + 1;
    const double jitter = std::clamp(performer.rate_jitter, 0.0, 0.45) * dt;

    Gesture g;
    g.performer = performer.id;
    g.shape = shape;
    g.effort = effort;
    g.track.id = params.track_id;
    g.track.samples.reserve(n);
    bool first_set = false, last_set = false;
    for (std::size_t i = 0; i < n; ++i) {
        const double t = static_cast<double>(i) * dt + (i > 0 ? jitter * sym(rng) : 0.0);
        const double progress = effort_progress(r, (t - t0) / motion);
        const double p = (1.0 - r.equi_affine_share) * invert(tables.euclidean, progress) +
                         r.equi_affine_share * invert(tables.affine, progress);
        const ShapePoint sp = path.at(p);
        Sample s;
        s.t = t;
        s.p = performer.origin + plane * sp.position + tremor.at(t);
        s.q = glm::normalize(plane * quat_from_rotation_vector(sp.rotation) * performer.grip * quat_from_rotation_vector(angular_tremor.at(t)));
        g.track.samples.push_back(s);
        if (t <= t0) g.first = i, first_set = true;
        if (!last_set && t >= t1) g.last = i, last_set = true;
    }
    if (!first_set) g.first = 0;
    if (!last_set) g.last = n - 1;
    return g;
}

void for_each_effort_gesture(const EffortDatasetParams& params,
                             const std::function<void(Gesture&&, std::size_t, std::size_t)>& visit) {
    const std::size_t per_drive = pattern_shapes().size() * params.repetitions + params.free_curves;
    const std::size_t total = params.performers * all_drives().size() * per_drive;
    std::size_t index = 0;
    for (std::size_t pi = 0; pi < params.performers; ++pi) {
        const Performer performer = make_performer(pi, params.seed);
        for (std::size_t di = 0; di < all_drives().size(); ++di) {
            const Effort effort = to_effort(all_drives()[di]);
            const auto render = [&](GestureShape shape, std::size_t k) {
                const std::uint64_t seed =
                    mix(mix(mix(mix(params.seed, pi), di), static_cast<std::uint64_t>(shape)), k);
                Gesture g = render_gesture(performer, shape, effort, seed, params.gesture);
                g.repetition = k;
                visit(std::move(g), index++, total);
            };
            for (const GestureShape shape : pattern_shapes())
                for (std::size_t k = 1; k <= params.repetitions; ++k)
                    render(shape, k);
            for (std::size_t k = 1; k <= params.free_curves; ++k)
                render(GestureShape::free, k);
        }
    }
}

std::vector<Gesture> synthesize_effort_dataset(const EffortDatasetParams& params) {
    std::vector<Gesture> out;
    for_each_effort_gesture(params, [&](Gesture&& g, std::size_t, std::size_t total) {
        out.reserve(total);
        out.push_back(std::move(g));
    });
    return out;
}

LabanDataset write_effort_dataset(const std::string& dir, const EffortDatasetParams& params,
                                  const std::function<void(std::size_t, std::size_t)>& progress) {
    namespace fs = std::filesystem;
    LabanDataset manifest;
    for_each_effort_gesture(params, [&](Gesture&& g, std::size_t index, std::size_t total) {
        const fs::path folder = fs::path(dir) / g.performer;
        std::error_code ec;
        fs::create_directories(folder, ec);
        if (ec) throw Error(Location{folder.string(), {}, {}, {}}, "cannot create the folder: " + ec.message());
        LabelledExample ex;
        ex.take = g.performer + "/" + gesture_stem(g) + ".smd.json";
        ex.path = (fs::path(dir) / ex.take).string();
        ex.track = g.track.id;
        ex.first = g.first;
        ex.last = g.last;
        ex.space = static_cast<int>(*g.effort.space);
        ex.time = static_cast<int>(*g.effort.time);
        ex.weight = static_cast<int>(*g.effort.weight);
        ex.performer = g.performer;
        ex.shape = shape_name(g.shape);
        Take take;
        take.rate_hz = params.gesture.rate_hz;
        take.device = "smd-synth";
        take.tracks.push_back(std::move(g.track));
        write_take(take, ex.path);
        manifest.examples.push_back(std::move(ex));
        if (progress) progress(index + 1, total);
    });
    write_laban_dataset(manifest, (fs::path(dir) / "dataset.json").string());
    return manifest;
}

std::string gesture_stem(const Gesture& gesture) {
    const Drive drive{sign_of(gesture.effort.space), sign_of(gesture.effort.time), sign_of(gesture.effort.weight)};
    return shape_name(gesture.shape) + "-" + drive_name(drive) + "-" + std::to_string(gesture.repetition);
}

} // namespace smd::laban
