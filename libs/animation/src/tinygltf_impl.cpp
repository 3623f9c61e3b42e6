// The one translation unit that compiles tinygltf's implementation (Debian's libtinygltf-dev ships
// the header; its JSON is the system nlohmann-json). Built here rather than linking Debian's
// libtinygltf.so so that the configuration macros in gltf_internal.hpp (no stb_image decoding or
// encoding: images are carried encoded) are the ones the implementation was compiled with.
#define TINYGLTF_IMPLEMENTATION
#include "gltf_internal.hpp"
