# Every third-party dependency is looked up here, from the system (Debian packages; scripts/deps
# installs them). Nothing is vendored or downloaded.
find_package(glm REQUIRED CONFIG)
find_package(nlohmann_json 3.10 REQUIRED CONFIG)
if(SMD_BUILD_TOOLS)
  find_package(CLI11 REQUIRED CONFIG)
endif()
if(SMD_BUILD_TESTS)
  find_package(Catch2 2 REQUIRED CONFIG)
  include(Catch)
endif()
if(SMD_BUILD_BENCH)
  find_package(benchmark REQUIRED CONFIG)
endif()
# tinygltf (Debian libtinygltf-dev): header only for us, compiled once in libs/animation's
# tinygltf_impl.cpp; its JSON parser is nlohmann-json's (found above).
find_path(SMD_TINYGLTF_INCLUDE_DIR tiny_gltf.h REQUIRED)
