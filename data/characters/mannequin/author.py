#!/usr/bin/python3
"""Authoring help for the mannequin's keyframe clips (smd-keyframes/1, see ../README.md).

The clips in clips/ are the data; this script is how they were made: each action is a few key
poses described with body-level controls (root position, spine bends, limb directions, feet placed
on the ground by two-bone IK) and written out as the per-joint Euler angles the format stores.
Edit the clip files directly or edit this script and rerun it:

    /usr/bin/python3 data/characters/mannequin/author.py      # rewrites clips/*.clip.json

Pure Python (no numpy). Conventions as in the format: metres, degrees, R = Rz·Ry·Rx, character
frame +X left, +Y up, +Z front. The plausibility checks are the C++ tests
(tests/animation/test_mannequin.cpp, "[mannequin]").
"""

import copy
import json
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))
RIG = json.load(open(os.path.join(HERE, "rig.json")))
OFFSET = {j["name"]: j["translation"] for j in RIG["joints"]}
PARENT = {j["name"]: j["parent"] for j in RIG["joints"]}
ORDER = [j["name"] for j in RIG["joints"]]
REST_ROOT = OFFSET["Hips"]
THIGH = -OFFSET["LeftLeg"][1]
SHIN = -OFFSET["LeftFoot"][1]
ANKLE_HEIGHT = 0.08
HEEL = [0.0, -0.08, -0.03]       # sole points in the ankle's frame
TOE_JOINT = OFFSET["LeftToeBase"]  # ball of the foot, in the ankle's frame
TOE_HEIGHT = ANKLE_HEIGHT + TOE_JOINT[1]

# --- tiny linear algebra --------------------------------------------------------------------


def mat(rows):
    return [list(r) for r in rows]


def mul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def tr(a):
    return [[a[j][i] for j in range(3)] for i in range(3)]


def mv(a, v):
    return [sum(a[i][k] * v[k] for k in range(3)) for i in range(3)]


def add(a, b):
    return [x + y for x, y in zip(a, b)]


def sub(a, b):
    return [x - y for x, y in zip(a, b)]


def scale(a, s):
    return [x * s for x in a]


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def norm(a):
    return math.sqrt(dot(a, a))


def unit(a):
    n = norm(a)
    return [x / n for x in a]


I3 = mat([[1, 0, 0], [0, 1, 0], [0, 0, 1]])


def rx(d):
    c, s = math.cos(math.radians(d)), math.sin(math.radians(d))
    return mat([[1, 0, 0], [0, c, -s], [0, s, c]])


def ry(d):
    c, s = math.cos(math.radians(d)), math.sin(math.radians(d))
    return mat([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def rz(d):
    c, s = math.cos(math.radians(d)), math.sin(math.radians(d))
    return mat([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def euler(e):
    """R = Rz · Ry · Rx from [rx, ry, rz] degrees."""
    return mul(rz(e[2]), mul(ry(e[1]), rx(e[0])))


def to_euler(r):
    p = math.asin(max(-1.0, min(1.0, -r[2][0])))
    t = math.atan2(r[2][1], r[2][2])
    g = math.atan2(r[1][0], r[0][0])
    return [math.degrees(t), math.degrees(p), math.degrees(g)]


def axis_angle(axis, deg):
    x, y, z = unit(axis)
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    C = 1 - c
    return mat([[c + x * x * C, x * y * C - z * s, x * z * C + y * s],
                [y * x * C + z * s, c + y * y * C, y * z * C - x * s],
                [z * x * C - y * s, z * y * C + x * s, c + z * z * C]])


def arc(a, b):
    """Shortest rotation taking direction a to direction b."""
    a, b = unit(a), unit(b)
    c = max(-1.0, min(1.0, dot(a, b)))
    axis = cross(a, b)
    if norm(axis) < 1e-9:
        return I3 if c > 0 else axis_angle([0, 1, 0] if abs(a[1]) < 0.9 else [1, 0, 0], 180)
    return axis_angle(axis, math.degrees(math.acos(c)))


def frame(y_axis, z_hint):
    """Rotation whose columns are x, y, z with y along y_axis and z as close as possible to z_hint."""
    y = unit(y_axis)
    z = unit(sub(z_hint, scale(y, dot(z_hint, y))))
    x = cross(y, z)
    return [[x[i], y[i], z[i]] for i in range(3)]


def mirror_dir(v):
    return [-v[0], v[1], v[2]]


def mirror_euler(e):
    """The same rotation seen on the other side of the body (reflection x → −x)."""
    return [e[0], -e[1], -e[2]]


# --- a pose -----------------------------------------------------------------------------------


class Pose:
    """Local rotations (matrices) and the root position; FK on demand."""

    def __init__(self, root=None, hips=(0, 0, 0)):
        self.root = list(root or REST_ROOT)
        self.local = {name: I3 for name in ORDER}
        self.authored = {}  # joint → Euler angles written as given (keeps 360° turns readable)
        self.set("Hips", hips)

    def set(self, joint, e):
        self.local[joint] = euler(e)
        self.authored[joint] = list(e)

    def set_matrix(self, joint, m):
        self.local[joint] = m
        self.authored.pop(joint, None)

    def world(self, joint):
        """(rotation, position) of a joint in the character frame."""
        chain = []
        j = joint
        while j is not None:
            chain.append(j)
            j = PARENT[j]
        r, p = I3, [0.0, 0.0, 0.0]
        for j in reversed(chain):
            off = self.root if j == "Hips" else OFFSET[j]
            p = add(p, mv(r, off))
            r = mul(r, self.local[j])
        return r, p

    def point(self, joint, local_point):
        r, p = self.world(joint)
        return add(p, mv(r, local_point))

    # Arms: directions in the chest (Spine2) frame, given for the left arm; side "R" mirrors them.
    def arm(self, side, upper, fore, hand=None, clavicle=(0, 0, 0)):
        s = "Left" if side == "L" else "Right"
        m = (lambda v: v) if side == "L" else mirror_dir
        rest = [1, 0, 0] if side == "L" else [-1, 0, 0]
        self.set(s + "Shoulder", clavicle if side == "L" else mirror_euler(clavicle))
        chest, _ = self.world("Spine2")
        for joint, d in ((s + "Arm", upper), (s + "ForeArm", fore), (s + "Hand", hand if hand else fore)):
            parent, _ = self.world(PARENT[joint])
            target = mv(tr(parent), mv(chest, m(unit(d))))
            self.set_matrix(joint, arc(rest, target))

    # Legs in the air: thigh and shin directions in the pelvis frame, foot and toe Euler angles.
    def leg_aim(self, side, thigh, shin, foot=(0, 0, 0), toe=(0, 0, 0)):
        s = "Left" if side == "L" else "Right"
        m = (lambda v: v) if side == "L" else mirror_dir
        pelvis, _ = self.world("Hips")
        for joint, d in ((s + "UpLeg", thigh), (s + "Leg", shin)):
            parent, _ = self.world(PARENT[joint])
            target = mv(tr(parent), mv(pelvis, m(unit(d))))
            self.set_matrix(joint, arc([0, -1, 0], target))
        self.set(s + "Foot", foot if side == "L" else mirror_euler(foot))
        self.set(s + "ToeBase", toe)

    # Legs on the ground: two-bone IK to an ankle position with a world foot orientation.
    def leg_ik(self, side, ankle, foot_rotation, toe=(0, 0, 0), knee=None):
        s = "Left" if side == "L" else "Right"
        pelvis, _ = self.world("Hips")
        _, hip = self.world(s + "UpLeg")
        fwd = knee if knee else mv(foot_rotation, [0, 0, 1])
        d = sub(ankle, hip)
        dist = norm(d)
        reach = THIGH + SHIN
        if dist > reach - 1e-4:
            self.stretched = max(getattr(self, "stretched", 0.0), dist - reach)
            dist = reach - 1e-4
        u = unit(d)
        a = (THIGH ** 2 - SHIN ** 2 + dist ** 2) / (2 * dist)
        h = math.sqrt(max(THIGH ** 2 - a * a, 0.0))
        v = unit(sub(fwd, scale(u, dot(fwd, u))))
        knee_p = add(hip, add(scale(u, a), scale(v, h)))
        thigh = unit(sub(knee_p, hip))
        shin = unit(sub(add(hip, scale(u, dist)), knee_p))
        self.set_matrix(s + "UpLeg", mv_frame(tr(pelvis), frame(scale(thigh, -1), v)))
        up_r, _ = self.world(s + "UpLeg")
        self.set_matrix(s + "Leg", mv_frame(tr(up_r), frame(scale(shin, -1), v)))
        leg_r, _ = self.world(s + "Leg")
        self.set_matrix(s + "Foot", mul(tr(leg_r), foot_rotation))
        self.set(s + "ToeBase", toe)

    # Foot placements (world x, z of the ball or heel), returning the ankle and foot rotation.
    def foot_flat(self, side, x, z, yaw=0.0, lift=0.0):
        return self.leg_ik(side, [x, ANKLE_HEIGHT + lift, z], ry(yaw))

    def foot_heel(self, side, heel_x, heel_z, pitch, yaw=0.0):
        """Heel on the ground, toes up by `pitch` degrees (pitch < 0 in rx terms)."""
        r = mul(ry(yaw), rx(pitch))
        ankle = sub([heel_x, 0.0, heel_z], mv(r, HEEL))
        return self.leg_ik(side, ankle, r)

    def foot_ball(self, side, ball_x, ball_z, pitch, yaw=0.0):
        """Ball of the foot (toe joint) on the ground, heel raised by `pitch` degrees, toes flat."""
        r = mul(ry(yaw), rx(pitch))
        ankle = sub([ball_x, TOE_HEIGHT, ball_z], mv(r, TOE_JOINT))
        return self.leg_ik(side, ankle, r, toe=(-pitch, 0, 0))

    def key(self, t):
        rotations = {}
        for j in ORDER:
            e = self.authored.get(j)
            if e is None:
                e = to_euler(self.local[j])
            e = [round(x, 1) + 0.0 for x in e]
            if any(abs(x) > 1e-9 for x in e):
                rotations[j] = e
        return {"t": round(t, 4), "root": [round(x, 4) + 0.0 for x in self.root], "rotations": rotations}


def mv_frame(a, b):
    return mul(a, b)


# --- writing --------------------------------------------------------------------------------

STAGES = ["preparation", "anticipation", "execution", "follow_through", "transition"]


def fmt_num(x):
    s = ("%.4f" % x).rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def fmt_vec(v):
    return "[" + ", ".join(fmt_num(x) for x in v) + "]"


# Stage ends are extreme poses (thesis §5.3.2, after Bishko 2014: speed and acceleration both
# vanish there), and animators key them so: the pose is keyed twice, HOLD apart (3 frames at
# 30 fps), and the smooth (monotone cubic) interpolation eases into and out of it with zero velocity
# — keyed once, the pose is passed through at speed, since a component's tangent is zero only where
# that component happens to turn. The hold is added to the clip (every later key moves on by HOLD,
# so the motion between the poses keeps its timing) and its stage ends halfway through it.
HOLD = 0.1


def hold_stage_ends(keys, stages):
    """Each interior stage end must be a key time (the stage's extreme pose); that key is held for
    HOLD seconds. Returns the keys and the stage ends, both moved on by the holds before them."""
    duration = keys[-1]["t"]
    ends = sorted(set(t for t in stages if 0.0 < t < duration - 1e-9))
    for end in ends:
        if not any(abs(k["t"] - end) < 1e-9 for k in keys):
            raise ValueError("stage end %s is not a key time" % end)
    out, shift, held_at = [], 0.0, {}
    for key in keys:
        t = key["t"]
        key = copy.deepcopy(key)
        key["t"] = round(t + shift, 4)
        out.append(key)
        if any(abs(t - e) < 1e-9 for e in ends):
            held_at[t] = round(t + shift + HOLD / 2, 4)
            shift += HOLD
            held = copy.deepcopy(key)
            held["t"] = round(t + shift, 4)
            out.append(held)
    return out, [held_at.get(t, round(t + shift, 4) if t >= duration - 1e-9 else t) for t in stages]


def write_clip(filename, name, keys, stages, cyclic=False, in_place=True, jumping=False, stride=0.0,
               travel=None, interpolation="smooth", notes="", hold=True):
    if hold:
        keys, stages = hold_stage_ends(keys, stages)
    if "hips" in keys[0]:
        keys = bake(keys)
    duration = keys[-1]["t"]
    lines = ["{",
             '  "format": "smd-keyframes/1",',
             '  "name": %s,' % json.dumps(name),
             '  "rig": "mannequin",']
    if notes:
        lines.append('  "notes": %s,' % json.dumps(notes, ensure_ascii=False))
    lines.append('  "cyclic": %s, "in_place": %s, "jumping": %s,' % (
        json.dumps(cyclic), json.dumps(in_place), json.dumps(jumping)))
    if stride:
        lines.append('  "stride_m": %s, "travel": %s,' % (fmt_num(stride), fmt_vec(travel)))
    lines.append('  "duration": %s, "interpolation": "%s", "euler": "zyx-degrees",' % (fmt_num(duration), interpolation))
    lines.append('  "stages": { ' + ", ".join('"%s": %s' % (s, fmt_num(t)) for s, t in zip(STAGES, stages)) + " },")
    lines.append('  "keys": [')
    for i, k in enumerate(keys):
        rot = k["rotations"]
        body = ",\n".join('      "%s": %s' % (j, fmt_vec(rot[j])) for j in ORDER if j in rot)
        entry = '    { "t": %s, "root": %s,\n      "rotations": {\n%s } }' % (fmt_num(k["t"]), fmt_vec(k["root"]), body.replace("\n      ", "\n        ").replace('      "', '        "', 1))
        lines.append(entry + ("," if i + 1 < len(keys) else ""))
    lines.append("  ]")
    lines.append("}")
    with open(os.path.join(HERE, "clips", filename), "w") as f:
        f.write("\n".join(lines) + "\n")
    stretched = [k for k in keys if k.get("stretched", 0) > 0.005]
    if stretched:
        print("%s: legs over-stretched at t = %s" % (name, [k["t"] for k in stretched]))


def finish(pose, t):
    k = pose.key(t)
    k["stretched"] = getattr(pose, "stretched", 0.0)
    return k


def strip(keys):
    for k in keys:
        k.pop("stretched", None)
    return keys


# --- locomotion -----------------------------------------------------------------------------


def smoothstep(x):
    x = max(0.0, min(1.0, x))
    return x * x * (3 - 2 * x)


def lerp(a, b, u):
    return a + (b - a) * u


FOOT_X = 0.085
HEEL_RISE, TOE_OFF = 0.40, 0.60


def walk_foot(pose, side, phi, strike_z, stride, x, swing_lift=0.09):
    """One foot of a forward gait cycle; phi = 0 at this foot's heel strike at strike_z."""
    if phi < 0.1:
        return pose.foot_heel(side, x, strike_z, lerp(-15, 0, smoothstep(phi / 0.1)))
    if phi < HEEL_RISE:
        return pose.foot_flat(side, x, strike_z + 0.03)
    ball_z = strike_z + 0.03 + TOE_JOINT[2]
    if phi <= TOE_OFF:
        return pose.foot_ball(side, x, ball_z, lerp(0, 38, (phi - HEEL_RISE) / (TOE_OFF - HEEL_RISE)))
    # Swing: from the toe-off ankle to the next heel strike, lifted in the middle.
    s = (phi - TOE_OFF) / (1.0 - TOE_OFF)
    r_off = rx(38)
    a_off = sub([x, TOE_HEIGHT, ball_z], mv(r_off, TOE_JOINT))
    r_on = rx(-15)
    a_on = sub([x, 0.0, strike_z + stride], mv(r_on, HEEL))
    # Lift off quickly, arrive over the strike point early and come down onto the heel.
    u = smoothstep(s / 0.9)
    ankle = [x, lerp(a_off[1], a_on[1], u) + swing_lift * math.sin(math.pi * s ** 0.6), lerp(a_off[2], a_on[2], u)]
    pitch = lerp(38, -15, smoothstep(min(1.0, s * 1.4)))
    return pose.leg_ik(side, ankle, rx(pitch), toe=(-max(0.0, 38 - 60 * s), 0, 0) if s < 0.6 else (0, 0, 0))


def walk_pose(phase, stride, arm_swing=22.0):
    root_y = 0.945 - 0.015 * math.cos(4 * math.pi * phase)
    root = [0.02 * math.sin(2 * math.pi * phase), root_y, stride * phase]
    pose = Pose(root, hips=(3, -5 * math.cos(2 * math.pi * phase), 0))
    pose.set("Spine", (2, 0, 0))
    pose.set("Spine1", (2, 4 * math.cos(2 * math.pi * phase), 0))
    pose.set("Spine2", (1, 5 * math.cos(2 * math.pi * phase), 0))
    pose.set("Neck", (-2, 0, 0))
    pose.set("Head", (-2, 0, 0))
    zl0 = 0.24 * stride / 1.2
    walk_foot(pose, "L", phase, zl0, stride, FOOT_X)
    if phase >= 0.5:
        walk_foot(pose, "R", phase - 0.5, zl0 + stride / 2, stride, -FOOT_X)
    else:
        walk_foot(pose, "R", phase + 0.5, zl0 - stride / 2, stride, -FOOT_X)
    for side, sign in (("L", -1), ("R", 1)):
        a = math.radians(sign * arm_swing * math.cos(2 * math.pi * phase))  # + forward
        bend = math.radians(18 + 12 * (math.degrees(a) / arm_swing + 1) / 2)
        pose.arm(side, [0.15, -math.cos(a), math.sin(a)], [0.1, -math.cos(a + bend), math.sin(a + bend)])
    return pose


def gait_clip(filename, name, stride, duration, travel_sign=1.0, keys_per_cycle=10):
    keys = []
    for k in range(keys_per_cycle):
        phase = k / keys_per_cycle
        p = walk_pose(phase, stride)
        kk = finish(p, phase * duration)
        keys.append(kk)
    last = json.loads(json.dumps(keys[0]))
    last["t"] = duration
    last["root"][2] = round(last["root"][2] + stride, 4)
    keys.append(last)
    if travel_sign < 0:
        # Walking backwards is the forward cycle played in reverse: toes land first, heels lift last.
        rev = []
        for k in reversed(keys):
            r = json.loads(json.dumps(k))
            r["t"] = round(duration - k["t"], 4)
            r["root"][2] = round(k["root"][2] - stride, 4)
            rev.append(r)
        keys = rev
    return keys


def main_locomotion():
    # No holds in the travelling cycles: a walker never stops (the stage ends are support changes).
    keys = gait_clip("walk.clip.json", "Walk", 1.2, 1.0)
    # Stage ends of a travelling cycle are its support changes (stages.hpp, analyze_gait_stages):
    # right toe-off at phase 0.1, right heel strike at 0.5 and left toe-off at TOE_OFF = 0.6.
    write_clip("walk.clip.json", "Walk", keys, [0.1, 0.5, TOE_OFF, 1.0, 1.0], cyclic=True, in_place=False,
               hold=False, stride=1.2, travel=[0, 0, 1],
               notes="One gait cycle from the left heel strike; the stages are its support phases: preparation = "
                     "double support (left loading response) until the right toe-off, anticipation = left single "
                     "support, execution = double support (the weight moves onto the right foot) until the left "
                     "toe-off, follow-through = right single support up to the next left heel strike; transition "
                     "is empty (the next cycle follows).")
    keys = gait_clip("walk_back.clip.json", "Walk Back", 0.9, 1.1, travel_sign=-1.0)
    # The forward cycle's support changes mirrored in time (t -> 1 - phase): the left toe lands at
    # 1 - TOE_OFF, the right foot lifts at 0.5 (its heel strike reversed) and lands at 0.9 (its
    # toe-off reversed); the left heel lifting at the end is the contact the loop shares.
    write_clip("walk_back.clip.json", "Walk Back", keys, [round(1.1 * (1 - TOE_OFF), 4), 0.55, 0.99, 1.1, 1.1],
               cyclic=True, in_place=False, hold=False, stride=0.9, travel=[0, 0, -1],
               notes="The forward cycle reversed in time (toes land first), starting in the right single support; "
                     "the stages are its support phases: preparation = right single support until the left toe "
                     "lands, anticipation = double support until the right foot lifts, execution = left single "
                     "support until the right toe lands, follow-through = double support to the end; transition "
                     "is empty.")



def side_step_clip(side_sign):
    """Side steps towards +X (side_sign = 1, the character's left) or −X: the leading foot steps out
    wide, the trailing foot closes in; the root moves at a constant speed."""
    stride, duration = 0.4, 1.0
    lead, trail = ("L", "R") if side_sign > 0 else ("R", "L")
    keys = []
    n = 10
    for k in range(n):
        ph = k / n
        root_x = side_sign * stride * ph
        p = Pose([root_x, 0.945 - 0.012 * math.sin(2 * math.pi * ph) ** 2, 0.0], hips=(2, 0, -side_sign * 3 * math.sin(2 * math.pi * ph)))
        p.set("Spine", (2, 0, 0))
        p.set("Spine2", (0, 0, side_sign * 2 * math.sin(2 * math.pi * ph)))
        p.set("Head", (-2, 0, 0))

        def foot(s_, start_x, t0, t1):
            if ph <= t0:
                x, lift = start_x, 0.0
            elif ph >= t1:
                x, lift = start_x + side_sign * stride, 0.0
            else:
                u = (ph - t0) / (t1 - t0)
                x, lift = start_x + side_sign * stride * smoothstep((u - 0.1) / 0.7), 0.07 * math.sin(math.pi * u ** 0.7)
            yaw = 5 if s_ == "L" else -5
            p.foot_flat(s_, x, 0.0, yaw, lift)
        foot(lead, side_sign * 0.07, 0.0, 0.4)
        foot(trail, -side_sign * 0.07, 0.5, 0.9)
        for s_ in ("L", "R"):
            p.arm(s_, [0.22, -1, 0.05], [0.15, -1, 0.2])
        keys.append(finish(p, ph * duration))
    last = json.loads(json.dumps(keys[0]))
    last["t"] = duration
    last["root"][0] = round(last["root"][0] + side_sign * stride, 4)
    keys.append(last)
    return keys, stride


# --- standing actions ---------------------------------------------------------------------------

RELAX = ([0.17, -1, 0.0], [0.12, -1, 0.12])
GUARD = ([0.3, -0.7, 0.5], [-0.35, 0.75, 0.5])
STAND_Y = 0.955
L_FOOT = (0.10, 0.0, 6)
R_FOOT = (-0.10, 0.0, -6)


def stand(t, dy=0.0, dx=0.0, dz=0.0, root=None, **kw):
    """A key pose description (solved by `solve`): root, spine bend spread over the three spine
    joints, arms by direction, feet planted (IK) unless a leg is given by direction."""
    spec = dict(hips=(0, 0, 0), bend=(0, 0, 0), neck=(0, 0, 0), head=(0, 0, 0), L=RELAX, R=RELAX, lfoot=L_FOOT,
                rfoot=R_FOOT, lleg=None, rleg=None)
    spec.update(kw)
    spec["t"] = t
    spec["root"] = list(root) if root else [dx, STAND_Y + dy, dz]
    return spec


def lerp_param(a, b, u):
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        return a + (b - a) * u
    if isinstance(a, str) or isinstance(b, str):
        if a != b:
            raise ValueError("incompatible")
        return a
    if a is None or b is None:
        if a is not b:
            raise ValueError("incompatible")
        return None
    if len(a) != len(b):
        raise ValueError("incompatible")
    return [lerp_param(x, y, u) for x, y in zip(a, b)]


def bake(specs, max_root_step=0.05):
    """Solves key descriptions into keys. Where the root moves over planted feet, in-between keys are
    solved too (parameters eased between the two keys, IK re-run), so feet stay planted between keys."""
    keys = []
    for i, a in enumerate(specs):
        keys.append(solve(a))
        if i + 1 == len(specs):
            break
        b = specs[i + 1]
        dist = norm(sub(b["root"], a["root"]))
        pieces = int(math.ceil(dist / max_root_step))
        planted = all(spec[leg] is None for spec in (a, b) for leg in ("lleg", "rleg"))
        if pieces < 2 or not planted:
            continue
        try:
            mids = []
            for k in range(1, pieces):
                u = k / pieces
                w = smoothstep(u) if a.get("ease", True) else u
                m = {key: lerp_param(a[key], b[key], w) for key in a if key not in ("t", "ease")}
                m["t"] = round(a["t"] + (b["t"] - a["t"]) * u, 4)
                mids.append(m)
        except ValueError:
            continue
        keys.extend(solve(m) for m in mids)
    return keys


def solve(spec):
    t, root = spec["t"], spec["root"]
    hips, bend, neck, head = spec["hips"], spec["bend"], spec["neck"], spec["head"]
    L, R, lfoot, rfoot, lleg, rleg = spec["L"], spec["R"], spec["lfoot"], spec["rfoot"], spec["lleg"], spec["rleg"]
    p = Pose(root, hips)
    for j in ("Spine", "Spine1", "Spine2"):
        p.set(j, [b / 3 for b in bend])
    p.set("Neck", neck)
    p.set("Head", head)
    p.arm("L", *L)
    p.arm("R", *R)
    for side, foot, leg in (("L", lfoot, lleg), ("R", rfoot, rleg)):
        if leg is not None:
            p.leg_aim(side, *leg)
        elif isinstance(foot[0], str):
            getattr(p, "foot_" + foot[0])(side, *foot[1:])
        else:
            p.foot_flat(side, *foot)
    return finish(p, t)


def cycle_close(keys, duration):
    last = dict(keys[0])
    last["t"] = duration
    return keys + [last]


def main_actions():
    # Idle: one breath with a slow weight shift; loops.
    keys = [stand(0.0),
            stand(0.6, dy=-0.005, dx=0.012, bend=(-2, 0, 1), head=(-1, 2, 0), L=([0.18, -1, 0.02], [0.13, -1, 0.14]),
                  R=([0.16, -1, -0.01], [0.11, -1, 0.1])),
            stand(1.2, dy=0.004, bend=(-3, 0, 0), head=(-3, 0, 0), L=([0.19, -1, 0.0], [0.13, -1, 0.1]),
                  R=([0.19, -1, 0.0], [0.13, -1, 0.1])),
            stand(1.8, dy=-0.005, dx=-0.012, bend=(-1, 0, -1), head=(-1, -2, 0), L=([0.16, -1, -0.01], [0.11, -1, 0.1]),
                  R=([0.18, -1, 0.02], [0.13, -1, 0.14]))]
    write_clip("idle.clip.json", "Idle", cycle_close(keys, 2.4), [0.0, 0.6, 1.2, 1.8, 2.4], cyclic=True,
               notes="One breath: no preparation (an idle has none), anticipation = exhale with the weight over "
                     "the left foot, execution = inhale (chest up), follow-through = weight over the right foot, "
                     "transition = back to the first pose.")

    # Punch: right straight from a guard; the torso winds back, then turns into the strike.
    guard = dict(L=GUARD, R=GUARD)
    keys = [stand(0.0),
            stand(0.3, dy=-0.02, hips=(0, 5, 0), bend=(5, 5, 0), **guard),
            stand(0.55, dy=-0.04, hips=(0, -12, 0), bend=(6, -20, 0), L=GUARD,
                  R=([0.35, -0.5, -0.5], [-0.1, 0.8, 0.6]), head=(0, 10, 0)),
            stand(0.72, dy=-0.05, dz=0.03, hips=(0, 10, 0), bend=(8, 20, 0), L=([0.35, -0.7, 0.4], [-0.4, 0.75, 0.4]),
                  R=([0.3, 0.1, 1], [0.3, 0.12, 1]), head=(0, -18, 0)),
            stand(0.95, dy=-0.04, hips=(0, 8, 0), bend=(6, 10, 0), L=GUARD,
                  R=([0.15, -0.4, 0.8], [-0.3, 0.6, 0.8]), head=(0, -8, 0)),
            stand(1.5)]
    write_clip("punch.clip.json", "Punch", keys, [0.3, 0.55, 0.72, 0.95, 1.5],
               notes="Guard (preparation), wind-up with the right fist drawn back (anticipation), straight "
                     "strike at shoulder height (execution), recoil to the guard (follow-through), rest.")



def ball_of(foot, dz=0.0):
    """("ball", x, z, pitch, yaw) placement of a flat (x, z, yaw) foot's ball, for heel raises."""
    x, z, yaw = foot
    return lambda pitch: ("ball", x + TOE_JOINT[2] * math.sin(math.radians(yaw)),
                          z + dz + TOE_JOINT[2] * math.cos(math.radians(yaw)), pitch, yaw)


def moved(foot, dz=0.0, dx=0.0):
    return (foot[0] + dx, foot[1] + dz, foot[2])


ARMS_BACK = ([0.15, -0.75, -0.65], [0.1, -0.8, -0.55])
ARMS_UP_FWD = ([0.15, 0.75, 0.65], [0.1, 0.8, 0.55])
ARMS_FWD = ([0.2, -0.2, 1], [0.15, -0.1, 1])
TUCK_ARMS = ([0.25, -0.45, 0.85], [0.0, -0.85, 0.5])
TUCK_LEG = ([0, -0.15, 1], [0, -1, -0.25], (25, 0, 0))
REACH_LEG = ([0, -1, 0.35], [0, -1, 0.05], (15, 0, 0))
BENT_LEG = ([0, -1, 0.35], [0, -1, -0.3], (20, 0, 0))


def jump_family():
    # Jump: crouch, take-off from the balls of the feet, flight (root up ~0.4 m), landing 0.5 m ahead.
    d = 0.5
    lb, rb = ball_of(L_FOOT), ball_of(R_FOOT)
    lf, rf = moved(L_FOOT, d), moved(R_FOOT, d)
    keys = [stand(0.0, lfoot=lb(0), rfoot=rb(0)),
            stand(0.25, dy=-0.04, bend=(6, 0, 0), L=ARMS_FWD, R=ARMS_FWD, lfoot=lb(0), rfoot=rb(0)),
            stand(0.55, dy=-0.24, bend=(30, 0, 0), hips=(12, 0, 0), head=(-20, 0, 0), L=ARMS_BACK, R=ARMS_BACK,
                  lfoot=lb(0), rfoot=rb(0)),
            stand(0.72, root=[0, 0.99, 0.1], bend=(-4, 0, 0), L=ARMS_UP_FWD, R=ARMS_UP_FWD, lfoot=lb(35), rfoot=rb(35)),
            stand(0.85, root=[0, 1.26, 0.22], L=ARMS_UP_FWD, R=ARMS_UP_FWD, lleg=BENT_LEG, rleg=BENT_LEG),
            stand(0.99, root=[0, 1.37, 0.3], bend=(10, 0, 0), L=ARMS_FWD, R=ARMS_FWD, lleg=TUCK_LEG, rleg=TUCK_LEG),
            stand(1.14, root=[0, 1.2, 0.4], bend=(6, 0, 0), L=ARMS_FWD, R=ARMS_FWD, lleg=REACH_LEG, rleg=REACH_LEG),
            stand(1.27, root=[0, 0.88, d - 0.02], bend=(12, 0, 0), L=ARMS_FWD, R=ARMS_FWD, lfoot=lf, rfoot=rf),
            stand(1.45, root=[0, 0.72, d], bend=(28, 0, 0), hips=(10, 0, 0), head=(-15, 0, 0), L=ARMS_FWD, R=ARMS_FWD,
                  lfoot=lf, rfoot=rf),
            stand(1.9, root=[0, STAND_Y, d], lfoot=lf, rfoot=rf)]
    write_clip("jump.clip.json", "Jump", keys, [0.25, 0.55, 1.27, 1.45, 1.9], in_place=False, jumping=True,
               stride=d, travel=[0, 0, 1],
               notes="Preparation = arms forward, anticipation = crouch with the arms swung back, execution = "
                     "take-off, flight and touch-down 0.5 m ahead, follow-through = landing crouch, transition = "
                     "standing up.")

    def flip(filename, name, sign, d):
        """sign = +1: forward flip (rotation about +X, head over towards +Z); −1: back flip."""
        lb, rb = ball_of(L_FOOT), ball_of(R_FOOT)
        lf, rf = moved(L_FOOT, sign * d), moved(R_FOOT, sign * d)
        arms_wind = ARMS_BACK if sign > 0 else ARMS_FWD
        arms_throw = ARMS_UP_FWD if sign > 0 else ([0.3, 1, -0.1], [0.2, 1, -0.2])
        z = lambda u: sign * d * u
        rot = lambda a: (sign * a, 0, 0)
        keys = [stand(0.0, lfoot=lb(0), rfoot=rb(0)),
                stand(0.25, dy=-0.04, bend=(5, 0, 0), L=ARMS_FWD if sign > 0 else ([0.2, 0.3, 0.9], [0.1, 0.5, 0.8]),
                      R=ARMS_FWD if sign > 0 else ([0.2, 0.3, 0.9], [0.1, 0.5, 0.8]), lfoot=lb(0), rfoot=rb(0)),
                stand(0.55, dy=-0.26, bend=(28, 0, 0), hips=(12, 0, 0), head=(-20, 0, 0), L=arms_wind, R=arms_wind,
                      lfoot=lb(0), rfoot=rb(0)),
                stand(0.72, root=[0, 1.0, z(0.1)], hips=(sign * 8, 0, 0), bend=(-5 if sign > 0 else -15, 0, 0),
                      head=(0 if sign > 0 else -20, 0, 0), L=arms_throw, R=arms_throw, lfoot=lb(35), rfoot=rb(35)),
                stand(0.84, root=[0, 1.36, z(0.25)], hips=rot(75), bend=(35, 0, 0), head=(15, 0, 0), L=TUCK_ARMS,
                      R=TUCK_ARMS, lleg=TUCK_LEG, rleg=TUCK_LEG),
                stand(0.96, root=[0, 1.52, z(0.45)], hips=rot(170), bend=(45, 0, 0), head=(20, 0, 0), L=TUCK_ARMS,
                      R=TUCK_ARMS, lleg=TUCK_LEG, rleg=TUCK_LEG),
                stand(1.08, root=[0, 1.45, z(0.65)], hips=rot(265), bend=(40, 0, 0), head=(15, 0, 0), L=TUCK_ARMS,
                      R=TUCK_ARMS, lleg=TUCK_LEG, rleg=TUCK_LEG),
                stand(1.2, root=[0, 1.2, z(0.85)], hips=rot(335), bend=(15, 0, 0), L=ARMS_FWD, R=ARMS_FWD,
                      lleg=REACH_LEG, rleg=REACH_LEG),
                stand(1.27, root=[0, 0.95, z(0.94)], hips=rot(352), bend=(12, 0, 0), L=ARMS_FWD, R=ARMS_FWD,
                      lfoot=lf + (0.04,), rfoot=rf + (0.04,)),
                stand(1.32, root=[0, 0.86, z(0.97)], hips=rot(360), bend=(15, 0, 0), L=ARMS_FWD, R=ARMS_FWD, lfoot=lf + (0.0,),
                      rfoot=rf + (0.0,)),
                stand(1.5, root=[0, 0.72, z(1.0)], hips=rot(370), bend=(20, 0, 0), head=(-15, 0, 0), L=ARMS_FWD,
                      R=ARMS_FWD, lfoot=lf + (0.0,), rfoot=rf + (0.0,)),
                stand(2.0, root=[0, STAND_Y, z(1.0)], hips=rot(360), lfoot=lf + (0.0,), rfoot=rf + (0.0,))]
        write_clip(filename, name, keys, [0.25, 0.55, 1.32, 1.5, 2.0], in_place=False, jumping=True, stride=d,
                   travel=[0, 0, sign],
                   notes="Preparation, crouch (anticipation), take-off and a tucked full turn about the X axis "
                         "(execution, %s), landing %s m %s (follow-through), standing up (transition)." % (
                             "+360° about +X, head over towards +Z" if sign > 0 else "−360° about +X, head over backwards",
                             fmt_num(d), "ahead" if sign > 0 else "behind"))

    flip("flip.clip.json", "Flip", 1, 0.6)
    flip("back_flip.clip.json", "Back Flip", -1, 0.4)



def mirror_arm(spec):
    return spec  # arm directions are always given as for the left arm; the side mirrors them


UP = ([0.15, 1, 0.1], [0.1, 1, 0.15], [0.05, 1, 0.2])
V_UP = ([0.5, 1, 0.15], [0.45, 1, 0.2], [0.4, 1, 0.25])
FIST_LOW = ([0.25, -1, 0.05], [0.12, -1, 0.3])
JAB = ([-0.12, 0.0, 1], [-0.12, 0.05, 1])
WIDE = (0.14, 0.0, 8)
WIDE_R = (-0.14, 0.0, -8)


def gestures():
    g = dict(L=GUARD, R=GUARD)

    # Kick: right front kick from a guard.
    chamber = ([0, -0.05, 1], [0, -1, -0.1], (10, 0, 0))
    keys = [stand(0.0),
            stand(0.3, dx=0.05, dy=-0.02, **g),
            stand(0.38, dx=0.06, dy=-0.01, rfoot=(-0.10, 0.0, -6, 0.05), **g),
            stand(0.55, dx=0.06, dy=-0.01, bend=(-8, 0, 0), rleg=chamber, **g),
            stand(0.75, dx=0.06, dz=-0.03, bend=(-14, 0, 0), hips=(-6, 0, 0), rleg=([0, -0.1, 1], [0, 0.1, 1], (35, 0, 0)),
                  L=GUARD, R=([0.5, -0.9, -0.2], [0.3, -0.6, 0.4])),
            stand(0.95, dx=0.06, dy=-0.01, bend=(-8, 0, 0), rleg=chamber, **g),
            stand(1.15, dx=0.05, dy=-0.02, rfoot=(-0.10, 0.0, -6, 0.05), **g),
            stand(1.25, dx=0.03, dy=-0.03, **g),
            stand(1.7)]
    write_clip("kick.clip.json", "Kick", keys, [0.3, 0.55, 0.75, 1.25, 1.7],
               notes="Guard with the weight on the left foot (preparation), right knee chambered (anticipation), "
                     "snap kick to the front (execution), re-chamber and put the foot down (follow-through), rest.")

    # Crescent Kick: the straight right leg sweeps an arc from outside to inside.
    keys = [stand(0.0),
            stand(0.3, dx=0.06, dy=-0.02, **g),
            stand(0.37, dx=0.07, dy=-0.01, rfoot=(-0.10, 0.0, -6, 0.05), **g),
            stand(0.5, dx=0.07, dy=-0.01, bend=(-6, 0, 4), rleg=([-0.7, -0.2, 0.7], [-0.7, -0.15, 0.7], (30, 0, 0)), **g),
            stand(0.7, dx=0.07, bend=(-14, 0, 6), hips=(-6, 0, 0), rleg=([-0.15, 0.45, 0.85], [-0.1, 0.5, 0.85], (30, 0, 0)),
                  **g),
            stand(0.88, dx=0.07, bend=(-8, 8, 0), rleg=([0.55, 0.05, 0.8], [0.55, 0.0, 0.8], (30, 0, 0)),
                  L=([0.45, -0.8, -0.2], [0.3, -0.6, 0.3]), R=GUARD),
            stand(1.1, dx=0.06, dy=-0.02, rleg=([0.15, -0.6, 0.8], [0.1, -1, -0.05], (10, 0, 0)), **g),
            stand(1.3, dx=0.05, dy=-0.02, rfoot=(-0.10, 0.0, -6, 0.05), **g),
            stand(1.4, dx=0.03, dy=-0.03, **g),
            stand(1.8)]
    write_clip("crescent_kick.clip.json", "Crescent Kick", keys, [0.3, 0.5, 0.88, 1.4, 1.8],
               notes="Guard (preparation), the straight right leg swings out to the right (anticipation), "
                     "sweeps up and across to the left (execution), drops and lands (follow-through), rest.")

    # Uppercut Jab: left jab, then a rising right uppercut.
    keys = [stand(0.0),
            stand(0.25, dy=-0.03, bend=(5, 0, 0), **g),
            stand(0.4, dy=-0.04, bend=(6, -18, 0), hips=(0, -6, 0), L=JAB, R=GUARD, head=(0, 10, 0)),
            stand(0.6, dy=-0.1, dx=-0.03, bend=(12, -14, 8), hips=(0, -10, 0), L=GUARD,
                  R=([0.3, -0.9, 0.15], [0.05, -0.25, 1]), head=(0, 8, 0)),
            stand(0.78, dy=-0.01, dx=0.02, bend=(-2, 22, -4), hips=(0, 12, 0), L=GUARD,
                  R=([-0.05, -0.35, 1], [-0.25, 1, 0.25]), head=(-8, -10, 0)),
            stand(1.0, dy=-0.03, bend=(5, 5, 0), **g),
            stand(1.5)]
    write_clip("uppercut_jab.clip.json", "Uppercut Jab", keys, [0.25, 0.6, 0.78, 1.0, 1.5],
               notes="Guard (preparation), quick left jab then a dip to the right (anticipation), rising right "
                     "uppercut (execution), back to the guard (follow-through), rest.")

    # Block: forearms up in front of the face.
    shield = ([0.3, -0.35, 0.9], [-0.3, 0.9, 0.3])
    keys = [stand(0.0),
            stand(0.2, head=(-4, 0, 0), L=([0.2, -1, 0.15], [0.1, -0.8, 0.5]), R=([0.2, -1, 0.15], [0.1, -0.8, 0.5])),
            stand(0.35, dy=-0.04, bend=(4, 0, 0), L=([0.25, -1, 0.1], [0.15, -0.9, 0.4]), R=([0.25, -1, 0.1], [0.15, -0.9, 0.4])),
            stand(0.5, dy=-0.08, dz=-0.02, bend=(10, 0, 0), head=(10, 0, 0), L=shield, R=shield),
            stand(0.9, dy=-0.07, dz=-0.02, bend=(8, 0, 0), head=(8, 0, 0), L=shield, R=shield),
            stand(1.15, dy=-0.03, L=([0.25, -1, 0.2], [0.1, -0.6, 0.7]), R=([0.25, -1, 0.2], [0.1, -0.6, 0.7])),
            stand(1.6)]
    write_clip("block.clip.json", "Block", keys, [0.2, 0.35, 0.9, 1.15, 1.6],
               notes="Notice (preparation), gather (anticipation), forearms snap up in front of the face and hold "
                     "(execution), lower (follow-through), rest.")

    # Dodge: a quick lean out of the way to the left, back to centre.
    wide = dict(lfoot=WIDE, rfoot=WIDE_R)
    keys = [stand(0.0, **wide),
            stand(0.2, head=(-3, 8, 0), bend=(0, 3, 0), **wide),
            stand(0.35, dx=-0.03, dy=-0.03, bend=(3, 0, 5), **wide, **g),
            stand(0.55, dx=0.12, dy=-0.12, bend=(18, 0, -24), head=(0, 0, -10), **wide, **g),
            stand(0.85, dx=0.1, dy=-0.1, bend=(14, 0, -18), head=(0, 0, -8), **wide, **g),
            stand(1.1, dx=0.02, dy=-0.03, bend=(4, 0, -2), **wide),
            stand(1.4, **wide)]
    write_clip("dodge.clip.json", "Dodge", keys, [0.2, 0.35, 0.55, 1.1, 1.4],
               notes="Spot the threat (preparation), small counter-move to the right (anticipation), duck and lean "
                     "to the left (execution), hold and come back (follow-through), rest.")

    # Duck: drop into a crouch with the arms over the head.
    cover = ([0.4, 0.85, 0.4], [-0.55, 0.55, 0.35])
    keys = [stand(0.0),
            stand(0.2, head=(-10, 0, 0)),
            stand(0.35, dy=0.005, bend=(-3, 0, 0), head=(-12, 0, 0), L=([0.3, -0.9, 0.3], [0.2, -0.3, 0.9]),
                  R=([0.3, -0.9, 0.3], [0.2, -0.3, 0.9])),
            stand(0.6, dy=-0.33, dz=-0.06, bend=(38, 0, 0), hips=(15, 0, 0), head=(12, 0, 0), L=cover, R=cover),
            stand(1.0, dy=-0.32, dz=-0.06, bend=(36, 0, 0), hips=(15, 0, 0), head=(10, 0, 0), L=cover, R=cover),
            stand(1.3, dy=-0.15, dz=-0.03, bend=(15, 0, 0), hips=(5, 0, 0), L=([0.3, -0.8, 0.3], [0.2, -0.5, 0.8]),
                  R=([0.3, -0.8, 0.3], [0.2, -0.5, 0.8])),
            stand(1.7)]
    write_clip("duck.clip.json", "Duck", keys, [0.2, 0.35, 1.0, 1.3, 1.7],
               notes="Look up (preparation), brace (anticipation), drop into a crouch covering the head and hold "
                     "(execution), rise (follow-through), rest.")

    # Stomp: right knee up high, then the foot slams down.
    keys = [stand(0.0),
            stand(0.3, dx=0.07, dy=-0.02, L=([0.3, -1, 0.1], [0.2, -1, 0.2]), R=([0.3, -1, 0.1], [0.2, -1, 0.2])),
            stand(0.38, dx=0.08, dy=-0.02, rfoot=(-0.10, 0.0, -6, 0.06), L=([0.4, -1, 0.1], [0.2, -0.8, 0.2]),
                  R=([0.4, -1, 0.1], [0.2, -0.8, 0.2])),
            stand(0.6, dx=0.08, bend=(-6, 0, 0), head=(-5, 0, 0), rleg=([0, 0.05, 1], [0, -1, 0.05], (-5, 0, 0)),
                  L=([0.6, -0.4, 0.2], [0.3, 0.6, 0.3]), R=([0.6, -0.4, 0.2], [0.3, 0.6, 0.3])),
            stand(0.75, dx=0.02, dy=-0.08, bend=(16, 0, 0), head=(10, 0, 0), rfoot=(-0.12, 0.06, -8),
                  L=([0.25, -1, 0.1], [0.15, -1, 0.3]), R=([0.25, -1, 0.1], [0.15, -1, 0.3])),
            stand(1.0, dx=0.0, dy=-0.07, bend=(14, 0, 0), head=(8, 0, 0), rfoot=(-0.12, 0.06, -8),
                  L=([0.25, -1, 0.1], [0.15, -1, 0.3]), R=([0.25, -1, 0.1], [0.15, -1, 0.3])),
            stand(1.5, rfoot=(-0.12, 0.06, -8))]
    write_clip("stomp.clip.json", "Stomp", keys, [0.3, 0.6, 0.75, 1.0, 1.5],
               notes="Weight onto the left foot (preparation), right knee raised high (anticipation), stomp "
                     "(execution), absorb the impact (follow-through), stand up (transition).")

    # Raise One Arm: the right arm goes straight up and stays.
    keys = [stand(0.0),
            stand(0.3, head=(-5, 0, 0)),
            stand(0.5, dy=-0.01, R=([0.25, -1, -0.15], [0.2, -1, -0.05])),
            stand(1.0, bend=(-4, 0, 3), head=(-8, 0, 0), R=UP),
            stand(1.6, bend=(-3, 0, 2), head=(-6, 0, 0), R=([0.2, 1, 0.12], [0.15, 1, 0.2], [0.1, 1, 0.3])),
            stand(2.1)]
    write_clip("raise_one_arm.clip.json", "Raise One Arm", keys, [0.3, 0.5, 1.0, 1.6, 2.1],
               notes="Look up (preparation), small dip of the right arm (anticipation), raise it straight up "
                     "(execution), hold (follow-through), lower (transition).")

    # Raise Arms: both arms up in a V, chest open.
    keys = [stand(0.0),
            stand(0.3, head=(-5, 0, 0)),
            stand(0.5, dy=-0.03, bend=(4, 0, 0), L=([0.25, -1, -0.15], [0.2, -1, -0.05]), R=([0.25, -1, -0.15], [0.2, -1, -0.05])),
            stand(1.0, dy=0.01, bend=(-9, 0, 0), head=(-12, 0, 0), L=V_UP, R=V_UP),
            stand(1.6, bend=(-7, 0, 0), head=(-10, 0, 0), L=([0.55, 1, 0.2], [0.5, 1, 0.25]), R=([0.55, 1, 0.2], [0.5, 1, 0.25])),
            stand(2.1)]
    write_clip("raise_arms.clip.json", "Raise Arms", keys, [0.3, 0.5, 1.0, 1.6, 2.1],
               notes="Look up (preparation), dip (anticipation), both arms up in a V with the chest open "
                     "(execution), hold (follow-through), lower (transition).")

    # Greet: raise the right hand and wave.
    wave = lambda x: ([0.8, 0.45, 0.3], [x, 1, 0.12], [x + 0.05, 1, 0.1])
    keys = [stand(0.0),
            stand(0.3, head=(-2, -8, 2), bend=(0, -3, 0)),
            stand(0.5, head=(0, -10, 4), R=([0.5, -0.8, 0.3], [0.4, -0.2, 0.8])),
            stand(0.7, head=(0, -10, 6), bend=(0, 0, 3), R=wave(0.05)),
            stand(0.9, head=(0, -10, 6), bend=(0, 0, 3), R=wave(0.5)),
            stand(1.1, head=(0, -10, 6), bend=(0, 0, 3), R=wave(-0.15)),
            stand(1.3, head=(0, -10, 6), bend=(0, 0, 3), R=wave(0.5)),
            stand(1.5, head=(0, -10, 6), bend=(0, 0, 3), R=wave(0.05)),
            stand(1.8, head=(0, -6, 2), R=([0.4, -0.9, 0.2], [0.3, -0.4, 0.7])),
            stand(2.2)]
    write_clip("greet.clip.json", "Greet", keys, [0.3, 0.5, 1.5, 1.8, 2.2],
               notes="Notice (preparation), lift the right arm (anticipation), wave the raised hand twice "
                     "(execution), lower it (follow-through), rest.")

    # Dismiss: a backhand flick away while turning the head away.
    keys = [stand(0.0),
            stand(0.3, head=(-2, 12, 0), bend=(0, 3, 0)),
            stand(0.5, head=(-4, 18, 0), bend=(0, 5, 0), R=([0.3, -0.7, 0.6], [-0.45, 0.5, 0.75])),
            stand(0.75, head=(-6, 25, 0), bend=(-3, 12, 0), R=([0.65, -0.65, 0.4], [0.95, -0.15, 0.3], [1, -0.35, 0.1])),
            stand(1.1, head=(-3, 15, 0), bend=(0, 6, 0), R=([0.35, -1, 0.05], [0.3, -1, 0.1])),
            stand(1.6)]
    write_clip("dismiss.clip.json", "Dismiss", keys, [0.3, 0.5, 0.75, 1.1, 1.6],
               notes="Turn the head away (preparation), right hand up in front of the chest (anticipation), "
                     "backhand flick out to the side (execution), the arm drops (follow-through), rest.")

    # Despair: slump, hands up in front of the face.
    face = ([0.1, -0.45, 0.9], [-0.35, 0.85, 0.35], [-0.2, 0.9, 0.2])
    keys = [stand(0.0),
            stand(0.4, dy=-0.01, bend=(6, 0, 0), head=(12, 0, 0)),
            stand(0.8, dy=-0.01, bend=(-4, 0, 0), head=(-8, 0, 0), L=([0.4, -0.9, 0.1], [0.3, -0.6, 0.5]),
                  R=([0.4, -0.9, 0.1], [0.3, -0.6, 0.5])),
            stand(1.3, dy=-0.07, bend=(30, 0, 0), head=(22, 0, 0), L=face, R=face),
            stand(2.0, dy=-0.08, bend=(34, 0, 4), head=(24, 0, 4), L=face, R=face),
            stand(2.6)]
    write_clip("despair.clip.json", "Despair", keys, [0.4, 0.8, 1.3, 2.0, 2.6],
               notes="Head drops (preparation), arms lift with a sigh (anticipation), slump forward with the "
                     "hands in front of the face (execution), hold (follow-through), straighten up (transition).")

    # Get Angry: tense fists, then shaking them up and down.
    fists_up = ([0.55, -0.5, 0.45], [0.15, 0.75, 0.55])
    fists_down = ([0.35, -0.9, 0.2], [0.15, -0.7, 0.6])
    keys = [stand(0.0),
            stand(0.3, head=(-4, 0, 0), L=FIST_LOW, R=FIST_LOW),
            stand(0.5, dy=-0.05, bend=(8, 0, 0), L=([0.3, -1, -0.15], [0.2, -1, 0.1]), R=([0.3, -1, -0.15], [0.2, -1, 0.1])),
            stand(0.75, dy=-0.03, bend=(16, 0, 0), head=(-12, 0, 0), L=fists_up, R=fists_up),
            stand(0.95, dy=-0.07, bend=(20, 0, 0), head=(-10, 0, 0), L=fists_down, R=fists_down),
            stand(1.15, dy=-0.04, bend=(16, 0, 0), head=(-12, 0, 0), L=fists_up, R=fists_up),
            stand(1.3, dy=-0.06, bend=(14, 0, 0), head=(-6, 0, 0), L=fists_down, R=fists_down),
            stand(1.8)]
    write_clip("get_angry.clip.json", "Get Angry", keys, [0.3, 0.5, 1.15, 1.3, 1.8],
               notes="Fists clench (preparation), crouch and pull back (anticipation), shake both fists up and "
                     "down leaning forward (execution), last shake (follow-through), relax (transition).")

    # Yell: inhale back, then shout leaning forward with the arms pulled back.
    keys = [stand(0.0),
            stand(0.3, bend=(-6, 0, 0), head=(-8, 0, 0)),
            stand(0.55, bend=(-12, 0, 0), head=(-15, 0, 0), L=([0.45, -0.8, -0.35], [0.4, -0.8, -0.2]),
                  R=([0.45, -0.8, -0.35], [0.4, -0.8, -0.2])),
            stand(0.8, dy=-0.05, bend=(22, 0, 0), head=(-22, 0, 0), L=([0.35, -0.85, -0.4], [0.25, -0.9, -0.1]),
                  R=([0.35, -0.85, -0.4], [0.25, -0.9, -0.1])),
            stand(1.4, dy=-0.05, bend=(24, 0, 0), head=(-24, 0, 0), L=([0.35, -0.85, -0.4], [0.25, -0.9, -0.1]),
                  R=([0.35, -0.85, -0.4], [0.25, -0.9, -0.1])),
            stand(1.7, dy=-0.02, bend=(6, 0, 0)),
            stand(2.1)]
    write_clip("yell.clip.json", "Yell", keys, [0.3, 0.55, 1.4, 1.7, 2.1],
               notes="Breath in (preparation), lean back, chest open (anticipation), shout leaning forward with "
                     "the chin out (execution), let go (follow-through), rest.")

    # Stop: the right arm thrusts forward, palm out.
    keys = [stand(0.0),
            stand(0.25, head=(-2, -5, 0), bend=(0, -3, 0)),
            stand(0.45, dy=-0.02, bend=(2, -6, 0), R=([0.3, -0.85, 0.25], [0.0, 0.35, 1])),
            stand(0.7, bend=(-5, 8, 0), head=(-5, 0, 0), R=([-0.05, 0.05, 1], [-0.05, 0.1, 1], [0, 1, -0.15])),
            stand(1.3, bend=(-4, 6, 0), head=(-4, 0, 0), R=([-0.05, 0.05, 1], [-0.05, 0.1, 1], [0, 1, -0.15])),
            stand(1.6, R=([0.25, -0.9, 0.25], [0.15, -0.5, 0.8])),
            stand(2.0)]
    write_clip("stop.clip.json", "Stop", keys, [0.25, 0.45, 1.3, 1.6, 2.0],
               notes="Face the other (preparation), pull the right hand in (anticipation), thrust it out palm "
                     "first and hold (execution), lower (follow-through), rest.")

    # Pick up: squat and bend, right hand to the floor, stand up holding the object.
    reach = ([0.3, -0.3, 1], [0.15, -0.3, 1])
    hold = ([0.2, -0.9, 0.25], [-0.25, 0.35, 0.9])
    keys = [stand(0.0, lfoot=WIDE, rfoot=WIDE_R),
            stand(0.3, head=(22, 0, 0), bend=(6, 0, 0), lfoot=WIDE, rfoot=WIDE_R),
            stand(0.7, dy=-0.43, dz=-0.12, hips=(30, 0, 0), bend=(50, 0, 0), head=(-10, 0, 0), R=reach,
                  L=([0.5, -0.25, 1], [0.3, -0.15, 1]), lfoot=WIDE, rfoot=WIDE_R),
            stand(1.1, dy=-0.44, dz=-0.12, hips=(31, 0, 0), bend=(52, 0, 0), head=(-10, 0, 0), R=reach,
                  L=([0.5, -0.25, 1], [0.3, -0.15, 1]), lfoot=WIDE, rfoot=WIDE_R),
            stand(1.35, dy=-0.16, dz=-0.04, hips=(10, 0, 0), bend=(25, 0, 0), head=(10, 0, 0),
                  R=([0.3, -0.6, 0.8], [0.0, 0.1, 1]), L=([0.4, -0.6, 0.8], [0.25, -0.6, 0.7]), lfoot=WIDE, rfoot=WIDE_R),
            stand(1.6, dy=-0.02, bend=(6, 0, 0), head=(8, 0, 0), R=hold, lfoot=WIDE, rfoot=WIDE_R),
            stand(2.0, R=hold, lfoot=WIDE, rfoot=WIDE_R)]
    write_clip("pick_up.clip.json", "Pick up", keys, [0.3, 0.7, 1.1, 1.6, 2.0],
               notes="Look down (preparation), squat and reach for the floor (anticipation), grab (execution), "
                     "stand up (follow-through), hold the object at the chest (transition).")

    # Throw: overhand right throw.
    keys = [stand(0.0),
            stand(0.3, dx=-0.02, head=(0, 6, 0), R=([0.3, -0.8, 0.4], [0.1, -0.2, 1])),
            stand(0.65, dx=-0.05, dz=-0.03, dy=-0.04, hips=(0, -18, 0), bend=(-10, -30, 0), head=(0, 40, 0),
                  L=([0.05, 0.1, 1], [0, 0.15, 1]), R=([0.9, 0.3, -0.45], [0.15, 1, -0.45])),
            stand(0.82, dx=0.03, dz=0.04, dy=-0.05, hips=(0, 14, 0), bend=(14, 28, 0), head=(-6, -36, 0),
                  L=([0.5, -0.8, -0.2], [0.3, -0.5, 0.4]), R=([0.2, 0.45, 1], [0.1, 0.3, 1])),
            stand(1.05, dx=0.03, dz=0.03, dy=-0.07, hips=(0, 16, 0), bend=(26, 34, 0), head=(-10, -34, 0),
                  L=([0.45, -0.9, -0.25], [0.3, -0.6, 0.3]), R=([-0.2, -0.7, 0.7], [-0.55, -0.75, 0.35])),
            stand(1.3, dy=-0.04, hips=(0, 8, 0), bend=(12, 16, 0), head=(-4, -16, 0),
                  R=([0.35, -0.75, 0.55], [0.3, -0.6, 0.75])),
            stand(1.6)]
    write_clip("throw.clip.json", "Throw", keys, [0.3, 0.65, 0.82, 1.05, 1.6],
               notes="Aim (preparation), wind up with the arm back over the shoulder and the torso turned "
                     "(anticipation), whip the arm forward and release (execution), the arm follows through "
                     "across the body (follow-through), rest.")

    # Cast Fireball: gather energy at the right hip, push it out with both palms.
    keys = [stand(0.0),
            stand(0.3, dy=-0.02, L=([0.25, -0.9, 0.3], [0.1, -0.4, 0.9]), R=([0.25, -0.9, 0.3], [0.1, -0.4, 0.9])),
            stand(0.75, dy=-0.07, hips=(0, -12, 0), bend=(6, -30, 0), head=(0, 25, 0),
                  L=([-0.15, -0.75, 0.65], [-0.85, -0.1, 0.55]), R=([0.45, -0.85, -0.3], [0.0, -0.1, 1])),
            stand(1.0, dy=-0.04, dz=0.04, hips=(0, 4, 0), bend=(10, 4, 0), head=(-4, -4, 0),
                  L=([-0.15, -0.05, 1], [-0.12, 0.0, 1], [0, 0.85, 0.5]), R=([-0.15, -0.05, 1], [-0.12, 0.0, 1], [0, 0.85, 0.5])),
            stand(1.3, dy=-0.05, dz=0.05, hips=(0, 4, 0), bend=(12, 4, 0), head=(-5, -4, 0),
                  L=([-0.15, -0.05, 1], [-0.12, 0.0, 1], [0, 0.85, 0.5]), R=([-0.15, -0.05, 1], [-0.12, 0.0, 1], [0, 0.85, 0.5])),
            stand(1.8)]
    write_clip("cast_fireball.clip.json", "Cast Fireball", keys, [0.3, 0.75, 1.0, 1.3, 1.8],
               notes="Ready (preparation), both hands gather at the right hip with the torso turned "
                     "(anticipation), push both palms forward (execution), hold the cast (follow-through), rest.")

    # Dance: hip sway with alternating arms; its last pose is its first, so it can be repeated.
    up_l = ([0.45, 1, 0.2], [0.2, 1, 0.2])
    waist = ([0.35, -0.85, 0.3], [-0.45, 0.1, 0.9])
    keys = [stand(0.0),
            stand(0.3, dx=0.06, dy=-0.05, hips=(0, 10, -6), bend=(0, -6, 8), head=(0, 0, -6), L=up_l, R=waist),
            stand(0.6, dy=-0.01, hips=(0, 0, 0), bend=(-4, 0, 0), L=([0.6, 0.3, 0.3], [0.5, 0.7, 0.3]),
                  R=([0.6, 0.3, 0.3], [0.5, 0.7, 0.3])),
            stand(0.9, dx=-0.06, dy=-0.05, hips=(0, -10, 6), bend=(0, 6, -8), head=(0, 0, 6), L=waist, R=up_l),
            stand(1.2, dy=-0.01, bend=(-6, 0, 0), head=(-8, 0, 0), L=V_UP, R=V_UP),
            stand(1.5, dx=0.06, dy=-0.06, hips=(0, 10, -6), bend=(4, -6, 8), head=(0, 0, -6), L=up_l, R=waist),
            stand(1.8, dx=-0.06, dy=-0.06, hips=(0, -10, 6), bend=(4, 6, -8), head=(0, 0, 6), L=waist, R=up_l),
            stand(2.1, dy=-0.04, bend=(8, 0, 0), L=([0.3, -0.8, 0.4], [0.1, -0.3, 0.9]), R=([0.3, -0.8, 0.4], [0.1, -0.3, 0.9])),
            stand(2.4)]
    write_clip("dance.clip.json", "Dance", keys, [0.3, 0.6, 1.8, 2.1, 2.4],
               notes="Sway into the groove (preparation), arms open (anticipation), alternating arm raises with "
                     "hip sways (execution), gather (follow-through), back to the first pose (transition). Not "
                     "cyclic in the library, but it ends in its first pose and repeats seamlessly.")


def interaction_clips():
    """The thesis's interactions (§6.5): each character's own part, played in place where the
    characters stand (Kiss by both; Slap by one, Slapped by the other)."""
    # Kiss: lean in with the hands towards the partner's shoulders, hold, lean back.
    reach = ([0.22, -0.75, 0.55], [0.05, -0.3, 1])
    keys = [stand(0.0),
            stand(0.3, bend=(3, 0, 0), L=reach, R=reach),
            stand(0.6, dz=0.02, bend=(9, 0, 0), head=(4, 0, 0), L=reach, R=reach),
            stand(0.95, dz=0.04, dy=-0.01, bend=(15, 0, 0), head=(8, 0, 0), L=reach, R=reach),
            stand(1.25, dz=0.01, bend=(5, 0, 0), head=(2, 0, 0)),
            stand(1.7)]
    write_clip("kiss.clip.json", "Kiss", keys, [0.3, 0.6, 0.95, 1.25, 1.7],
               notes="Interaction Kiss (both roles): hands raised towards the partner (preparation), leaning in "
                     "(anticipation), the kiss, leaning forward with the head tilted (execution), leaning back "
                     "(follow-through), rest.")

    # Slap: the right hand swings from out and up across the partner's cheek at face height.
    keys = [stand(0.0),
            stand(0.25, dy=-0.01, bend=(3, -6, 0), R=([0.55, 0.05, 0.25], [0.35, 0.6, 0.5])),
            stand(0.45, dy=-0.02, hips=(0, -8, 0), bend=(4, -16, 0), R=([0.7, 0.3, -0.1], [0.25, 0.7, 0.6]),
                  head=(0, 8, 0)),
            stand(0.62, dy=-0.02, dz=0.02, hips=(0, 8, 0), bend=(6, 16, 0), R=([0.1, 0.2, 1], [-0.5, 0.2, 0.85]),
                  head=(0, -6, 0)),
            stand(0.9, dy=-0.01, hips=(0, 4, 0), bend=(4, 8, 0), R=([0.1, -0.5, 0.8], [-0.3, -0.4, 0.8])),
            stand(1.4)]
    write_clip("slap.clip.json", "Slap", keys, [0.25, 0.45, 0.62, 0.9, 1.4],
               notes="Interaction Slap, the slapping role: the right hand raised (preparation), drawn back and out "
                     "with the torso turning away (anticipation), swung across at face height (execution), "
                     "carried through and lowered (follow-through), rest.")

    # Slapped: the head snaps to the side, the torso recoils, the hand comes up towards the cheek.
    cheek = ([0.35, -0.45, 0.35], [-0.2, 0.8, 0.45])
    keys = [stand(0.0),
            stand(0.15, bend=(1, 0, 0)),
            stand(0.3, dy=-0.01, bend=(-2, -6, 0), head=(0, -12, -4)),
            stand(0.45, dy=-0.02, dz=-0.02, bend=(-6, -14, -4), head=(-4, -32, -10), L=cheek),
            stand(0.85, dy=-0.01, dz=-0.01, bend=(-3, -6, -2), head=(-2, -14, -4), L=cheek),
            stand(1.4)]
    write_clip("slapped.clip.json", "Slapped", keys, [0.15, 0.3, 0.45, 0.85, 1.4],
               notes="Interaction Slap, the slapped role: standing (preparation), the blow lands (anticipation), "
                     "head snapped to its right and torso recoiling, the left hand up to the cheek (execution), "
                     "recovering (follow-through), rest.")


if __name__ == "__main__":
    main_locomotion()
    keys, stride = side_step_clip(1)
    # Support changes (side_step_clip): the leading foot lands at 0.4, the trailing foot lifts at 0.5
    # and lands at 0.9; the leading foot lifting at the start is the contact the loop shares.
    write_clip("side_walk_left.clip.json", "Side Walk Left", keys, [0.4, 0.5, 0.9, 1.0, 1.0], cyclic=True,
               in_place=False, hold=False, stride=stride, travel=[1, 0, 0],
               notes="Side steps to the character's left (+X); the stages are its support phases: preparation = "
                     "the left foot steps out, anticipation = double support as the weight moves onto it, "
                     "execution = the right foot closes in, follow-through = double support to the end; "
                     "transition is empty.")
    keys, stride = side_step_clip(-1)
    write_clip("side_walk_right.clip.json", "Side Walk Right", keys, [0.4, 0.5, 0.9, 1.0, 1.0], cyclic=True,
               in_place=False, hold=False, stride=stride, travel=[-1, 0, 0],
               notes="Mirror of Side Walk Left: the right foot leads towards −X.")
    main_actions()
    jump_family()
    gestures()
    interaction_clips()
