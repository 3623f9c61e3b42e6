// Skeleton partition into spine, primary and secondary bones: thesis §5.4.1 (Fig. 5.4). The spine is
// the union of the joint paths pelvis → chest and pelvis → head, primary bones are the spine's
// children off the spine, secondary bones all the others. The thesis lets users give the spine or
// just the pelvis, chest and head; it finds nothing by itself. Decisions:
// docs/decisions.md#541-skeleton-partitioning; in detail:
//
// - Names. Pelvis, chest and head are looked up by name after normalization (case, namespace and
//   rig prefixes, separators: normalized_joint_name), in priority order: pelvis "hips", "pelvis",
//   "hip", "body"; head "head"; chest "upperchest", "chest", "torso", then the highest-numbered
//   "spine<N>" on the pelvis → head path (Mixamo's Spine2, CMU's Spine1), then "spine". This covers
//   Mixamo (with or without "mixamorig:"), CMU and Boxing BVH, 3ds Max Biped ("Bip01 Pelvis"),
//   RobotExpressive and the Quaternius rigs.
// - The pelvis is where the legs hang. Quaternius rigs (and RobotExpressive) put a one-child "Hips"
//   under "Body" and hang the legs off "Body"; taking "Hips" literally would make the legs secondary
//   and exempt them from motion scaling, against the thesis's "primary bones ... containing shoulders
//   and hips". So a name-found pelvis with a single child moves up to its parent while a sibling looks
//   like a leg ("leg", "thigh" or "hip" in its name). An explicit override is taken literally.
// - Without a chest name the chest is the path joint with the most children off the path (where the
//   arms hang), nearest the head on ties; it only matters for operators that name it, since the
//   chest is normally on the pelvis → head path anyway.
// - Children of the head (ears, "HeadTop_End") are primary: the thesis's rule, applied literally.

#include <smd/animation/partition.hpp>

#include <smd/suggest.hpp>
#include <smd/error.hpp>

#include <smd/internal/json.hpp>
#include <smd/io.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <optional>
#include <span>

namespace smd::animation {

const char* to_string(BoneClass bone_class) noexcept {
    switch (bone_class) {
    case BoneClass::spine: return "spine";
    case BoneClass::primary: return "primary";
    case BoneClass::secondary: return "secondary";
    }
    return "?";
}

std::vector<std::size_t> joints_of(const SkeletonPartition& partition, BoneClass bone_class) {
    std::vector<std::size_t> out;
    for (std::size_t j = 0; j < partition.classes.size(); ++j)
        if (partition.classes[j] == bone_class) out.push_back(j);
    return out;
}

namespace {

constexpr std::array<std::string_view, 4> kPelvisNames{"hips", "pelvis", "hip", "body"};
constexpr std::string_view kHeadName = "head";
constexpr std::array<std::string_view, 3> kChestNames{"upperchest", "chest", "torso"};

bool is_separator(char c) { return c == ' ' || c == '_' || c == '-' || c == '.'; }
bool is_digit(char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; }

// Strips `word` + digits + one separator from the front of s when something follows it.
bool strip_rig_prefix(std::string& s, std::string_view word) {
    if (s.rfind(word, 0) != 0) return false;
    std::size_t i = word.size();
    while (i < s.size() && is_digit(s[i]))
        ++i;
    if (i < s.size() && is_separator(s[i]))
        ++i;
    else if (word != "mixamorig")
        return false; // "bip01pelvis" is not a prefix form we know
    if (i >= s.size()) return false;
    s.erase(0, i);
    return true;
}

bool contains(std::string_view haystack, std::string_view needle) { return haystack.find(needle) != std::string::npos; }

// from, its ancestors up to and including `to`, listed from `to` down (to must be an ancestor of
// from, or from itself).
std::vector<std::size_t> path_down(const Skeleton& skeleton, std::size_t to, std::size_t from) {
    std::vector<std::size_t> out{from};
    for (std::size_t j = from; j != to;) {
        j = static_cast<std::size_t>(skeleton.joints[j].parent);
        out.push_back(j);
    }
    std::reverse(out.begin(), out.end());
    return out;
}

std::vector<std::string> normalized_names(const Skeleton& skeleton) {
    std::vector<std::string> out;
    out.reserve(skeleton.size());
    for (const Joint& joint : skeleton.joints)
        out.push_back(normalized_joint_name(joint.name));
    return out;
}

// The highest-numbered "spine<N>" (N may be absent: "spine" counts as 0) among `joints`.
std::optional<std::size_t> highest_spine(const std::vector<std::string>& names, const std::vector<std::size_t>& joints,
                                         bool with_number) {
    std::optional<std::size_t> best;
    long best_number = -1;
    for (const std::size_t j : joints) {
        const std::string& n = names[j];
        if (n.rfind("spine", 0) != 0) continue;
        const std::string digits = n.substr(5);
        if (digits.empty() == with_number) continue;
        if (!std::all_of(digits.begin(), digits.end(), is_digit) || digits.size() > 6) continue;
        const long number = digits.empty() ? 0 : std::stol(digits);
        if (number > best_number) {
            best_number = number;
            best = j;
        }
    }
    return best;
}

// The chest by name among `joints` (see the file comment for the order).
std::optional<std::size_t> chest_by_name(const std::vector<std::string>& names,
                                         const std::vector<std::size_t>& joints) {
    for (const std::string_view candidate : kChestNames)
        for (const std::size_t j : joints)
            if (names[j] == candidate) return j;
    if (auto numbered = highest_spine(names, joints, true)) return numbered;
    return highest_spine(names, joints, false);
}

// The joint of `path` (pelvis first) with the most children off the spine, nearest the head on ties;
// the head and, when the path has interior joints, the pelvis are not candidates.
std::size_t structural_chest(const Skeleton& skeleton, const std::vector<std::size_t>& path,
                             const std::vector<BoneClass>& classes) {
    if (path.size() <= 2) return path.front();
    std::size_t best = path[path.size() - 2];
    std::size_t best_count = 0;
    for (std::size_t k = 1; k + 1 < path.size(); ++k) {
        std::size_t count = 0;
        for (const std::size_t child : skeleton.children(path[k]))
            if (classes[child] != BoneClass::spine) ++count;
        if (count >= best_count && count > 0) {
            best_count = count;
            best = path[k];
        }
    }
    return best;
}

void mark_primary_children(const Skeleton& skeleton, std::vector<BoneClass>& classes) {
    for (std::size_t j = 0; j < skeleton.size(); ++j) {
        const int parent = skeleton.joints[j].parent;
        if (classes[j] != BoneClass::spine && parent >= 0 &&
            classes[static_cast<std::size_t>(parent)] == BoneClass::spine)
            classes[j] = BoneClass::primary;
    }
}

// Spine = paths pelvis → head and pelvis → chest (chest: given, by name, or by structure).
SkeletonPartition partition_from(const Skeleton& skeleton, const std::vector<std::string>& names, std::size_t pelvis,
                                 std::size_t head, std::optional<std::size_t> chest) {
    SkeletonPartition out;
    out.pelvis = pelvis;
    out.head = head;
    out.classes.assign(skeleton.size(), BoneClass::secondary);
    const std::vector<std::size_t> path = path_down(skeleton, pelvis, head);
    for (const std::size_t j : path)
        out.classes[j] = BoneClass::spine;
    if (!chest) {
        chest = chest_by_name(names, path);
        if (!chest) {
            std::vector<std::size_t> below;
            for (std::size_t j = 0; j < skeleton.size(); ++j)
                if (is_ancestor(skeleton, pelvis, j)) below.push_back(j);
            chest = chest_by_name(names, below);
        }
    }
    if (chest) {
        for (const std::size_t j : path_down(skeleton, pelvis, *chest))
            out.classes[j] = BoneClass::spine;
        out.chest = *chest;
    } else {
        out.chest = structural_chest(skeleton, path, out.classes);
    }
    mark_primary_children(skeleton, out.classes);
    return out;
}

std::string quoted_list(std::span<const std::string_view> names) {
    std::string out;
    for (std::size_t i = 0; i < names.size(); ++i) {
        if (i > 0) out += i + 1 == names.size() ? " or " : ", ";
        out += "'" + std::string(names[i]) + "'";
    }
    return out;
}

// --- override ----------------------------------------------------------------------------------

using json::Json;

// Errors are located at the value (line and column, through the reading layer).
std::string string_member(const Json& doc, const char* key, const json::Context& ctx) {
    const auto it = doc.find(key);
    if (it == doc.end()) return {};
    if (!it->is_string() || it->get_ref<const std::string&>().empty())
        ctx.fail_at(*it, key, "must be a non-empty joint name");
    return it->get<std::string>();
}

std::vector<std::string> list_member(const Json& doc, const char* key, const json::Context& ctx) {
    const auto it = doc.find(key);
    if (it == doc.end()) return {};
    if (!it->is_array()) ctx.fail_at(*it, key, "must be a list of joint names");
    std::vector<std::string> out;
    for (std::size_t i = 0; i < it->size(); ++i) {
        const Json& item = (*it)[i];
        if (!item.is_string() || item.get_ref<const std::string&>().empty())
            ctx.fail_at(item, std::string(key) + "[" + std::to_string(i) + "]", "must be a non-empty joint name");
        out.push_back(item.get<std::string>());
    }
    return out;
}

// A joint by its exact name, else by normalized name.
std::size_t resolve(const Skeleton& skeleton, const std::vector<std::string>& names, const std::string& name,
                    const PartitionOverride& spec, const std::string& role) {
    if (auto exact = skeleton.find(name)) return *exact;
    const std::string wanted = normalized_joint_name(name);
    for (std::size_t j = 0; j < names.size(); ++j)
        if (names[j] == wanted) return j;
    throw Error(Location{spec.source, {}, {}, "skeleton '" + skeleton.name + "'"},
                role + ": no joint named '" + name + "'");
}

} // namespace

std::string normalized_joint_name(std::string_view name) {
    if (const std::size_t cut = name.find_last_of(":|"); cut != std::string_view::npos && cut + 1 < name.size())
        name.remove_prefix(cut + 1);
    std::string s;
    s.reserve(name.size());
    for (const char c : name)
        s.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
    for (const std::string_view rig : {std::string_view("mixamorig"), std::string_view("bip")})
        if (strip_rig_prefix(s, rig)) break;
    s.erase(std::remove_if(s.begin(), s.end(), is_separator), s.end());
    return s;
}

PartitionOverride parse_partition_override(std::string_view json_text, const std::string& source) {
    const json::Document parsed = json::parse_located(json_text, source);
    const json::Context ctx(parsed);
    const Json& doc = parsed.root;
    if (!doc.is_object()) ctx.fail_at(doc, {}, "a partition override is a JSON object");
    for (auto it = doc.begin(); it != doc.end(); ++it) {
        const std::string& key = it.key();
        if (key != "format" && key != "pelvis" && key != "chest" && key != "head" && key != "spine" &&
            key != "primary" && key != "limbs")
            ctx.fail_at(it.value(), key, "unknown member (expected format, pelvis, chest, head, spine, primary, limbs)");
    }
    if (const auto format = doc.find("format"); format != doc.end() && *format != "smd-partition/1")
        ctx.fail_at(*format, "format", "expected \"smd-partition/1\", found " + format->dump());

    PartitionOverride spec;
    spec.source = source;
    spec.pelvis = string_member(doc, "pelvis", ctx);
    spec.chest = string_member(doc, "chest", ctx);
    spec.head = string_member(doc, "head", ctx);
    spec.spine = list_member(doc, "spine", ctx);
    spec.primary = list_member(doc, "primary", ctx);
    if (const auto limbs = doc.find("limbs"); limbs != doc.end()) {
        if (!limbs->is_object()) ctx.fail_at(*limbs, "limbs", "expected an object of limb role → joint name");
        static const char* const bones[] = {"shoulder", "upper arm", "lower arm", "hand",
                                            "upper leg", "lower leg", "foot",      "toe"};
        std::vector<std::string> roles;
        for (const char* side : {"left ", "right "})
            for (const char* bone : bones)
                roles.push_back(std::string(side) + bone);
        for (auto it = limbs->begin(); it != limbs->end(); ++it) {
            if (std::find(roles.begin(), roles.end(), it.key()) == roles.end()) {
                const std::string near = did_you_mean(it.key(), roles);
                ctx.fail_at(it.value(), "limbs/" + it.key(),
                            "unknown limb role '" + it.key() + "'" + (near.empty() ? "" : " (" + near + ")") +
                                "; the roles are left or right, then shoulder, upper arm, lower arm, hand, upper leg, "
                                "lower leg, foot or toe");
            }
            if (!it.value().is_string() || it.value().get<std::string>().empty())
                ctx.fail_at(it.value(), "limbs/" + it.key(), "expected a joint name");
            spec.limbs.emplace_back(it.key(), it.value().get<std::string>());
        }
    }
    if (const auto spine = doc.find("spine"); spine != doc.end()) {
        if (spec.spine.empty()) ctx.fail_at(*spine, "spine", "the spine list is empty");
        if (!spec.pelvis.empty() || !spec.head.empty())
            ctx.fail_at(doc, {},
                        "give either \"pelvis\" and \"head\" or a \"spine\" list (pelvis first, head last), not both");
    } else if (spec.pelvis.empty() || spec.head.empty()) {
        ctx.fail_at(doc, {}, "needs \"pelvis\" and \"head\", or a \"spine\" list");
    }
    return spec;
}

PartitionOverride read_partition_override(const std::string& path) {
    return parse_partition_override(read_text(path), display_name(path));
}

SkeletonPartition partition_skeleton(const Skeleton& skeleton) {
    skeleton.validate(); // the walks below trust the parent indices
    const std::vector<std::string> names = normalized_names(skeleton);
    for (const std::string_view pelvis_name : kPelvisNames) {
        for (std::size_t pelvis = 0; pelvis < skeleton.size(); ++pelvis) {
            if (names[pelvis] != pelvis_name) continue;
            std::optional<std::size_t> head;
            for (std::size_t j = pelvis + 1; j < skeleton.size() && !head; ++j)
                if (names[j] == kHeadName && is_ancestor(skeleton, pelvis, j)) head = j;
            if (!head) continue;
            // Move up to where the legs hang (file comment).
            std::size_t root = pelvis;
            while (skeleton.joints[root].parent >= 0 && skeleton.children(root).size() == 1) {
                const auto parent = static_cast<std::size_t>(skeleton.joints[root].parent);
                bool leg_sibling = false;
                for (const std::size_t sibling : skeleton.children(parent))
                    if (sibling != root && (contains(names[sibling], "leg") || contains(names[sibling], "thigh") ||
                                            contains(names[sibling], "hip")))
                        leg_sibling = true;
                if (!leg_sibling) break;
                root = parent;
            }
            return partition_from(skeleton, names, root, *head, std::nullopt);
        }
    }
    std::string joints;
    for (std::size_t j = 0; j < skeleton.size() && j < 12; ++j)
        joints += (j > 0 ? ", " : "") + skeleton.joints[j].name;
    if (skeleton.size() > 12) joints += ", ... (" + std::to_string(skeleton.size()) + " joints)";
    throw Error(Location{{}, {}, {}, "skeleton '" + skeleton.name + "'"},
                "no spine found: looked for a pelvis named " + quoted_list(kPelvisNames) + " with a joint named '" +
                    std::string(kHeadName) +
                    "' below it (names compared ignoring case, separators and prefixes such as 'mixamorig:', "
                    "'Armature|', 'Bip01 '); joints: " +
                    (joints.empty() ? std::string("none") : joints) +
                    ". Name them in a partition override (smd-partition/1).");
}

SkeletonPartition partition_skeleton(const Skeleton& skeleton, const PartitionOverride& override_spec) {
    const PartitionOverride& spec = override_spec;
    skeleton.validate();
    const std::vector<std::string> names = normalized_names(skeleton);
    const Location at{spec.source, {}, {}, "skeleton '" + skeleton.name + "'"};
    SkeletonPartition out;
    if (spec.spine.empty()) {
        const std::size_t pelvis = resolve(skeleton, names, spec.pelvis, spec, "pelvis");
        const std::size_t head = resolve(skeleton, names, spec.head, spec, "head");
        if (!is_ancestor(skeleton, pelvis, head))
            throw Error(at, "the head '" + skeleton.joints[head].name + "' is not below the pelvis '" +
                                skeleton.joints[pelvis].name + "'");
        std::optional<std::size_t> chest;
        if (!spec.chest.empty()) {
            chest = resolve(skeleton, names, spec.chest, spec, "chest");
            if (!is_ancestor(skeleton, pelvis, *chest))
                throw Error(at, "the chest '" + skeleton.joints[*chest].name + "' is not below the pelvis '" +
                                    skeleton.joints[pelvis].name + "'");
        }
        out = partition_from(skeleton, names, pelvis, head, chest);
    } else {
        out.classes.assign(skeleton.size(), BoneClass::secondary);
        std::vector<std::size_t> spine;
        for (const std::string& name : spec.spine) {
            spine.push_back(resolve(skeleton, names, name, spec, "spine"));
            out.classes[spine.back()] = BoneClass::spine;
        }
        out.pelvis = spine.front();
        out.head = spine.back();
        if (!spec.chest.empty()) {
            out.chest = resolve(skeleton, names, spec.chest, spec, "chest");
            if (out.classes[out.chest] != BoneClass::spine)
                throw Error(at, "the chest '" + spec.chest + "' is not in the spine list");
        } else if (auto chest = chest_by_name(names, spine)) {
            out.chest = *chest;
        } else {
            out.chest = structural_chest(skeleton, spine, out.classes);
        }
        mark_primary_children(skeleton, out.classes);
    }
    if (!spec.primary.empty()) {
        for (BoneClass& c : out.classes)
            if (c == BoneClass::primary) c = BoneClass::secondary;
        for (const std::string& name : spec.primary) {
            const std::size_t j = resolve(skeleton, names, name, spec, "primary");
            if (out.classes[j] == BoneClass::spine)
                throw Error(at, "'" + skeleton.joints[j].name + "' is listed as both spine and primary");
            out.classes[j] = BoneClass::primary;
        }
    }
    for (const auto& [role, name] : spec.limbs)
        out.limbs.emplace_back(role, resolve(skeleton, names, name, spec, "limbs/" + role));
    return out;
}

} // namespace smd::animation
