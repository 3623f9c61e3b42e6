// Capsule meshes and capsule distances (placeholder until implemented).

#include <smd/animation/capsule_mesh.hpp>
