# smd-view's assets, embedded at build time (included from tools/CMakeLists.txt). three.js comes from
# npm: tools/smd-view/js/package-lock.json pins it, scripts/js-deps installs it into js/node_modules
# (scripts/demo and scripts/test run it before configuring). Without it smd-view is not built — a
# warning, not an error, so that builds which do not need the viewer (benchmarks, fuzzing) still
# work — and its test skips. The glob re-runs CMake once the files appear.
# Sets SMD_VIEW_ASSETS to the generated source, or leaves it empty.
set(SMD_VIEW_ASSETS "")
set(smd_view_dir ${CMAKE_CURRENT_LIST_DIR})
set(smd_view_three ${smd_view_dir}/js/node_modules/three)
file(GLOB smd_view_three_package CONFIGURE_DEPENDS ${smd_view_three}/package.json)
if(NOT smd_view_three_package)
  message(WARNING "smd-view is not built: three.js is missing from ${smd_view_three}; run scripts/js-deps, "
                  "then build again")
  return()
endif()
file(READ ${smd_view_three}/package.json smd_view_three_json)
string(JSON smd_view_three_version GET "${smd_view_three_json}" version)
set(smd_view_inputs
    three_js=${smd_view_three}/build/three.min.js
    gltf_loader_js=${smd_view_three}/examples/js/loaders/GLTFLoader.js
    orbit_controls_js=${smd_view_three}/examples/js/controls/OrbitControls.js
    page_html=${smd_view_dir}/page.html
    viewer_js=${smd_view_dir}/viewer.js
    viewer_css=${smd_view_dir}/viewer.css)
set(smd_view_files "")
foreach(entry IN LISTS smd_view_inputs)
  string(REGEX REPLACE "^[^=]*=" "" file ${entry})
  if(NOT EXISTS ${file})
    message(FATAL_ERROR "smd-view: ${file} is missing (three.js ${smd_view_three_version} is expected: "
                        "run scripts/js-deps --force)")
  endif()
  list(APPEND smd_view_files ${file})
endforeach()
set(SMD_VIEW_ASSETS ${CMAKE_CURRENT_BINARY_DIR}/smd-view-assets/assets.cpp)
list(JOIN smd_view_inputs "|" smd_view_assets_arg)
add_custom_command(
  OUTPUT ${SMD_VIEW_ASSETS}
  COMMAND ${CMAKE_COMMAND} -DOUT=${SMD_VIEW_ASSETS} -DTHREE_VERSION=${smd_view_three_version}
          "-DASSETS=${smd_view_assets_arg}" -P ${smd_view_dir}/embed.cmake
  DEPENDS ${smd_view_files} ${smd_view_dir}/embed.cmake
  COMMENT "Embedding three.js ${smd_view_three_version} and the smd-view page"
  VERBATIM)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  # One literal per asset (three.min.js: 600 kB), beyond the 64 kB the standard asks compilers to take.
  set_source_files_properties(${SMD_VIEW_ASSETS} PROPERTIES COMPILE_OPTIONS -Wno-overlength-strings)
endif()
