#pragma once
// Unique names within one file (nodes, characters, animations, clips): "walk", "walk_2", "walk_3"...

#include <set>
#include <string>

namespace smd::animation {

// `base` if it is not in `taken`, else the first of base_2, base_3, … that is not; it joins `taken`.
inline std::string unique_name(const std::string& base, std::set<std::string>& taken) {
    std::string candidate = base;
    for (int k = 2; taken.count(candidate) > 0; ++k)
        candidate = base + "_" + std::to_string(k);
    taken.insert(candidate);
    return candidate;
}

} // namespace smd::animation
