# libs/devices — capture: the device interface, replay of takes and captures, JSON Lines stream
# ingestion (stdin, UDP), OSC trackers, the SpaceMouse, libsurvive imports, and the crash-safe
# recorder with its journal (smd-stream/1).
# Threads: the journal's background fdatasync. liblo: OSC messages and bundles (osc_decoder.cpp).
# libusb: the SpaceMouse (spacemouse.cpp). zlib: gzip'd libsurvive recordings (survive.cpp).
# smd::internal: the one JSON reading layer (stream lines, track extras); never installed.
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBLO REQUIRED IMPORTED_TARGET liblo)
pkg_check_modules(LIBUSB REQUIRED IMPORTED_TARGET libusb-1.0)
find_package(ZLIB REQUIRED)
smd_add_library(devices PUBLIC smd::smd
  PRIVATE $<BUILD_INTERFACE:smd::internal> Threads::Threads PkgConfig::LIBLO PkgConfig::LIBUSB ZLIB::ZLIB)
