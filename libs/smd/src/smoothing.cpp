// De-noising of trajectories, thesis §4.1.1: Laplacian smoothing (the thesis's choice), a
// Savitzky–Golay filter [Savitzky and Golay 1964] of any order below the window (third order in the
// thesis), and Laplacian smoothing of orientations on sign-consistent quaternions.
// Decisions: docs/decisions.md#411-spatial-motion-doodle
//
// Savitzky–Golay: the projection onto polynomials of degree `order` over the window is Q Qᵀ, with Q
// an orthonormal basis of the window's Vandermonde matrix (Gram–Schmidt, i.e. discrete Gram
// polynomials computed numerically); row e of Q Qᵀ is the convolution kernel that evaluates the
// fitted polynomial at window offset e. The centre row filters the interior; the other rows evaluate
// the first / last window's fit near the ends.
#include <smd/error.hpp>
#include <smd/smoothing.hpp>

#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec4.hpp>

namespace smd {
namespace {

void validate(const LaplacianParams& params) {
    if (params.iterations < 0)
        throw Error("Laplacian smoothing: iterations must be >= 0, got " + std::to_string(params.iterations));
    if (!(params.lambda > 0.0 && params.lambda <= 1.0))  // also rejects NaN
        throw Error("Laplacian smoothing: lambda must be in (0, 1], got " + std::to_string(params.lambda));
}

void validate(const SavitzkyGolayParams& params) {
    if (params.order < 0)
        throw Error("Savitzky-Golay: order must be >= 0, got " + std::to_string(params.order));
    if (params.window < 1 || params.window % 2 == 0)
        throw Error("Savitzky-Golay: window must be a positive odd number, got " + std::to_string(params.window));
    if (params.window <= params.order)
        throw Error("Savitzky-Golay: window (" + std::to_string(params.window) + ") must be greater than order (" +
                    std::to_string(params.order) + ")");
}

// Jacobi Laplacian iterations on any glm vector type; the end points never move.
template <typename Vec>
void laplacian_in_place(std::vector<Vec>& points, const LaplacianParams& params) {
    const std::size_t n = points.size();
    if (n < 3) return;
    std::vector<Vec> next = points;  // shares the fixed end points with `points`
    for (int iteration = 0; iteration < params.iterations; ++iteration) {
        for (std::size_t i = 1; i + 1 < n; ++i) {
            const Vec mean = 0.5 * (points[i - 1] + points[i + 1]);
            next[i] = points[i] + params.lambda * (mean - points[i]);
        }
        points.swap(next);
    }
}

// kernel[e * window + j]: weight of window sample j when evaluating the least-squares polynomial at
// window sample e.
std::vector<double> savitzky_golay_kernels(int window, int order) {
    const auto m = static_cast<std::size_t>(window);
    const auto k = static_cast<std::size_t>(order) + 1;
    const double half = 0.5 * static_cast<double>(window - 1);  // window is odd: a whole number
    const double scale = half > 0.0 ? 1.0 / half : 1.0;  // offsets in [-1, 1] keep the basis well conditioned

    // Columns of the Vandermonde matrix, orthonormalized by modified Gram–Schmidt (twice, for accuracy).
    std::vector<std::vector<double>> basis(k, std::vector<double>(m));
    for (std::size_t c = 0; c < k; ++c) {
        for (std::size_t r = 0; r < m; ++r) {
            const double x = (static_cast<double>(r) - half) * scale;
            basis[c][r] = std::pow(x, static_cast<double>(c));
        }
        for (int pass = 0; pass < 2; ++pass) {
            for (std::size_t prev = 0; prev < c; ++prev) {
                double dot = 0.0;
                for (std::size_t r = 0; r < m; ++r) dot += basis[c][r] * basis[prev][r];
                for (std::size_t r = 0; r < m; ++r) basis[c][r] -= dot * basis[prev][r];
            }
            double norm2 = 0.0;
            for (std::size_t r = 0; r < m; ++r) norm2 += basis[c][r] * basis[c][r];
            const double inv = 1.0 / std::sqrt(norm2);  // > 0: m > order distinct nodes
            for (std::size_t r = 0; r < m; ++r) basis[c][r] *= inv;
        }
    }

    std::vector<double> kernel(m * m, 0.0);
    for (std::size_t e = 0; e < m; ++e)
        for (std::size_t j = 0; j < m; ++j) {
            double sum = 0.0;
            for (std::size_t c = 0; c < k; ++c) sum += basis[c][e] * basis[c][j];
            kernel[e * m + j] = sum;
        }
    return kernel;
}

std::vector<glm::dvec3> positions_of(const Track& track) {
    std::vector<glm::dvec3> points;
    points.reserve(track.size());
    for (const Sample& s : track.samples) points.push_back(s.p);
    return points;
}

Track with_positions(const Track& track, const std::vector<glm::dvec3>& points) {
    Track out = track;
    for (std::size_t i = 0; i < out.samples.size(); ++i) out.samples[i].p = points[i];
    return out;
}

} // namespace

std::vector<glm::dvec3> smooth_laplacian(std::span<const glm::dvec3> points, const LaplacianParams& params) {
    validate(params);
    std::vector<glm::dvec3> out(points.begin(), points.end());
    laplacian_in_place(out, params);
    return out;
}

Track smooth_laplacian(const Track& track, const LaplacianParams& params) {
    return with_positions(track, smooth_laplacian(positions_of(track), params));
}

std::vector<glm::dvec3> smooth_savitzky_golay(std::span<const glm::dvec3> points, const SavitzkyGolayParams& params) {
    validate(params);
    std::vector<glm::dvec3> out(points.begin(), points.end());
    const std::size_t n = points.size();
    const auto m = static_cast<std::size_t>(params.window);
    if (n < m || m < 3) return out;  // too short to fit a window, or a window of one (the identity)

    const std::vector<double> kernel = savitzky_golay_kernels(params.window, params.order);
    const std::size_t half = m / 2;
    auto apply = [&](std::size_t row, std::size_t first) {
        glm::dvec3 sum{0.0};
        for (std::size_t j = 0; j < m; ++j) sum += kernel[row * m + j] * points[first + j];
        return sum;
    };
    for (std::size_t i = 0; i < n; ++i) {
        if (i < half)
            out[i] = apply(i, 0);  // first window's polynomial at offset i
        else if (i + half >= n)
            out[i] = apply(i - (n - m), n - m);  // last window's polynomial
        else
            out[i] = apply(half, i - half);
    }
    out.front() = points.front();
    out.back() = points.back();
    return out;
}

Track smooth_savitzky_golay(const Track& track, const SavitzkyGolayParams& params) {
    return with_positions(track, smooth_savitzky_golay(positions_of(track), params));
}

void make_sign_consistent(std::vector<Sample>& samples) {
    for (std::size_t i = 1; i < samples.size(); ++i)
        if (glm::dot(samples[i - 1].q, samples[i].q) < 0.0) samples[i].q = -samples[i].q;
}

// The smoothed quaternions are returned in the hemisphere of the corresponding input sample, so the
// end points are bit-identical and a sign-consistent input stays sign-consistent.
Track smooth_orientations(const Track& track, const LaplacianParams& params) {
    validate(params);
    Track out = track;
    const std::size_t n = out.samples.size();
    if (n < 3 || params.iterations == 0) return out;

    // Sign-consistent components, as make_sign_consistent would leave them.
    std::vector<glm::dvec4> components(n);
    glm::dquat previous = track.samples[0].q;
    for (std::size_t i = 0; i < n; ++i) {
        glm::dquat q = track.samples[i].q;
        if (glm::dot(previous, q) < 0.0) q = -q;
        components[i] = glm::dvec4(q.x, q.y, q.z, q.w);
        previous = q;
    }
    laplacian_in_place(components, params);
    for (std::size_t i = 1; i + 1 < n; ++i) {
        const glm::dvec4& c = components[i];
        // Averages of sign-consistent unit quaternions stay far from zero (each step is < 90° in
        // quaternion space), so the normalization is safe; fall back to the input in the limit case.
        const double norm = glm::length(c);
        glm::dquat q = norm > 1e-12 ? glm::dquat(c.w / norm, c.x / norm, c.y / norm, c.z / norm) : track.samples[i].q;
        if (glm::dot(q, track.samples[i].q) < 0.0) q = -q;
        out.samples[i].q = q;
    }
    return out;
}

} // namespace smd
