# smd_add_library(NAME [PUBLIC deps...] [PRIVATE deps...]): the static library libs/NAME, built the
# way every library of the project is. Target smd_NAME, alias smd::NAME, exported (smdTargets) as
# smd::NAME; sources: every src/*.cpp (a glob checked again at each build, so a new file cannot be
# forgotten); public headers: include/, installed; position-independent (consumers may link it into
# a shared object); the project's warnings (SmdWarnings.cmake).
function(smd_add_library name)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "" "" "PUBLIC;PRIVATE")
  if(ARG_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "smd_add_library(${name}): unexpected arguments ${ARG_UNPARSED_ARGUMENTS}")
  endif()
  set(target smd_${name})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
  add_library(${target} STATIC ${sources})
  add_library(smd::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name} POSITION_INDEPENDENT_CODE ON)
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} PUBLIC ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE})
  smd_target_warnings(${target})
  install(TARGETS ${target} EXPORT smdTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/smd DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()
