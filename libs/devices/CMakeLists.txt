# libs/devices — capture: the device interface, replay of takes and captures, JSON Lines stream
# ingestion (stdin, UDP), and the crash-safe recorder with its journal (smd-stream/1).
file(GLOB SMD_DEVICES_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(smd_devices STATIC ${SMD_DEVICES_SOURCES})
add_library(smd::devices ALIAS smd_devices)
set_target_properties(smd_devices PROPERTIES EXPORT_NAME devices POSITION_INDEPENDENT_CODE ON)
target_include_directories(smd_devices PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Threads: the journal's background fdatasync.
find_package(Threads REQUIRED)
target_link_libraries(smd_devices PUBLIC smd::smd PRIVATE nlohmann_json::nlohmann_json Threads::Threads)
smd_target_warnings(smd_devices)

install(TARGETS smd_devices EXPORT smdTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/smd DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
