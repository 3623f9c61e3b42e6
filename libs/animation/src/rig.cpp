// Readers of the project's own character data (data/characters/README.md): smd-rig/1 rig files
// (joints, body capsules, joint groups) into a Skeleton, and smd-keyframes/1 clips (Euler-angle key
// poses, R = Rz·Ry·Rx as thesis eq. 4.3, with the five stage end times of §2.1.2 / Fig. 2.2) into a
// RawClip. "smooth" clips use monotone cubic (Fritsch–Carlson / PCHIP) tangents per component: a
// key that is an extreme of a channel gets a zero tangent, so every extreme pose is a point where
// the motion comes to rest — the stage boundaries §5.3.2 looks for — and nothing overshoots a key
// (a foot keyed on the ground does not dip below it between keys).

#include <smd/animation/pose.hpp>
#include <smd/animation/rig.hpp>
#include <smd/error.hpp>

#include <smd/internal/json.hpp>
#include <smd/io.hpp>
#include <smd/rotation.hpp>
#include <smd/units.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <optional>
#include <unordered_set>

namespace smd::animation {

namespace {

using json::Json;

constexpr double degree = std::numbers::pi / 180.0;
// Typed access that names the element in its errors and locates them at the value (line, column).
class Reader {
public:
    explicit Reader(const json::Document& document) : m_ctx(document) {}

    // At `value` (line and column of where it starts in the text).
    [[noreturn]] void fail(const Json& value, const std::string& where, const std::string& message) const {
        m_ctx.fail_at(value, where, message);
    }
    const Json& member(const Json& object, const char* key, const std::string& where) const {
        if (!object.is_object()) fail(object, where, "expected an object");
        const auto it = object.find(key);
        if (it == object.end()) fail(object, where, std::string("missing \"") + key + "\"");
        return *it;
    }
    const Json* optional_member(const Json& object, const char* key, const std::string& where) const {
        if (!object.is_object()) fail(object, where, "expected an object");
        const auto it = object.find(key);
        return it == object.end() ? nullptr : &*it;
    }
    // Numbers from the reading layer are finite (1e999 is refused where it is written).
    double number(const Json& value, const std::string& where) const {
        if (!value.is_number()) fail(value, where, "expected a number");
        return value.get<double>();
    }
    bool boolean(const Json& object, const char* key, const std::string& where) const {
        const Json* value = optional_member(object, key, where);
        if (value == nullptr) return false;
        if (!value->is_boolean()) fail(*value, where + ", \"" + key + "\"", "expected true or false");
        return value->get<bool>();
    }
    std::string string(const Json& value, const std::string& where) const {
        if (!value.is_string()) fail(value, where, "expected a string");
        return value.get<std::string>();
    }
    glm::dvec3 vec3(const Json& value, const std::string& where, double scale = 1.0) const {
        if (!value.is_array() || value.size() != 3) fail(value, where, "expected [x, y, z]");
        return {number(value[0], where) * scale, number(value[1], where) * scale, number(value[2], where) * scale};
    }
    // [r, g, b] or [r, g, b, a], each in [0, 1] (linear, as glTF's baseColorFactor); alpha 1 when absent.
    glm::vec4 color(const Json& value, const std::string& where) const {
        if (!value.is_array() || (value.size() != 3 && value.size() != 4))
            fail(value, where, "expected [r, g, b] or [r, g, b, a]");
        glm::vec4 c{1.0f};
        for (std::size_t i = 0; i < value.size(); ++i) {
            const double x = number(value[i], where);
            if (x < 0.0 || x > 1.0) fail(value[i], where, "colour components lie in [0, 1], not " + std::to_string(x));
            c[static_cast<glm::length_t>(i)] = static_cast<float>(x);
        }
        return c;
    }
    const Json& array(const Json& value, const std::string& where, std::size_t max_size) const {
        if (!value.is_array()) fail(value, where, "expected an array");
        if (value.size() > max_size)
            fail(value, where,
                 std::to_string(value.size()) + " entries, more than the " + std::to_string(max_size) + " allowed");
        return value;
    }
    void format(const Json& document, const char* expected) const {
        const Json& f = member(document, "format", "document");
        if (string(f, "\"format\"") != expected)
            fail(f, "\"format\"", "expected \"" + std::string(expected) + "\", found \"" + f.get<std::string>() + "\"");
    }
    double unit_scale(const Json& document) const {
        const Json* units = optional_member(document, "units", "document");
        if (units == nullptr) return 1.0;
        try {
            return metres_per_unit(string(*units, "\"units\""));
        } catch (const Error& e) {
            fail(*units, "\"units\"", e.message());
        }
    }
    std::size_t joint(const Skeleton& skeleton, const Json& value, const std::string& where) const {
        const std::string name = string(value, where);
        const auto j = skeleton.find(name);
        if (!j) fail(value, where, "unknown joint '" + name + "'");
        return *j;
    }
private:
    json::Context m_ctx;
};

std::string single_quoted(const std::string& name) { return "'" + name + "'"; }

void read_joints(const Reader& r, const Json& document, double scale, Skeleton& skeleton) {
    const Json& joints = r.array(r.member(document, "joints", "document"), "\"joints\"", kMaxRigJoints);
    if (joints.empty()) r.fail(joints, "\"joints\"", "a rig needs at least one joint");
    for (std::size_t j = 0; j < joints.size(); ++j) {
        const Json& item = joints[j];
        std::string where = "joint " + std::to_string(j);
        Joint joint;
        const Json& name = r.member(item, "name", where);
        joint.name = r.string(name, where + ", \"name\"");
        where += " " + single_quoted(joint.name);
        if (joint.name.empty()) r.fail(name, where, "joint has no name");
        if (skeleton.find(joint.name)) r.fail(name, where, "joint name is used twice");
        const Json* parent = r.optional_member(item, "parent", where);
        if (parent != nullptr && !parent->is_null()) {
            const std::string parent_name = r.string(*parent, where + ", \"parent\"");
            const auto p = skeleton.find(parent_name);
            if (!p) r.fail(*parent, where, "parent " + single_quoted(parent_name) + " is not listed before the joint");
            joint.parent = static_cast<int>(*p);
        }
        joint.rest.translation = r.vec3(r.member(item, "translation", where), where + ", \"translation\"", scale);
        if (const Json* rotation = r.optional_member(item, "rotation", where)) {
            const glm::dvec3 e = r.vec3(*rotation, where + ", \"rotation\"");
            joint.rest.rotation = quat_from_euler_zyx(e.x * degree, e.y * degree, e.z * degree);
        }
        skeleton.joints.push_back(std::move(joint));
    }
}

void read_capsules(const Reader& r, const Json& document, double scale, RigFile& rig) {
    const Json* capsules = r.optional_member(document, "capsules", "document");
    if (capsules == nullptr) return;
    r.array(*capsules, "\"capsules\"", kMaxRigEntries);
    for (std::size_t i = 0; i < capsules->size(); ++i) {
        const Json& item = (*capsules)[i];
        const std::string where = "capsule " + std::to_string(i);
        Capsule c;
        c.joint = r.joint(rig.skeleton, r.member(item, "joint", where), where + ", \"joint\"");
        c.a = r.vec3(r.member(item, "a", where), where + ", \"a\"", scale);
        c.b = r.vec3(r.member(item, "b", where), where + ", \"b\"", scale);
        const Json& radius = r.member(item, "radius", where);
        c.radius = r.number(radius, where + ", \"radius\"") * scale;
        if (!(c.radius > 0.0)) r.fail(radius, where + ", \"radius\"", "radius must be positive");
        rig.capsules.push_back(c);
        const Json* color = r.optional_member(item, "color", where);
        rig.capsule_colors.push_back(color == nullptr ? std::nullopt
                                                      : std::optional(r.color(*color, where + ", \"color\"")));
    }
}

// "color" and "clips": how smd-character builds the character (its body's colour, its clips).
void read_build_members(const Reader& r, const Json& document, RigFile& rig) {
    if (const Json* color = r.optional_member(document, "color", "document")) rig.color = r.color(*color, "\"color\"");
    const Json* clips = r.optional_member(document, "clips", "document");
    if (clips == nullptr) return;
    const std::string where = "\"clips\"";
    if (!clips->is_object()) r.fail(*clips, where, "expected an object {\"folder\", \"root_scale\"}");
    if (const Json* folder = r.optional_member(*clips, "folder", where)) {
        rig.clips_folder = r.string(*folder, where + ", \"folder\"");
        if (rig.clips_folder.empty()) r.fail(*folder, where + ", \"folder\"", "the clips folder must not be empty");
    }
    if (const Json* root_scale = r.optional_member(*clips, "root_scale", where)) {
        rig.clip_root_scale = r.number(*root_scale, where + ", \"root_scale\"");
        if (!(rig.clip_root_scale > 0.0) || rig.clip_root_scale > 100.0)
            r.fail(*root_scale, where + ", \"root_scale\"", "root_scale must be positive and at most 100");
    }
}

void read_groups(const Reader& r, const Json& document, double scale, RigFile& rig) {
    const Json* groups = r.optional_member(document, "groups", "document");
    const Skeleton& sk = rig.skeleton;
    if (groups == nullptr) return;
    const std::string where = "groups";
    auto joint_or_zero = [&](const char* key) -> std::size_t {
        const Json* value = r.optional_member(*groups, key, where);
        return value == nullptr ? 0 : r.joint(sk, *value, where + ", \"" + key + "\"");
    };
    auto joint_list = [&](const char* key) {
        std::vector<std::size_t> out;
        if (const Json* list = r.optional_member(*groups, key, where)) {
            r.array(*list, where + ", \"" + key + "\"", kMaxRigJoints);
            for (std::size_t i = 0; i < list->size(); ++i)
                out.push_back(r.joint(sk, (*list)[i], where + ", \"" + key + "\" " + std::to_string(i)));
        }
        return out;
    };
    rig.groups.pelvis = joint_or_zero("pelvis");
    rig.groups.chest = joint_or_zero("chest");
    rig.groups.head = joint_or_zero("head");
    rig.groups.spine = joint_list("spine");
    rig.groups.hands = joint_list("hands");
    const Json* feet = r.optional_member(*groups, "feet", where);
    if (feet == nullptr) return;
    r.array(*feet, where + ", \"feet\"", kMaxRigEntries);
    for (std::size_t i = 0; i < feet->size(); ++i) {
        const Json& item = (*feet)[i];
        const std::string w = where + ", foot " + std::to_string(i);
        FootGroup foot;
        foot.name = r.string(r.member(item, "name", w), w + ", \"name\"");
        foot.ankle = r.joint(sk, r.member(item, "ankle", w), w + ", \"ankle\"");
        foot.toe = r.joint(sk, r.member(item, "toe", w), w + ", \"toe\"");
        const Json& sole = r.array(r.member(item, "sole", w), w + ", \"sole\"", kMaxRigEntries);
        for (std::size_t k = 0; k < sole.size(); ++k) {
            const std::string ws = w + ", sole point " + std::to_string(k);
            JointPoint p;
            p.joint = r.joint(sk, r.member(sole[k], "joint", ws), ws + ", \"joint\"");
            p.point = r.vec3(r.member(sole[k], "point", ws), ws + ", \"point\"", scale);
            foot.sole.push_back(p);
        }
        rig.groups.feet.push_back(std::move(foot));
    }
}

// --- keyframe clips ------------------------------------------------------------------------------

// Monotone cubic tangent at a key from its neighbours (Fritsch–Butland weighted harmonic mean of
// the two secants; zero at an extreme or a plateau).
double monotone_tangent(double t0, double y0, double t1, double y1, double t2, double y2) {
    const double h0 = t1 - t0, h1 = t2 - t1;
    const double d0 = (y1 - y0) / h0, d1 = (y2 - y1) / h1;
    if (d0 * d1 <= 0.0) return 0.0;
    const double w1 = 2.0 * h1 + h0, w2 = h1 + 2.0 * h0;
    return (w1 + w2) / (w1 / d0 + w2 / d1);
}

// Component-wise monotone tangents of a keyed sequence. Non-cyclic clips ease in and out of their
// first and last keys (zero tangents); cyclic ones wrap, the key before the first being the one
// before the last, displaced by -`period_offset` (the stride of a travelling cycle).
template <class T, int N>
std::vector<T> monotone_tangents(const std::vector<double>& times, const std::vector<T>& values, bool cyclic,
                                 const T& period_offset, const T& zero) {
    const std::size_t n = times.size();
    std::vector<T> tangents(n, zero);
    for (int c = 0; c < N; ++c) {
        for (std::size_t k = 1; k + 1 < n; ++k)
            tangents[k][c] = monotone_tangent(times[k - 1], values[k - 1][c], times[k], values[k][c], times[k + 1],
                                              values[k + 1][c]);
        if (cyclic && n >= 3) {
            const double duration = times[n - 1] - times[0];
            const double m = monotone_tangent(times[n - 2] - duration, values[n - 2][c] - period_offset[c], times[0],
                                              values[0][c], times[1], values[1][c]);
            tangents[0][c] = m;
            tangents[n - 1][c] = m;
        }
    }
    return tangents;
}

struct KeyPose {
    double t = 0.0;
    std::optional<glm::dvec3> root;
    std::vector<std::pair<std::size_t, glm::dquat>> rotations;
};

glm::dquat rotation_at(const KeyPose& key, std::size_t joint, const Skeleton& skeleton) {
    for (const auto& [j, q] : key.rotations)
        if (j == joint) return q;
    return skeleton.joints[joint].rest.rotation;
}

// Builds the root translation channel (joint 0) and one rotation channel per keyed joint.
void build_channels(const std::vector<KeyPose>& keys, const Skeleton& skeleton, bool smooth, bool cyclic,
                    const glm::dvec3& stride, KeyframeClip& clip) {
    std::vector<double> times;
    times.reserve(keys.size());
    for (const KeyPose& key : keys)
        times.push_back(key.t);
    const Interpolation interpolation = smooth ? Interpolation::cubic_spline : Interpolation::linear;

    const bool any_root = std::any_of(keys.begin(), keys.end(), [](const KeyPose& k) { return k.root.has_value(); });
    std::vector<bool> keyed(skeleton.size(), false);
    for (const KeyPose& key : keys)
        for (const auto& [j, q] : key.rotations)
            keyed[j] = true;

    for (std::size_t j = 0; j < skeleton.size(); ++j) {
        const bool root_channel = j == 0 && any_root;
        if (!keyed[j] && !root_channel) continue;
        RawJointTrack track;
        track.joint = j;
        if (root_channel) {
            std::vector<glm::dvec3> values;
            values.reserve(keys.size());
            for (const KeyPose& key : keys)
                values.push_back(key.root.value_or(skeleton.joints[0].rest.translation));
            track.translation.interpolation = interpolation;
            track.translation.times = times;
            if (smooth) {
                const std::vector<glm::dvec3> m =
                    monotone_tangents<glm::dvec3, 3>(times, values, cyclic, stride, glm::dvec3(0.0));
                for (std::size_t k = 0; k < values.size(); ++k)
                    track.translation.values.insert(track.translation.values.end(), {m[k], values[k], m[k]});
            } else {
                track.translation.values = values;
            }
        }
        if (keyed[j]) {
            std::vector<glm::dquat> values;
            values.reserve(keys.size());
            for (const KeyPose& key : keys) {
                glm::dquat q = rotation_at(key, j, skeleton);
                // One hemisphere along the sequence, so that component-wise splines and slerp agree.
                if (!values.empty() && glm::dot(values.back(), q) < 0.0) q = -q;
                values.push_back(q);
            }
            track.rotation.interpolation = interpolation;
            track.rotation.times = times;
            if (smooth) {
                std::vector<glm::dquat> m = monotone_tangents<glm::dquat, 4>(
                    times, values, false, glm::dquat(0, 0, 0, 0), glm::dquat(0, 0, 0, 0));
                if (cyclic && values.size() >= 3) {
                    // Wrap: the key before the first is the one before the last, brought to the
                    // first key's hemisphere.
                    const std::size_t n = values.size();
                    const double s = glm::dot(values[n - 1], values[0]) < 0.0 ? -1.0 : 1.0;
                    const double duration = times[n - 1] - times[0];
                    glm::dquat m0(0, 0, 0, 0);
                    for (int c = 0; c < 4; ++c)
                        m0[c] = monotone_tangent(times[n - 2] - duration, s * values[n - 2][c], times[0], values[0][c],
                                                 times[1], values[1][c]);
                    m[0] = m0;
                    m[n - 1] = m0 * s;
                }
                for (std::size_t k = 0; k < values.size(); ++k)
                    track.rotation.values.insert(track.rotation.values.end(), {m[k], values[k], m[k]});
            } else {
                track.rotation.values = values;
            }
        }
        clip.raw.tracks.push_back(std::move(track));
    }
}

void check_cycle(const Reader& r, const Json& last_key, const std::vector<KeyPose>& keys, const Skeleton& skeleton,
                 const glm::dvec3& stride, const std::string& where) {
    const KeyPose& first = keys.front();
    const KeyPose& last = keys.back();
    for (std::size_t j = 0; j < skeleton.size(); ++j) {
        const double angle = angle_between(rotation_at(first, j, skeleton), rotation_at(last, j, skeleton));
        if (angle > 1e-6)
            r.fail(last_key, where + ", joint " + single_quoted(skeleton.joints[j].name),
                   "a cyclic clip must end in its first pose (last key's rotation differs by " +
                       std::to_string(angle / degree) + " degrees)");
    }
    const glm::dvec3 rest = skeleton.joints[0].rest.translation;
    const glm::dvec3 gap = last.root.value_or(rest) - first.root.value_or(rest) - stride;
    if (glm::length(gap) > 1e-6)
        r.fail(last_key, where + ", \"root\"", "a cyclic clip's last root must be its first plus stride_m × travel (off by " +
                                         std::to_string(glm::length(gap)) + " m)");
}

} // namespace

// --- rig -----------------------------------------------------------------------------------------

RigFile parse_rig(std::string_view text, const std::string& source) {
    const json::Document parsed = json::parse_located(text, source);
    const Json& document = parsed.root;
    const Reader r(parsed);
    r.format(document, "smd-rig/1");
    const double scale = r.unit_scale(document);
    RigFile rig;
    if (const Json* name = r.optional_member(document, "name", "document"))
        rig.skeleton.name = r.string(*name, "\"name\"");
    read_joints(r, document, scale, rig.skeleton);
    try {
        rig.skeleton.validate();
    } catch (const Error& e) {
        throw Error(Location{source, {}, {}, e.location().where}, e.message());
    }
    compute_inverse_bind_matrices(rig.skeleton);
    read_capsules(r, document, scale, rig);
    read_groups(r, document, scale, rig);
    read_build_members(r, document, rig);
    if (const Json* height = r.optional_member(document, "height", "document")) {
        rig.height = r.number(*height, "\"height\"") * scale;
        if (!(rig.height > 0.0)) r.fail(*height, "\"height\"", "height must be positive");
    }
    return rig;
}

RigFile read_rig(const std::string& path) { return parse_rig(read_text(path), display_name(path)); }

// --- clips ---------------------------------------------------------------------------------------

KeyframeClip parse_keyframe_clip(std::string_view text, const std::string& source, const Skeleton& skeleton) {
    const json::Document parsed = json::parse_located(text, source);
    const Json& document = parsed.root;
    const Reader r(parsed);
    r.format(document, "smd-keyframes/1");
    if (skeleton.joints.empty()) r.fail(document, "document", "the skeleton has no joints");
    const double scale = r.unit_scale(document);

    KeyframeClip clip;
    const Json& clip_name = r.member(document, "name", "document");
    clip.raw.name = r.string(clip_name, "\"name\"");
    if (clip.raw.name.empty()) r.fail(clip_name, "\"name\"", "a clip needs a name");
    const std::string where = "clip " + single_quoted(clip.raw.name);
    clip.cyclic = r.boolean(document, "cyclic", where);
    clip.in_place = r.boolean(document, "in_place", where);
    clip.jumping = r.boolean(document, "jumping", where);
    const Json& duration = r.member(document, "duration", where);
    clip.duration = r.number(duration, where + ", \"duration\"");
    if (!(clip.duration > 0.0)) r.fail(duration, where + ", \"duration\"", "duration must be positive");
    if (clip.duration > kMaxClipSeconds)
        r.fail(duration, where + ", \"duration\"",
               "duration " + std::to_string(clip.duration) + " s is longer than the " +
                   std::to_string(static_cast<int>(kMaxClipSeconds)) + " s a keyframe clip may last");

    // A stride is only ever set from its member, so the checks on it are located there.
    if (const Json* stride_value = r.optional_member(document, "stride_m", where)) {
        clip.stride_m = r.number(*stride_value, where + ", \"stride_m\"");
        if (clip.stride_m < 0.0) r.fail(*stride_value, where + ", \"stride_m\"", "stride must not be negative");
        if (clip.in_place && clip.stride_m > 0.0)
            r.fail(*stride_value, where + ", \"stride_m\"", "an in-place clip cannot have a stride");
        if (const Json* travel = r.optional_member(document, "travel", where); clip.stride_m > 0.0 && !travel)
            r.fail(*stride_value, where + ", \"travel\"", "a clip with a stride needs a travel direction");
    }
    if (const Json* travel = r.optional_member(document, "travel", where)) {
        const glm::dvec3 d = r.vec3(*travel, where + ", \"travel\"");
        if (glm::length(d) < 1e-9) r.fail(*travel, where + ", \"travel\"", "travel direction must not be zero");
        clip.travel = glm::normalize(d);
    }
    const glm::dvec3 stride = clip.travel * clip.stride_m;

    bool smooth = false;
    if (const Json* interpolation = r.optional_member(document, "interpolation", where)) {
        const std::string name = r.string(*interpolation, where + ", \"interpolation\"");
        if (name == "smooth")
            smooth = true;
        else if (name != "linear")
            r.fail(*interpolation, where + ", \"interpolation\"", "expected \"linear\" or \"smooth\", found \"" + name + "\"");
    }
    if (const Json* euler = r.optional_member(document, "euler", where)) {
        const std::string name = r.string(*euler, where + ", \"euler\"");
        if (name != "zyx-degrees")
            r.fail(*euler, where + ", \"euler\"",
                   "only \"zyx-degrees\" (R = Rz·Ry·Rx, degrees) is supported, found \"" + name + "\"");
    }

    // Stages: every one present, non-decreasing, inside the clip, the last at the end.
    const Json& stages = r.member(document, "stages", where);
    for (std::size_t s = 0; s < action_stage_count; ++s) {
        const std::string ws = where + ", stage \"" + to_string(static_cast<ActionStage>(s)) + "\"";
        const Json& value = r.member(stages, to_string(static_cast<ActionStage>(s)), where + ", \"stages\"");
        const double t = r.number(value, ws);
        if (t < 0.0 || t > clip.duration + 1e-9)
            r.fail(value, ws,
                   "end time " + std::to_string(t) + " is outside the clip [0, " + std::to_string(clip.duration) + "]");
        if (s > 0 && t < clip.stages.ends[s - 1])
            r.fail(value, ws, "end time " + std::to_string(t) + " comes before the previous stage's end " +
                           std::to_string(clip.stages.ends[s - 1]));
        clip.stages.ends[s] = std::min(t, clip.duration);
    }
    if (std::abs(clip.stages.ends.back() - clip.duration) > 1e-9)
        r.fail(stages["transition"], where + ", stage \"transition\"", "the last stage must end at the clip's duration");
    clip.stages.ends.back() = clip.duration;

    const Json& key_items = r.array(r.member(document, "keys", where), where + ", \"keys\"", kMaxClipKeys);
    if (key_items.size() < 2) r.fail(key_items, where + ", \"keys\"", "a clip needs at least two keys");
    std::vector<KeyPose> keys;
    for (std::size_t k = 0; k < key_items.size(); ++k) {
        const Json& item = key_items[k];
        const std::string wk = where + ", key " + std::to_string(k);
        KeyPose key;
        const Json& t = r.member(item, "t", wk);
        key.t = r.number(t, wk + ", \"t\"");
        if (k == 0 && key.t != 0.0) r.fail(t, wk, "the first key must be at t = 0");
        if (k > 0 && !(key.t > keys.back().t))
            r.fail(t, wk, "key times must increase (" + std::to_string(key.t) + " after " + std::to_string(keys.back().t) +
                           ")");
        if (const Json* root = r.optional_member(item, "root", wk)) key.root = r.vec3(*root, wk + ", \"root\"", scale);
        if (const Json* rotations = r.optional_member(item, "rotations", wk)) {
            if (!rotations->is_object()) r.fail(*rotations, wk + ", \"rotations\"", "expected an object of joint: [rx, ry, rz]");
            for (const auto& [name, value] : rotations->items()) {
                const std::string wj = wk + ", joint " + single_quoted(name);
                const auto j = skeleton.find(name);
                if (!j) r.fail(value, wj, "unknown joint");
                const glm::dvec3 e = r.vec3(value, wj);
                key.rotations.emplace_back(*j, quat_from_euler_zyx(e.x * degree, e.y * degree, e.z * degree));
            }
        }
        keys.push_back(std::move(key));
    }
    if (std::abs(keys.back().t - clip.duration) > 1e-9)
        r.fail(key_items.back(), where + ", key " + std::to_string(keys.size() - 1),
               "the last key must be at the duration (" + std::to_string(clip.duration) + ")");
    keys.back().t = clip.duration;
    for (const KeyPose& key : keys)
        clip.key_times.push_back(key.t);

    if (clip.cyclic) check_cycle(r, key_items.back(), keys, skeleton, stride, where + ", last key");
    build_channels(keys, skeleton, smooth, clip.cyclic, stride, clip);
    try {
        clip.raw.validate(skeleton);
    } catch (const Error& e) {
        throw Error(Location{source, {}, {}, e.location().where}, e.message());
    }
    return clip;
}

KeyframeClip read_keyframe_clip(const std::string& path, const Skeleton& skeleton) {
    return parse_keyframe_clip(read_text(path), display_name(path), skeleton);
}

void scale_root_motion(KeyframeClip& clip, double factor) {
    if (!(factor > 0.0) || !std::isfinite(factor))
        throw Error(Location{{}, {}, {}, "clip " + single_quoted(clip.raw.name)},
                    "root motion scale must be positive, not " + std::to_string(factor));
    // Positions, and the tangents of smooth channels, are linear in the keyed positions.
    for (RawJointTrack& track : clip.raw.tracks)
        if (track.joint == 0)
            for (glm::dvec3& v : track.translation.values)
                v *= factor;
    clip.stride_m *= factor;
}

std::vector<KeyframeClip> read_keyframe_clips(const std::string& folder, const Skeleton& skeleton) {
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::directory_iterator it(folder, ec);
    if (ec) throw Error(Location{folder, {}, {}, {}}, "cannot list the folder: " + ec.message());
    std::vector<std::string> paths;
    for (const fs::directory_entry& entry : it) {
        const std::string name = entry.path().filename().string();
        constexpr std::string_view suffix = ".clip.json";
        if (name.size() > suffix.size() && name.ends_with(suffix)) paths.push_back(entry.path().string());
    }
    std::sort(paths.begin(), paths.end());
    std::vector<KeyframeClip> clips;
    std::unordered_set<std::string> names;
    for (const std::string& path : paths) {
        clips.push_back(read_keyframe_clip(path, skeleton));
        if (!names.insert(clips.back().raw.name).second)
            throw Error(Location{path, {}, {}, "\"name\""}, "clip name '" + clips.back().raw.name + "' is used twice");
    }
    std::sort(clips.begin(), clips.end(),
              [](const KeyframeClip& a, const KeyframeClip& b) { return a.raw.name < b.raw.name; });
    return clips;
}

} // namespace smd::animation
