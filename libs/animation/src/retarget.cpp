// Humanoid retargeting (retarget.hpp): the map found by partition and names, and each frame played
// by turning the target's joints in the world as the source's turn from their rests.

#include <smd/animation/retarget.hpp>

#include "operators_internal.hpp"

#include <smd/animation/attachments.hpp>
#include <smd/animation/ik.hpp>
#include <smd/animation/pose.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <limits>
#include <numbers>

namespace smd::animation {

namespace {

// A joint name's words, lower case: namespaces ("mixamorig:", "Armature|") dropped, split at
// separators, at lower→upper case changes and before digits ("LeftForeArm" → left fore arm,
// "upper_arm.L" → upper arm l, "Palm2.L" → palm 2 l).
std::vector<std::string> words_of(const std::string& name) {
    std::string s = name;
    if (const auto cut = s.find_last_of(":|"); cut != std::string::npos) s = s.substr(cut + 1);
    std::vector<std::string> out;
    std::string word;
    const auto flush = [&] {
        if (!word.empty()) out.push_back(word);
        word.clear();
    };
    for (std::size_t i = 0; i < s.size(); ++i) {
        const auto c = static_cast<unsigned char>(s[i]);
        if (!std::isalnum(c)) {
            flush();
            continue;
        }
        if (i > 0) {
            const auto p = static_cast<unsigned char>(s[i - 1]);
            if ((std::isupper(c) && std::islower(p)) || (std::isdigit(c) && !std::isdigit(p)) ||
                (!std::isdigit(c) && std::isdigit(p)))
                flush();
        }
        word += static_cast<char>(std::tolower(c));
    }
    flush();
    // Rig prefixes carry nothing.
    static const char* const prefixes[] = {"mixamorig", "bip", "bip01", "bip001", "def", "org", "mch", "valvebiped"};
    while (!out.empty() && std::find(std::begin(prefixes), std::end(prefixes), out.front()) != std::end(prefixes))
        out.erase(out.begin());
    while (!out.empty() && !out.front().empty() && std::isdigit(static_cast<unsigned char>(out.front()[0])))
        out.erase(out.begin()); // "Bip01" split as bip 01
    return out;
}

const std::map<std::string, LimbBone>& limb_names() {
    static const std::map<std::string, LimbBone> names{
        {"shoulder", LimbBone::shoulder},   {"clavicle", LimbBone::shoulder},  {"collar", LimbBone::shoulder},
        {"collarbone", LimbBone::shoulder}, {"arm", LimbBone::upper_arm},      {"upperarm", LimbBone::upper_arm},
        {"uparm", LimbBone::upper_arm},     {"forearm", LimbBone::lower_arm},  {"lowerarm", LimbBone::lower_arm},
        {"elbow", LimbBone::lower_arm},     {"hand", LimbBone::hand},          {"wrist", LimbBone::hand},
        {"palm", LimbBone::hand},           {"fist", LimbBone::hand},          {"upleg", LimbBone::upper_leg},
        {"upperleg", LimbBone::upper_leg},  {"thigh", LimbBone::upper_leg},    {"hip", LimbBone::upper_leg},
        {"leg", LimbBone::lower_leg},       {"lowerleg", LimbBone::lower_leg}, {"lowleg", LimbBone::lower_leg},
        {"shin", LimbBone::lower_leg},      {"calf", LimbBone::lower_leg},     {"knee", LimbBone::lower_leg},
        {"foot", LimbBone::foot},           {"ankle", LimbBone::foot},         {"toe", LimbBone::toe},
        {"toes", LimbBone::toe},            {"toebase", LimbBone::toe},        {"ball", LimbBone::toe}};
    return names;
}

glm::dquat rotation_of(const glm::dmat4& m) {
    glm::dmat3 r(m);
    for (int c = 0; c < 3; ++c)
        r[c] /= std::max(glm::length(r[c]), 1e-300);
    return glm::normalize(glm::quat_cast(r));
}

// The shortest rotation taking direction a onto b (identity for degenerate ones).
glm::dquat arc(glm::dvec3 a, glm::dvec3 b) {
    const double la = glm::length(a), lb = glm::length(b);
    if (la < 1e-9 || lb < 1e-9) return {1.0, 0.0, 0.0, 0.0};
    a /= la;
    b /= lb;
    const double d = glm::dot(a, b);
    if (d > 1.0 - 1e-12) return {1.0, 0.0, 0.0, 0.0};
    if (d < -1.0 + 1e-12) {
        glm::dvec3 axis = glm::cross(a, glm::dvec3(1, 0, 0));
        if (glm::length(axis) < 1e-6) axis = glm::cross(a, glm::dvec3(0, 1, 0));
        return glm::angleAxis(std::numbers::pi, glm::normalize(axis));
    }
    return glm::normalize(glm::dquat(1.0 + d, glm::cross(a, b)));
}

// The joint whose rest the bone of `joint` points to: the role's next joint, else its first child.
std::optional<std::size_t> next_of(const Skeleton& skeleton, const HumanoidMap& map, std::size_t joint) {
    const auto first_child = [&](std::size_t j) -> std::optional<std::size_t> {
        const std::vector<std::size_t> c = skeleton.children(j);
        if (c.empty()) return std::nullopt;
        return c.front();
    };
    if (joint == map.pelvis) return map.spine.empty() ? std::optional<std::size_t>(map.head) : map.spine.front();
    for (std::size_t i = 0; i < map.spine.size(); ++i)
        if (map.spine[i] == joint) return i + 1 < map.spine.size() ? map.spine[i + 1] : map.head;
    if (joint == map.head) return std::nullopt; // the head keeps its own frame (no aim)
    for (const auto& side : map.limbs)
        for (std::size_t b = 0; b < limb_bone_count; ++b)
            if (side[b] == joint) {
                // The chain: shoulder → upper arm → lower arm → hand; upper leg → lower leg → foot → toe.
                const std::size_t last = b <= std::size_t(LimbBone::hand) ? std::size_t(LimbBone::hand)
                                                                          : std::size_t(LimbBone::toe);
                for (std::size_t n = b + 1; n <= last; ++n)
                    if (side[n]) return side[n];
                return first_child(joint);
            }
    return first_child(joint);
}

} // namespace

const char* to_string(LimbBone bone) noexcept {
    switch (bone) {
    case LimbBone::shoulder: return "shoulder";
    case LimbBone::upper_arm: return "upper arm";
    case LimbBone::lower_arm: return "lower arm";
    case LimbBone::hand: return "hand";
    case LimbBone::upper_leg: return "upper leg";
    case LimbBone::lower_leg: return "lower leg";
    case LimbBone::foot: return "foot";
    case LimbBone::toe: return "toe";
    }
    return "?";
}

std::optional<std::pair<std::size_t, LimbBone>> limb_of_name(const std::string& name) {
    std::vector<std::string> words = words_of(name);
    std::optional<std::size_t> side;
    std::vector<std::string> rest;
    for (const std::string& w : words) {
        if (w == "l" || w == "left") {
            if (side && *side != 0) return std::nullopt;
            side = 0;
        } else if (w == "r" || w == "right") {
            if (side && *side != 1) return std::nullopt;
            side = 1;
        } else if (!std::isdigit(static_cast<unsigned char>(w[0]))) {
            rest.push_back(w);
        }
    }
    if (!side || rest.empty()) return std::nullopt;
    std::string base;
    for (const std::string& w : rest)
        base += w;
    const auto it = limb_names().find(base);
    if (it != limb_names().end()) return std::pair{*side, it->second};
    // One-letter suffixes name a hand's parts ("PalmP.L", "PalmI.L"): a palm all the same.
    if (base.size() == 5 && base.starts_with("palm")) return std::pair{*side, LimbBone::hand};
    return std::nullopt;
}

std::optional<HumanoidMap> find_humanoid(const Skeleton& skeleton, const SkeletonPartition& partition,
                                         std::string* why) {
    HumanoidMap map;
    map.pelvis = partition.pelvis;
    map.head = partition.head;
    for (int j = skeleton.joints[partition.head].parent; j >= 0 && std::size_t(j) != partition.pelvis;
         j = skeleton.joints[std::size_t(j)].parent)
        map.spine.insert(map.spine.begin(), std::size_t(j));
    // Limbs by name; where a role matches several joints (a hand's palms), the one whose parent is the
    // role before it wins, else the first.
    std::array<std::array<std::vector<std::size_t>, limb_bone_count>, 2> found;
    std::array<std::array<bool, limb_bone_count>, 2> given{};
    // An override's roles (partition.limbs, from smd-partition/1) win over names.
    for (const auto& [role, joint] : partition.limbs)
        for (std::size_t side = 0; side < 2; ++side)
            for (std::size_t b = 0; b < limb_bone_count; ++b)
                if (role == std::string(side == 0 ? "left " : "right ") + to_string(LimbBone(b))) {
                    found[side][b] = {joint};
                    given[side][b] = true;
                }
    for (std::size_t j = 0; j < skeleton.size(); ++j)
        if (const auto limb = limb_of_name(skeleton.joints[j].name))
            if (!given[limb->first][std::size_t(limb->second)]) found[limb->first][std::size_t(limb->second)].push_back(j);
    std::string missing;
    for (std::size_t side = 0; side < 2; ++side)
        for (std::size_t b = 0; b < limb_bone_count; ++b) {
            const std::vector<std::size_t>& c = found[side][b];
            if (c.empty()) {
                const bool required = b == std::size_t(LimbBone::upper_arm) || b == std::size_t(LimbBone::lower_arm) ||
                                      b == std::size_t(LimbBone::upper_leg) || b == std::size_t(LimbBone::lower_leg);
                if (required)
                    missing += std::string(missing.empty() ? "" : ", ") + (side == 0 ? "left " : "right ") +
                               to_string(LimbBone(b));
                continue;
            }
            std::size_t pick = c.front();
            if (b > 0 && map.limbs[side][b - 1])
                for (const std::size_t j : c)
                    if (skeleton.joints[j].parent == int(*map.limbs[side][b - 1])) {
                        pick = j;
                        break;
                    }
            map.limbs[side][b] = pick;
        }
    if (!missing.empty()) {
        if (why)
            *why = "no joint named as a " + missing +
                   " (e.g. LeftForeArm, LowerArm.L, leftLowerArm, forearm.L; or name them in a partition override's "
                   "\"limbs\", smd-partition/1)";
        return std::nullopt;
    }
    return map;
}

Retargeter::Retargeter(RetargetCharacter source, RetargetCharacter target, RetargetParams params)
    : m_source(std::move(source)), m_target(std::move(target)), m_params(params) {
    const HumanoidMap& s = m_source.map;
    const HumanoidMap& t = m_target.map;
    m_pairs.emplace_back(t.pelvis, s.pelvis);
    for (std::size_t i = 0; i < t.spine.size(); ++i) {
        if (s.spine.empty()) break;
        const double u = double(i + 1) / double(t.spine.size() + 1);
        const auto k = std::size_t(std::clamp(std::lround(u * double(s.spine.size() + 1)) - 1, 0L,
                                              long(s.spine.size()) - 1));
        m_pairs.emplace_back(t.spine[i], s.spine[k]);
    }
    m_pairs.emplace_back(t.head, s.head);
    for (std::size_t side = 0; side < 2; ++side)
        for (std::size_t b = 0; b < limb_bone_count; ++b)
            if (t.limbs[side][b] && s.limbs[side][b]) m_pairs.emplace_back(*t.limbs[side][b], *s.limbs[side][b]);
    std::sort(m_pairs.begin(), m_pairs.end()); // target parents first

    std::vector<glm::dmat4> sw(m_source.skeleton->size()), tw(m_target.skeleton->size());
    forward_kinematics(*m_source.skeleton, rest_pose(*m_source.skeleton), sw, m_source.placement);
    forward_kinematics(*m_target.skeleton, rest_pose(*m_target.skeleton), tw, m_target.placement);
    const auto position = [](const std::vector<glm::dmat4>& w, std::size_t j) { return glm::dvec3(w[j][3]); };
    for (const auto& [tj, sj] : m_pairs) {
        m_source_rest.push_back(rotation_of(sw[sj]));
        m_target_rest.push_back(rotation_of(tw[tj]));
        const auto sn = next_of(*m_source.skeleton, s, sj), tn = next_of(*m_target.skeleton, t, tj);
        m_align.push_back(sn && tn ? arc(position(tw, *tn) - position(tw, tj), position(sw, *sn) - position(sw, sj))
                                   : glm::dquat(1.0, 0.0, 0.0, 0.0));
    }
    m_source_pelvis = position(sw, s.pelvis);
    m_target_pelvis = position(tw, t.pelvis);
    // The rest feet's height (the lowest foot joint; the ground when there is none).
    const auto rest_feet = [&](const HumanoidMap& m, const std::vector<glm::dmat4>& w) {
        double y = std::numeric_limits<double>::infinity();
        for (const auto& side : m.limbs)
            if (const auto foot = side[std::size_t(LimbBone::foot)]) y = std::min(y, w[*foot][3].y);
        return std::isfinite(y) ? y : 0.0;
    };
    m_source_feet = rest_feet(s, sw);
    {
        // The target's feet at rest as its helpers are held (a root-level IK foot sits at its place).
        std::vector<Transform> rest = rest_pose(*m_target.skeleton);
        keep_attached(*m_target.skeleton, m_target.attachments, rest);
        forward_kinematics(*m_target.skeleton, rest, tw, m_target.placement);
        m_target_feet = rest_feet(t, tw);
        forward_kinematics(*m_target.skeleton, rest_pose(*m_target.skeleton), tw, m_target.placement);
    }
    m_ratio = m_source_pelvis.y > 1e-9 ? m_target_pelvis.y / m_source_pelvis.y : 1.0;
}

Clip Retargeter::retarget(const Clip& source, RetargetReport* report) const {
    RetargetReport local_report;
    RetargetReport& r = report != nullptr ? *report : local_report;
    r = {};
    const Skeleton& ts = *m_target.skeleton;
    const std::size_t n = ts.size();
    Clip out(source.name, n, source.frame_count(), source.rate_hz);
    std::vector<glm::dmat4> sw(m_source.skeleton->size()), tw(n);
    std::vector<std::optional<std::size_t>> pair_of(n);
    for (std::size_t k = 0; k < m_pairs.size(); ++k)
        pair_of[m_pairs[k].first] = k;
    // Unmapped joints the source has by the same name (fingers, a jaw) turn locally as it turns
    // them from its rest; the others keep their rest.
    std::vector<std::optional<std::size_t>> same(n);
    for (std::size_t j = 0; j < n; ++j)
        if (!pair_of[j]) same[j] = m_source.skeleton->find(ts.joints[j].name);
    for (std::size_t f = 0; f < source.frame_count(); ++f) {
        forward_kinematics(*m_source.skeleton, source.frame(f), sw, m_source.placement);
        std::span<Transform> local = out.frame(f);
        for (std::size_t j = 0; j < n; ++j) {
            const int parent = ts.joints[j].parent;
            const glm::dmat4 up = parent < 0 ? m_target.placement : tw[std::size_t(parent)];
            Transform x = ts.joints[j].rest;
            if (same[j]) {
                const glm::dquat& from = m_source.skeleton->joints[*same[j]].rest.rotation;
                x.rotation = glm::normalize(source.at(f, *same[j]).rotation * glm::inverse(from) * x.rotation);
            }
            if (const auto k = pair_of[j]) {
                const std::size_t sj = m_pairs[*k].second;
                // Turned in the world as the source joint turned from its rest, the rest aligned first.
                const glm::dquat turn = rotation_of(sw[sj]) * glm::inverse(m_source_rest[*k]);
                const glm::dquat world = glm::normalize(turn * m_align[*k] * m_target_rest[*k]);
                x.rotation = glm::normalize(glm::inverse(rotation_of(up)) * world);
                if (j == m_target.map.pelvis) {
                    // The pelvis travels and rises in proportion to the hip heights.
                    const glm::dvec3 p = glm::dvec3(sw[sj][3]);
                    const glm::dvec3 d = p - m_source_pelvis;
                    const glm::dvec3 want(m_target_pelvis.x + d.x * m_ratio, p.y * m_ratio,
                                          m_target_pelvis.z + d.z * m_ratio);
                    x.translation = glm::dvec3(glm::inverse(up) * glm::dvec4(want, 1.0));
                }
            }
            local[j] = x;
            tw[j] = up * to_matrix(x);
        }
        keep_attached(ts, m_target.attachments, local);
    }
    // Feet on the ground: the clip moves vertically so that its lowest foot is as high above the
    // target's rest feet as the source's lowest is above its rest feet (scaled by the hip ratio).
    const auto feet_of = [](const HumanoidMap& m) {
        std::vector<std::size_t> feet;
        for (const auto& side : m.limbs)
            if (side[std::size_t(LimbBone::foot)]) feet.push_back(*side[std::size_t(LimbBone::foot)]);
        return feet;
    };
    const std::vector<std::size_t> source_feet = feet_of(m_source.map), target_feet = feet_of(m_target.map);
    if (source_feet.empty() || target_feet.empty() || out.frame_count() == 0) return out; // no feet, no contacts
    const auto lowest = [](const Skeleton& skeleton, const glm::dmat4& placement, std::span<const Transform> pose,
                           const std::vector<std::size_t>& feet, std::vector<glm::dmat4>& world) {
        forward_kinematics(skeleton, pose, world, placement);
        double y = std::numeric_limits<double>::infinity();
        for (const std::size_t f : feet)
            y = std::min(y, world[f][3].y);
        return y;
    };
    double source_low = std::numeric_limits<double>::infinity(), target_low = source_low;
    for (std::size_t f = 0; f < out.frame_count(); ++f) {
        source_low = std::min(source_low, lowest(*m_source.skeleton, m_source.placement, source.frame(f), source_feet, sw));
        target_low = std::min(target_low, lowest(ts, m_target.placement, out.frame(f), target_feet, tw));
    }
    const double wanted = m_target_feet + (source_low - m_source_feet) * m_ratio;
    const double lift = wanted - target_low;
    if (std::abs(lift) >= 1e-12) {
        const std::size_t pelvis = m_target.map.pelvis;
        for (std::size_t f = 0; f < out.frame_count(); ++f) {
            forward_kinematics(ts, out.frame(f), tw, m_target.placement);
            const int parent = ts.joints[pelvis].parent;
            const glm::dmat4 up = parent < 0 ? m_target.placement : tw[std::size_t(parent)];
            const glm::dvec3 p = glm::dvec3(tw[pelvis][3]) + glm::dvec3(0.0, lift, 0.0);
            out.at(f, pelvis).translation = glm::dvec3(glm::inverse(up) * glm::dvec4(p, 1.0));
            keep_attached(ts, m_target.attachments, out.frame(f));
        }
    }
    keep_contacts(source, out, r);
    return out;
}

namespace {

// How a target leg is solved: the chain and, when its foot is a helper, the foot's point in the
// last chain joint's frame.
struct TargetLeg {
    std::vector<std::size_t> chain; // upper leg, lower leg[, foot]
    std::optional<glm::dvec3> end_offset;
    std::size_t foot = 0;
};

std::optional<TargetLeg> target_leg(const Skeleton& skeleton, const HumanoidMap& map,
                                    std::span<const Attachment> attachments, std::size_t side) {
    const auto upper = map.limbs[side][std::size_t(LimbBone::upper_leg)];
    const auto lower = map.limbs[side][std::size_t(LimbBone::lower_leg)];
    const auto foot = map.limbs[side][std::size_t(LimbBone::foot)];
    if (!upper || !lower || !foot || !is_ancestor(skeleton, *upper, *lower)) return std::nullopt;
    TargetLeg leg;
    leg.foot = *foot;
    if (is_ancestor(skeleton, *lower, *foot)) {
        leg.chain = {*upper, *lower, *foot};
        return leg;
    }
    for (const Attachment& a : attachments)
        if (a.joint == *foot && a.anchor == *lower) {
            leg.chain = {*upper, *lower};
            leg.end_offset = a.offset;
            return leg;
        }
    return std::nullopt; // a foot the leg does not carry
}

} // namespace

void Retargeter::keep_contacts(const Clip& source, Clip& out, RetargetReport& report) const {
    if (!m_params.keep_contacts || out.frame_count() < 2) return;
    const Skeleton& ss = *m_source.skeleton;
    const Skeleton& ts = *m_target.skeleton;
    std::vector<std::size_t> source_feet;
    std::vector<TargetLeg> legs;
    for (std::size_t side = 0; side < 2; ++side) {
        const auto sf = m_source.map.limbs[side][std::size_t(LimbBone::foot)];
        auto leg = target_leg(ts, m_target.map, m_target.attachments, side);
        if (!sf || !leg) continue;
        source_feet.push_back(*sf);
        legs.push_back(std::move(*leg));
    }
    if (legs.empty()) return;
    const std::size_t n = out.frame_count(), L = legs.size();
    // The feet, world space, frame-major (as contacts_from_feet reads them).
    std::vector<glm::dvec3> s(n * L), t(n * L);
    std::vector<glm::dmat4> sw(ss.size()), tw(ts.size());
    for (std::size_t f = 0; f < n; ++f) {
        forward_kinematics(ss, source.frame(f), sw, m_source.placement);
        forward_kinematics(ts, out.frame(f), tw, m_target.placement);
        for (std::size_t l = 0; l < L; ++l) {
            s[f * L + l] = glm::dvec3(sw[source_feet[l]][3]);
            t[f * L + l] = glm::dvec3(tw[legs[l].foot][3]);
        }
    }
    // Contacts by the source's size: the thresholds are for a 1.7 m person.
    ContactParams params = m_params.contacts;
    const double size = rest_height(ss, m_source.placement) / 1.7;
    params.height *= size;
    params.speed *= size;
    std::vector<char> contact;
    detail::contacts_from_feet(s, n, L, source.rate_hz, params, contact);
    const double tiny = 1e-9 * rest_height(ts, m_target.placement);
    const auto blend = std::max<std::ptrdiff_t>(1, std::lround(m_params.blend_seconds * source.rate_hz));
    std::vector<glm::dvec3> offset(n);
    for (std::size_t l = 0; l < L; ++l) {
        // The offsets on the contacts' frames.
        std::vector<char> in(n, 0);
        std::fill(offset.begin(), offset.end(), glm::dvec3(0.0));
        for (std::size_t a = 0; a < n;) {
            if (contact[a * L + l] == 0) {
                ++a;
                continue;
            }
            std::size_t b = a;
            while (b + 1 < n && contact[(b + 1) * L + l] != 0)
                ++b;
            glm::dvec3 mean_s(0.0), mean_t(0.0);
            for (std::size_t f = a; f <= b; ++f) {
                mean_s += s[f * L + l];
                mean_t += t[f * L + l];
            }
            const double count = double(b - a + 1);
            mean_s /= count;
            mean_t /= count;
            for (std::size_t f = a; f <= b; ++f) {
                offset[f] = mean_t + (s[f * L + l] - mean_s) * m_ratio - t[f * L + l];
                offset[f].y = 0.0; // heights are the lift's: a slide is horizontal
                in[f] = 1;
            }
            report.contact_frames += b - a + 1;
            a = b + 1;
        }
        // The fades: each free frame takes the nearest contact frames' offsets on either side,
        // weighted by how near they are (at most a whole offset in all).
        std::vector<glm::dvec3> faded = offset;
        std::ptrdiff_t last_in = -1;
        std::vector<std::ptrdiff_t> next_in(n, -1);
        for (std::ptrdiff_t f = std::ptrdiff_t(n) - 1, next = -1; f >= 0; --f) {
            if (in[std::size_t(f)] != 0) next = f;
            next_in[std::size_t(f)] = next;
        }
        for (std::size_t f = 0; f < n; ++f) {
            if (in[f] != 0) {
                last_in = std::ptrdiff_t(f);
                continue;
            }
            const auto at = std::ptrdiff_t(f);
            const double wp = last_in >= 0 ? detail::smoothstep(1.0 - double(at - last_in) / double(blend + 1)) : 0.0;
            const double wn =
                next_in[f] >= 0 ? detail::smoothstep(1.0 - double(next_in[f] - at) / double(blend + 1)) : 0.0;
            const double sum = wp + wn;
            if (sum <= 0.0) continue;
            const double scale = sum > 1.0 ? 1.0 / sum : 1.0;
            faded[f] = (wp > 0.0 ? offset[std::size_t(last_in)] * wp : glm::dvec3(0.0)) * scale +
                       (wn > 0.0 ? offset[std::size_t(next_in[f])] * wn : glm::dvec3(0.0)) * scale;
        }
        const TargetLeg& leg = legs[l];
        for (std::size_t f = 0; f < n; ++f) {
            if (!(glm::length(faded[f]) > tiny)) continue;
            std::span<Transform> pose = out.frame(f);
            forward_kinematics(ts, pose, tw, m_target.placement);
            FabrikOptions options;
            options.pole = glm::dvec3(tw[leg.chain[1]][3]);
            const glm::dvec3 target = glm::dvec3(tw[leg.foot][3]) + faded[f];
            IkResult result;
            if (leg.end_offset) {
                result =
                    solve_chain_ik_to_point(ts, pose, leg.chain, *leg.end_offset, target, options, m_target.placement);
            } else {
                ChainIkOptions chain_options;
                chain_options.fabrik = options;
                result = solve_chain_ik(ts, pose, leg.chain, target, chain_options, m_target.placement);
            }
            keep_attached(ts, m_target.attachments, pose); // helpers on the moved leg (or its IK foot) follow
            if (result.error > std::max(tiny, options.tolerance)) ++report.unreached;
            report.largest_correction = std::max(report.largest_correction, glm::length(faded[f]));
            ++report.corrected;
        }
    }
}

} // namespace smd::animation
