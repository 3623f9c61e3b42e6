// Contact-preserving trajectory deformation, thesis §6.2.2 eq. 6.4–6.7: what is minimized and why
// it is solved by Gauss–Newton: contact_deform.hpp.
#include <smd/animation/contact_deform.hpp>

#include <smd/error.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <glm/geometric.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace smd::animation {

namespace {

constexpr double kBetaEpsilon = 1e-9; // β = √(‖c‖² + ε²): smooth where the three points are collinear

// (α_i, β_i) of eq. 6.4–6.6 from p_{i−1}, p_i, p_{i+1}.
std::array<double, 2> alpha_beta(const glm::dvec3& prev, const glm::dvec3& p, const glm::dvec3& next) {
    const glm::dvec3 chord = next - prev;
    const double length = glm::length(chord);
    const glm::dvec3 a = length > 1e-12 ? chord / length : glm::dvec3(0.0);
    const glm::dvec3 d = p - prev;
    const glm::dvec3 c = glm::cross(d, a);
    return {glm::dot(d, a), std::sqrt(glm::dot(c, c) + kBetaEpsilon * kBetaEpsilon)};
}

struct Problem {
    std::span<const glm::dvec3> original;
    std::span<const ContactTarget> targets;
    const ContactDeformParams& params;
    std::vector<std::array<double, 2>> shape; // (α⁰, β⁰) per interior point

    std::size_t n() const { return original.size(); }
    std::size_t rows() const { return 2 * (n() - 2) + 3 * targets.size() + 6 + 3 * n(); }

    // The residuals r (cost = Σ r²).
    Eigen::VectorXd residuals(const std::vector<glm::dvec3>& p) const {
        Eigen::VectorXd r(static_cast<Eigen::Index>(rows()));
        Eigen::Index k = 0;
        for (std::size_t i = 1; i + 1 < n(); ++i) {
            const auto ab = alpha_beta(p[i - 1], p[i], p[i + 1]);
            r[k++] = shape[i - 1][0] - ab[0];
            r[k++] = shape[i - 1][1] - ab[1];
        }
        const double g = std::sqrt(params.gamma), w = std::sqrt(params.anchor);
        for (const ContactTarget& t : targets)
            for (int c = 0; c < 3; ++c)
                r[k++] = g * (p[t.frame][c] - t.target[c]);
        for (int c = 0; c < 3; ++c) {
            r[k++] = w * (p.front()[c] - original.front()[c]);
            r[k++] = w * (p.back()[c] - original.back()[c]);
        }
        const double mu = std::sqrt(params.rest);
        for (std::size_t i = 0; i < n(); ++i)
            for (int c = 0; c < 3; ++c)
                r[k++] = mu * (p[i][c] - original[i][c]);
        return r;
    }

    // The Jacobian of the residuals, row by row (each (α, β) row touches three points' 9 coordinates).
    using Row = std::vector<std::pair<Eigen::Index, double>>;
    std::vector<Row> jacobian(const std::vector<glm::dvec3>& p) const {
        std::vector<Row> j(rows());
        std::size_t k = 0;
        for (std::size_t i = 1; i + 1 < n(); ++i, k += 2) {
            std::array<glm::dvec3, 3> q = {p[i - 1], p[i], p[i + 1]};
            const double h = 1e-7 * std::max(1.0, glm::length(q[2] - q[0]));
            for (std::size_t m = 0; m < 3; ++m)
                for (int c = 0; c < 3; ++c) {
                    const double keep = q[m][c];
                    q[m][c] = keep + h;
                    const auto plus = alpha_beta(q[0], q[1], q[2]);
                    q[m][c] = keep - h;
                    const auto minus = alpha_beta(q[0], q[1], q[2]);
                    q[m][c] = keep;
                    const auto col = static_cast<Eigen::Index>(3 * (i - 1 + m) + static_cast<std::size_t>(c));
                    // r = shape − (α, β): the derivative's sign flips.
                    j[k].emplace_back(col, -(plus[0] - minus[0]) / (2.0 * h));
                    j[k + 1].emplace_back(col, -(plus[1] - minus[1]) / (2.0 * h));
                }
        }
        const double g = std::sqrt(params.gamma), w = std::sqrt(params.anchor);
        for (const ContactTarget& t : targets)
            for (int c = 0; c < 3; ++c)
                j[k++].emplace_back(static_cast<Eigen::Index>(3 * t.frame + static_cast<std::size_t>(c)), g);
        const auto last = static_cast<Eigen::Index>(3 * (n() - 1));
        for (int c = 0; c < 3; ++c) {
            j[k++].emplace_back(c, w);
            j[k++].emplace_back(last + c, w);
        }
        const double mu = std::sqrt(params.rest);
        for (Eigen::Index col = 0; col < static_cast<Eigen::Index>(3 * n()); ++col)
            j[k++].emplace_back(col, mu);
        return j;
    }

    // Jᵀr.
    Eigen::VectorXd gradient(const std::vector<Row>& j, const Eigen::VectorXd& r) const {
        Eigen::VectorXd out = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(3 * n()));
        for (std::size_t k = 0; k < j.size(); ++k)
            for (const auto& [col, v] : j[k])
                out[col] += v * r[static_cast<Eigen::Index>(k)];
        return out;
    }

    // JᵀJ, from the rows' few entries (banded, 9 wide).
    Eigen::MatrixXd normal(const std::vector<Row>& j) const {
        const auto size = static_cast<Eigen::Index>(3 * n());
        Eigen::MatrixXd out = Eigen::MatrixXd::Zero(size, size);
        for (const Row& row : j)
            for (const auto& [a, va] : row)
                for (const auto& [b, vb] : row)
                    out(a, b) += va * vb;
        return out;
    }
};

Problem make_problem(std::span<const glm::dvec3> points, std::span<const ContactTarget> targets,
                     const ContactDeformParams& params) {
    if (points.size() < 3) throw Error("contact deformation needs at least 3 trajectory points");
    for (const glm::dvec3& p : points)
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            throw Error("contact deformation: a trajectory point is not finite");
    for (const ContactTarget& t : targets) {
        if (t.frame >= points.size())
            throw Error("contact deformation: target frame " + std::to_string(t.frame) + " is outside the " +
                        std::to_string(points.size()) + "-point trajectory");
        if (!std::isfinite(t.target.x) || !std::isfinite(t.target.y) || !std::isfinite(t.target.z))
            throw Error("contact deformation: a target is not finite");
    }
    if (!(params.gamma > 0.0) || !(params.anchor >= 0.0) || !(params.rest >= 0.0) || !std::isfinite(params.gamma) ||
        !std::isfinite(params.anchor) || !std::isfinite(params.rest))
        throw Error("contact deformation: weights must be positive");
    Problem problem{points, targets, params, {}};
    for (std::size_t i = 1; i + 1 < points.size(); ++i)
        problem.shape.push_back(alpha_beta(points[i - 1], points[i], points[i + 1]));
    return problem;
}

void apply(std::vector<glm::dvec3>& p, const Eigen::VectorXd& delta, double scale) {
    for (std::size_t i = 0; i < p.size(); ++i)
        for (int c = 0; c < 3; ++c)
            p[i][c] += scale * delta[static_cast<Eigen::Index>(3 * i + static_cast<std::size_t>(c))];
}

ContactDeformResult finish(const Problem& problem, std::vector<glm::dvec3> p, double initial, std::size_t iterations) {
    ContactDeformResult out;
    out.initial_cost = initial;
    out.cost = problem.residuals(p).squaredNorm();
    out.iterations = iterations;
    for (const ContactTarget& t : problem.targets)
        out.contact_error = std::max(out.contact_error, glm::length(p[t.frame] - t.target));
    out.points = std::move(p);
    return out;
}

} // namespace

double contact_cost(std::span<const glm::dvec3> original, std::span<const glm::dvec3> points,
                    std::span<const ContactTarget> targets, const ContactDeformParams& params) {
    if (points.size() != original.size()) throw Error("contact_cost: the trajectories differ in length");
    const Problem problem = make_problem(original, targets, params);
    return problem.residuals(std::vector<glm::dvec3>(points.begin(), points.end())).squaredNorm();
}

ContactDeformResult deform_to_contacts(std::span<const glm::dvec3> points, std::span<const ContactTarget> targets,
                                       const ContactDeformParams& params) {
    const Problem problem = make_problem(points, targets, params);
    std::vector<glm::dvec3> p(points.begin(), points.end());
    Eigen::VectorXd r = problem.residuals(p);
    double cost = r.squaredNorm();
    const double initial = cost;
    double lambda = 1e-6;
    std::size_t iterations = 0;
    while (iterations < params.max_iterations && cost > 0.0) {
        ++iterations;
        const std::vector<Problem::Row> j = problem.jacobian(p);
        const Eigen::MatrixXd normal = problem.normal(j);
        const Eigen::VectorXd gradient = problem.gradient(j, r);
        bool improved = false;
        for (int attempt = 0; attempt < 12 && !improved; ++attempt) {
            Eigen::MatrixXd damped = normal;
            for (Eigen::Index d = 0; d < damped.rows(); ++d)
                damped(d, d) += lambda * (1.0 + normal(d, d));
            const Eigen::LLT<Eigen::MatrixXd> solver(damped);
            if (solver.info() != Eigen::Success) {
                lambda *= 10.0;
                continue;
            }
            const Eigen::VectorXd delta = solver.solve(-gradient);
            std::vector<glm::dvec3> trial = p;
            apply(trial, delta, 1.0);
            const Eigen::VectorXd r_trial = problem.residuals(trial);
            const double c_trial = r_trial.squaredNorm();
            if (c_trial < cost) {
                improved = true;
                const double gain = cost - c_trial;
                p = std::move(trial);
                r = r_trial;
                cost = c_trial;
                lambda = std::max(lambda / 3.0, 1e-12);
                if (gain <= params.tolerance * std::max(cost, 1e-300)) return finish(problem, std::move(p), initial, iterations);
            } else {
                lambda *= 4.0;
            }
        }
        if (!improved) break; // no step lowers the cost: a minimum
    }
    return finish(problem, std::move(p), initial, iterations);
}

ContactDeformResult deform_to_contacts_descent(std::span<const glm::dvec3> points,
                                               std::span<const ContactTarget> targets,
                                               const ContactDeformParams& params) {
    const Problem problem = make_problem(points, targets, params);
    std::vector<glm::dvec3> p(points.begin(), points.end());
    const double initial = problem.residuals(p).squaredNorm();
    std::size_t iterations = 0;
    for (; iterations < params.max_iterations; ++iterations) {
        const Eigen::VectorXd r = problem.residuals(p);
        const Eigen::VectorXd gradient = 2.0 * problem.gradient(problem.jacobian(p), r);
        apply(p, gradient, -params.step);
    }
    return finish(problem, std::move(p), initial, iterations);
}

glm::dvec3 linked_target(std::span<const glm::dvec3> targets, LinkPolicy policy) {
    if (targets.empty()) throw Error("linked_target: no target");
    if (policy == LinkPolicy::first) return targets.front();
    glm::dvec3 sum(0.0);
    for (const glm::dvec3& t : targets)
        sum += t;
    return sum / static_cast<double>(targets.size());
}

} // namespace smd::animation
