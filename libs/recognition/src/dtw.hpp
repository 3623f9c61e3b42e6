#pragma once
// Dynamic time warping, shared by learning (the mean doodle, learn.cpp) and the template check
// (templates.cpp): the cumulative cost table and the back-tracked matching.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace smd::recognition::detail {

// Cell (i, j), 1 ≤ i ≤ n, 1 ≤ j ≤ m: the least sum of point costs over monotone paths from (1, 1)
// to (i, j) by steps (1, 0), (0, 1), (1, 1); +∞ outside the band; (0, 0) = 0.
class DtwTable {
public:
    DtwTable(std::size_t n, std::size_t m)
        : m_n(n), m_m(m), m_cost((n + 1) * (m + 1), std::numeric_limits<double>::infinity()) {
        at(0, 0) = 0.0;
    }
    double& at(std::size_t i, std::size_t j) { return m_cost[i * (m_m + 1) + j]; }
    double at(std::size_t i, std::size_t j) const { return m_cost[i * (m_m + 1) + j]; }
    std::size_t rows() const { return m_n; }
    std::size_t columns() const { return m_m; }
    double total() const { return at(m_n, m_m); }

    // The matched pairs (i − 1, j − 1) of the cheapest path, from the end back to the start; ties
    // go to the diagonal, then to the step that shortens the first sequence.
    template <class Visit>
    void backtrack(Visit&& visit) const {
        std::size_t i = m_n, j = m_m;
        while (i > 0 && j > 0) {
            visit(i - 1, j - 1);
            const double diagonal = at(i - 1, j - 1), up = at(i - 1, j), left = at(i, j - 1);
            if (diagonal <= up && diagonal <= left) {
                --i;
                --j;
            } else if (up <= left) {
                --i;
            } else {
                --j;
            }
        }
    }

private:
    std::size_t m_n, m_m;
    std::vector<double> m_cost;
};

// The table of sequences of n and m elements with point cost `cost(i, j)` (0-based), within a band of
// `half_width` cells either side of the diagonal i·m/n (+∞: the whole table).
template <class Cost>
DtwTable dtw_table(std::size_t n, std::size_t m, double half_width, Cost&& cost) {
    DtwTable table(n, m);
    constexpr double kInf = std::numeric_limits<double>::infinity();
    for (std::size_t i = 1; i <= n; ++i) {
        std::size_t lo = 1, hi = m;
        if (half_width < kInf) {
            const double centre = static_cast<double>(i) * static_cast<double>(m) / static_cast<double>(n);
            lo = static_cast<std::size_t>(std::max(1.0, std::floor(centre - half_width)));
            hi = static_cast<std::size_t>(std::min(static_cast<double>(m), std::ceil(centre + half_width)));
        }
        for (std::size_t j = lo; j <= hi; ++j) {
            const double best = std::min({table.at(i - 1, j), table.at(i, j - 1), table.at(i - 1, j - 1)});
            if (best < kInf) table.at(i, j) = best + cost(i - 1, j - 1);
        }
    }
    return table;
}

} // namespace smd::recognition::detail
