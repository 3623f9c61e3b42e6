#pragma once
// Laban Effort values (docs/decisions.md#conventions), each in [-1, 1]; an absent factor is neutral (0).
//   space  +1 Direct / -1 Indirect      time  +1 Sudden / -1 Sustained
//   weight +1 Strong / -1 Light         flow  +1 Bound  / -1 Free

#include <optional>

namespace smd {

struct Effort {
    std::optional<double> space;
    std::optional<double> time;
    std::optional<double> weight;
    std::optional<double> flow;

    bool neutral() const noexcept { return !space && !time && !weight && !flow; }
    friend bool operator==(const Effort&, const Effort&) = default;
};

} // namespace smd
