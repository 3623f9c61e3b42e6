# Blender imports a scene written by smd-transfer: run as
#   blender -b --factory-startup --python blender_check.py -- SCENE.glb ARMATURES [MAX_CONTACT_M]
# Prints one JSON line (armatures, skinned meshes, actions, and every contact of the scene's extras
# measured in Blender's own evaluation of the imported armatures) and exits 1 when the file does not
# import, the armature count differs, or a contact is further apart than MAX_CONTACT_M.
import json
import struct
import sys

import numpy

# Debian's Blender 3.4 importer still uses numpy.bool, which numpy 1.24 removed (an AttributeError on
# every mesh): give it back the builtin it aliased.
if not hasattr(numpy, "bool"):
    numpy.bool = bool

import bpy  # noqa: E402  (after the numpy alias)


def fail(message):
    print(json.dumps({"error": message}))
    sys.stdout.flush()
    sys.exit(1)


def gltf_json(path):
    with open(path, "rb") as f:
        data = f.read()
    if data[:4] != b"glTF":
        fail(f"{path}: not a .glb")
    length, kind = struct.unpack_from("<I4s", data, 12)
    if kind != b"JSON":
        fail(f"{path}: first chunk is not JSON")
    return json.loads(data[20:20 + length])


argv = sys.argv[sys.argv.index("--") + 1:]
if len(argv) < 2:
    fail("usage: blender -b --python blender_check.py -- SCENE.glb ARMATURES [MAX_CONTACT_M]")
path, want = argv[0], int(argv[1])
max_contact = float(argv[2]) if len(argv) > 2 else 0.03

bpy.ops.wm.read_factory_settings(use_empty=True)
try:
    result = bpy.ops.import_scene.gltf(filepath=path)
except Exception as e:  # the importer raises on files it cannot read
    fail(f"{path}: Blender's glTF importer failed: {e}")
if "FINISHED" not in result:
    fail(f"{path}: Blender's glTF importer returned {result}")

armatures = [o for o in bpy.data.objects if o.type == "ARMATURE"]
skinned = [o for o in bpy.data.objects
           if o.type == "MESH" and any(m.type == "ARMATURE" and m.object is not None for m in o.modifiers)]
report = {
    "armatures": sorted(a.name for a in armatures),
    "skinned_meshes": len(skinned),
    "actions": sorted(a.name for a in bpy.data.actions),
    "fps": bpy.context.scene.render.fps / bpy.context.scene.render.fps_base,
    "contacts": [],
}
if len(armatures) != want:
    print(json.dumps(report))
    fail(f"{path}: Blender finds {len(armatures)} armatures, expected {want}")


def find_bone(name):
    """The armature and pose bone the importer made of the glTF node `name`."""
    for arm in armatures:
        bone = arm.pose.bones.get(name)
        if bone is not None:
            return arm, bone
    return None, None


# Play the scene's own actions: the importer assigns each armature the first action it made for it;
# smd-transfer's `scene` animation is the one every character plays together.
for arm in armatures:
    scene_action = bpy.data.actions.get("scene_" + arm.name)
    if scene_action is not None:
        arm.animation_data.action = scene_action

doc = gltf_json(path)
scene_animations = [a for a in doc.get("animations", []) if a.get("name") == "scene"]
interactions = scene_animations[0].get("extras", {}).get("interactions", []) if scene_animations else []
fps = report["fps"]
for interaction in interactions:
    for contact in interaction.get("contacts", []):
        a_arm, a_bone = find_bone(contact["a"]["node"])
        b_arm, b_bone = find_bone(contact["b"]["node"])
        if a_bone is None or b_bone is None:
            fail(f"{path}: contact nodes {contact['a']['node']} / {contact['b']['node']} are not bones in Blender")
        frame = contact["t"] * fps
        bpy.context.scene.frame_set(int(frame), subframe=frame - int(frame))
        pa = a_arm.matrix_world @ a_bone.head
        pb = b_arm.matrix_world @ b_bone.head
        report["contacts"].append({"interaction": interaction.get("interaction"), "t": contact["t"],
                                   "a": contact["a"]["node"], "b": contact["b"]["node"],
                                   "distance": (pa - pb).length})

print(json.dumps(report))
far = [c for c in report["contacts"] if c["distance"] > max_contact]
if far:
    fail(f"{path}: in Blender, contacts further apart than {max_contact} m: {far}")
