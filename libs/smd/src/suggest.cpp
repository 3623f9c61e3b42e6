// "Did you mean" (suggest.hpp): the optimal-string-alignment distance (Damerau's four edits, each
// substring edited once; Boytsov 2011's "restricted" form), which is what typing slips are, and the
// threshold that keeps suggestions plausible.
#include <smd/suggest.hpp>

#include <algorithm>
#include <numeric>
#include <utility>

namespace smd {

namespace {

char fold(char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; }

} // namespace

std::size_t edit_distance(std::string_view a, std::string_view b) {
    const std::size_t n = a.size();
    const std::size_t m = b.size();
    // Three rows of the (n + 1) × (m + 1) table: the swap looks two rows back.
    std::vector<std::size_t> before(m + 1), previous(m + 1), current(m + 1);
    std::iota(previous.begin(), previous.end(), std::size_t{0});
    for (std::size_t i = 1; i <= n; ++i) {
        current[0] = i;
        for (std::size_t j = 1; j <= m; ++j) {
            const std::size_t cost = fold(a[i - 1]) == fold(b[j - 1]) ? 0 : 1;
            std::size_t best = std::min({previous[j] + 1, current[j - 1] + 1, previous[j - 1] + cost});
            if (i > 1 && j > 1 && fold(a[i - 1]) == fold(b[j - 2]) && fold(a[i - 2]) == fold(b[j - 1]))
                best = std::min(best, before[j - 2] + 1);
            current[j] = best;
        }
        std::swap(before, previous);
        std::swap(previous, current);
    }
    return previous[m];
}

std::vector<std::string> nearest_names(std::string_view wanted, std::span<const std::string> known,
                                       std::size_t max_count) {
    const std::size_t limit = std::max<std::size_t>(1, wanted.size() / 3);
    std::vector<std::pair<std::size_t, std::size_t>> near; // (distance, index in known)
    for (std::size_t k = 0; k < known.size(); ++k) {
        if (known[k] == wanted) continue;
        const std::size_t d = edit_distance(wanted, known[k]);
        if (d <= limit) near.emplace_back(d, k);
    }
    std::stable_sort(near.begin(), near.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    std::vector<std::string> out;
    out.reserve(std::min(near.size(), max_count));
    for (const auto& [distance, k] : near) {
        if (out.size() == max_count) break;
        if (std::find(out.begin(), out.end(), known[k]) == out.end()) out.push_back(known[k]);
    }
    return out;
}

std::string did_you_mean(std::string_view wanted, std::span<const std::string> known) {
    const std::vector<std::string> near = nearest_names(wanted, known);
    if (near.empty()) return {};
    std::string out = "did you mean ";
    for (std::size_t k = 0; k < near.size(); ++k) {
        if (k > 0) out += k + 1 == near.size() ? " or " : ", ";
        out += "'" + near[k] + "'";
    }
    return out + "?";
}

std::string quoted_list(std::span<const std::string> names, std::size_t max_count) {
    const std::size_t shown = std::min(names.size(), max_count);
    std::string out;
    for (std::size_t k = 0; k < shown; ++k)
        out += (k == 0 ? "'" : ", '") + names[k] + "'";
    if (shown < names.size()) out += " and " + std::to_string(names.size() - shown) + " more";
    return out;
}

} // namespace smd
