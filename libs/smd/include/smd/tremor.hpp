#pragma once
// Band-limited tremor for synthesized doodles and gestures: per axis a sum of three sines of seeded
// amplitudes, frequencies and phases (a hand's physiological tremor is a narrow band of 8–12 Hz).

#include <glm/vec3.hpp>

#include <array>
#include <cmath>
#include <numbers>
#include <random>

namespace smd {

class Tremor {
public:
    Tremor() = default; // no tremor
    // Each of the 9 terms: amplitude / 3 × U(0.5, 1), frequency U(min_hz, max_hz), phase U(0, 2π),
    // drawn from `rng` in that order, axis by axis.
    Tremor(std::mt19937_64& rng, double amplitude, double min_hz, double max_hz) {
        std::uniform_real_distribution<double> freq(min_hz, max_hz), phase(0.0, 2.0 * std::numbers::pi),
            weight(0.5, 1.0);
        double rate2 = 0.0;
        for (auto& axis : m_terms) {
            double rate = 0.0;
            for (auto& term : axis) {
                term = {amplitude / 3.0 * weight(rng), 2.0 * std::numbers::pi * freq(rng), phase(rng)};
                rate += term[0] * term[1];
            }
            rate2 += rate * rate;
        }
        m_max_rate = std::sqrt(rate2);
    }
    glm::dvec3 at(double t) const {
        glm::dvec3 e{0.0};
        for (int a = 0; a < 3; ++a)
            for (const auto& term : m_terms[static_cast<std::size_t>(a)])
                e[a] += term[0] * std::sin(term[1] * t + term[2]);
        return e;
    }
    // A bound on the signal's speed |de/dt|, so per-sample increments are at most max_rate · Δt.
    double max_rate() const noexcept { return m_max_rate; }

private:
    std::array<std::array<std::array<double, 3>, 3>, 3> m_terms{};
    double m_max_rate = 0.0;
};

} // namespace smd
