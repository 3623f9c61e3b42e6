#pragma once
// The rows of one Factor's training: of a row-major table (F values a row) with a label a row, the
// rows whose label is not 0 (0 = the row does not label this Factor). Private to libs/laban.
#include <smd/laban/naive_bayes.hpp> // Examples

#include <cstddef>
#include <span>

namespace smd::laban::detail {

inline Examples labelled_rows(std::span<const double> values, std::size_t features, std::span<const int> labels) {
    Examples e;
    e.features = features;
    for (std::size_t r = 0; r < labels.size(); ++r) {
        if (labels[r] == 0) continue;
        e.values.insert(e.values.end(), values.begin() + std::ptrdiff_t(r * features),
                        values.begin() + std::ptrdiff_t((r + 1) * features));
        e.labels.push_back(labels[r]);
    }
    return e;
}

} // namespace smd::laban::detail
