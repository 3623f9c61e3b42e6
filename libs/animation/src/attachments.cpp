// Helpers that stay with the body (attachments.hpp): found from the character's own clips, put back
// in every pose the transfer writes.

#include <smd/animation/attachments.hpp>
#include <smd/animation/pose.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace smd::animation {

namespace {

// 0: helper, 1: the pelvis or one of its ancestors, 2: the body (the pelvis's descendants).
std::vector<int> roles_of(const Skeleton& skeleton, std::size_t pelvis) {
    std::vector<int> role(skeleton.size(), 0);
    if (pelvis >= skeleton.size()) return role;
    const std::vector<bool> body = subtree_of(skeleton, pelvis);
    for (std::size_t j = 0; j < skeleton.size(); ++j)
        if (body[j] && j != pelvis) role[j] = 2;
    for (int j = static_cast<int>(pelvis); j >= 0; j = skeleton.joints[static_cast<std::size_t>(j)].parent)
        role[static_cast<std::size_t>(j)] = 1;
    return role;
}

double scale_of(const glm::dmat4& m) { return glm::length(glm::dvec3(m[0])); }

} // namespace

double rest_height(const Skeleton& skeleton, const glm::dmat4& placement) {
    std::vector<glm::dmat4> world(skeleton.size());
    forward_kinematics(skeleton, rest_pose(skeleton), world, placement);
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const glm::dmat4& m : world) {
        lo = std::min(lo, m[3].y);
        hi = std::max(hi, m[3].y);
    }
    return world.empty() ? 1e-9 : std::max(hi - lo, 1e-9);
}

std::vector<Attachment> find_attachments(const Skeleton& skeleton, const SkeletonPartition& partition,
                                         std::span<const Clip> clips, const glm::dmat4& placement,
                                         const AttachmentParams& params) {
    const std::size_t n = skeleton.size();
    const std::vector<int> role = roles_of(skeleton, partition.pelvis);
    std::vector<std::size_t> helpers, body;
    for (std::size_t j = 0; j < n; ++j) {
        if (role[j] == 0)
            helpers.push_back(j);
        else if (role[j] == 2 || j == partition.pelvis)
            body.push_back(j);
    }
    std::size_t total = 0;
    for (const Clip& c : clips)
        if (c.joint_count() == n) total += c.frame_count();
    if (helpers.empty() || body.empty() || total == 0) return {};
    const std::size_t stride = std::max<std::size_t>(1, (total + params.max_frames - 1) / std::max<std::size_t>(params.max_frames, 1));

    // Per (helper, body joint), per frame read: the helper's position in the body joint's frame and
    // that frame's scale (to read distances in the character's units).
    std::vector<std::pair<std::size_t, std::size_t>> frames; // (clip, frame)
    std::size_t index = 0;
    for (std::size_t c = 0; c < clips.size(); ++c) {
        if (clips[c].joint_count() != n) continue;
        for (std::size_t f = 0; f < clips[c].frame_count(); ++f, ++index)
            if (index % stride == 0) frames.emplace_back(c, f);
    }
    const std::size_t count = frames.size(), pairs = helpers.size() * body.size();
    std::vector<glm::dvec3> p(pairs * count);
    std::vector<double> scale(body.size() * count);
    std::vector<glm::dmat4> world(n);
    for (std::size_t i = 0; i < count; ++i) {
        forward_kinematics(skeleton, clips[frames[i].first].frame(frames[i].second), world, placement);
        for (std::size_t b = 0; b < body.size(); ++b) {
            const glm::dmat4 inverse = glm::inverse(world[body[b]]);
            scale[b * count + i] = scale_of(world[body[b]]);
            for (std::size_t h = 0; h < helpers.size(); ++h)
                p[(h * body.size() + b) * count + i] = glm::dvec3(inverse * world[helpers[h]][3]);
        }
    }
    // The place: the component-wise median (a clip that stretches the rig, a death or a roll, does
    // not move it); the spread: the median distance from it. A foot on its shin's end is there in
    // most frames; a pole target that swings with the knee is not near any one joint.
    const auto median = [](std::vector<double>& v) {
        const auto mid = v.begin() + std::ptrdiff_t(v.size() / 2);
        std::nth_element(v.begin(), mid, v.end());
        return *mid;
    };
    const double limit = params.max_spread * rest_height(skeleton, placement);
    std::vector<double> values(count);
    std::vector<Attachment> out;
    for (std::size_t h = 0; h < helpers.size(); ++h) {
        Attachment best;
        best.joint = helpers[h];
        best.spread = std::numeric_limits<double>::infinity();
        for (std::size_t b = 0; b < body.size(); ++b) {
            const glm::dvec3* x = p.data() + (h * body.size() + b) * count;
            glm::dvec3 place(0.0);
            for (int c = 0; c < 3; ++c) {
                for (std::size_t i = 0; i < count; ++i)
                    values[i] = x[i][c];
                place[c] = median(values);
            }
            for (std::size_t i = 0; i < count; ++i)
                values[i] = glm::length(x[i] - place) * scale[b * count + i];
            const double spread = median(values);
            if (spread < best.spread) {
                best.anchor = body[b];
                best.offset = place;
                best.spread = spread;
            }
        }
        if (best.spread <= limit) out.push_back(best);
    }
    return out; // helpers are in skeleton order: parents first
}

std::vector<Attachment> find_attachments(const CharacterFile& file, const SkeletonPartition& partition,
                                         const AttachmentParams& params) {
    const std::vector<int> role = roles_of(file.skeleton, partition.pelvis);
    if (std::find(role.begin(), role.end(), 0) == role.end()) return {}; // no helper
    std::vector<Clip> clips;
    clips.reserve(file.clips.size());
    for (const RawClip& raw : file.clips)
        clips.push_back(build_clip(raw, file.skeleton, 15.0));
    return find_attachments(file.skeleton, partition, clips, to_matrix(file.placement), params);
}

void keep_attached(const Skeleton& skeleton, std::span<const Attachment> attachments, std::span<Transform> pose) {
    if (attachments.empty()) return;
    const std::size_t n = skeleton.size();
    std::vector<glm::dmat4> world(n);
    forward_kinematics(skeleton, pose, world);
    // The anchors are body joints, which no helper moves: their frames are final. The helpers (and
    // their descendants) are recomputed in order as they are put back.
    std::vector<glm::dvec3> target(attachments.size());
    for (std::size_t k = 0; k < attachments.size(); ++k)
        target[k] = glm::dvec3(world[attachments[k].anchor] * glm::dvec4(attachments[k].offset, 1.0));
    std::size_t next = 0;
    for (std::size_t j = 0; j < n; ++j) {
        const int parent = skeleton.joints[j].parent;
        const glm::dmat4 parent_world = parent < 0 ? glm::dmat4(1.0) : world[static_cast<std::size_t>(parent)];
        while (next < attachments.size() && attachments[next].joint < j)
            ++next;
        if (next < attachments.size() && attachments[next].joint == j) {
            pose[j].translation = glm::dvec3(glm::inverse(parent_world) * glm::dvec4(target[next], 1.0));
            ++next;
        }
        world[j] = parent_world * to_matrix(pose[j]);
    }
}

void keep_attached(const Skeleton& skeleton, std::span<const Attachment> attachments, Clip& clip) {
    if (attachments.empty() || clip.joint_count() != skeleton.size()) return;
    for (std::size_t f = 0; f < clip.frame_count(); ++f)
        keep_attached(skeleton, attachments, clip.frame(f));
}

std::vector<double> attachment_errors(const Skeleton& skeleton, std::span<const Attachment> attachments,
                                      const Clip& clip, const glm::dmat4& placement) {
    std::vector<double> out(attachments.size(), 0.0);
    if (clip.joint_count() != skeleton.size()) return out;
    std::vector<glm::dmat4> world(skeleton.size());
    for (std::size_t f = 0; f < clip.frame_count(); ++f) {
        forward_kinematics(skeleton, clip.frame(f), world, placement);
        for (std::size_t k = 0; k < attachments.size(); ++k) {
            const glm::dvec3 held(world[attachments[k].anchor] * glm::dvec4(attachments[k].offset, 1.0));
            out[k] = std::max(out[k], glm::length(glm::dvec3(world[attachments[k].joint][3]) - held));
        }
    }
    return out;
}

} // namespace smd::animation
