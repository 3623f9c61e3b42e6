# libs/devices — capture: the device interface, replay of takes and captures, JSON Lines stream
# ingestion (stdin, UDP), OSC trackers, the SpaceMouse, libsurvive imports, and the crash-safe recorder with its journal (smd-stream/1).
file(GLOB SMD_DEVICES_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(smd_devices STATIC ${SMD_DEVICES_SOURCES})
add_library(smd::devices ALIAS smd_devices)
set_target_properties(smd_devices PROPERTIES EXPORT_NAME devices POSITION_INDEPENDENT_CODE ON)
target_include_directories(smd_devices PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Threads: the journal's background fdatasync. liblo: OSC messages and bundles (osc.cpp). libusb:
# the SpaceMouse (spacemouse.cpp). zlib: gzip'd libsurvive recordings (survive.cpp).
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBLO REQUIRED IMPORTED_TARGET liblo)
pkg_check_modules(LIBUSB REQUIRED IMPORTED_TARGET libusb-1.0)
find_package(ZLIB REQUIRED)
# smd::internal: the one JSON reading layer (stream lines, track extras); never installed.
target_link_libraries(smd_devices PUBLIC smd::smd PRIVATE $<BUILD_INTERFACE:smd::internal> Threads::Threads
  PkgConfig::LIBLO PkgConfig::LIBUSB ZLIB::ZLIB)
smd_target_warnings(smd_devices)

install(TARGETS smd_devices EXPORT smdTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/smd DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
