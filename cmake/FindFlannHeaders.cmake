# FLANN's C++ API is header-only; its exported CMake target would link a whole static archive.
# Defines the interface target gisym_flann_headers (FLANN's headers include lz4's).
find_path(FLANN_INCLUDE_DIR flann/flann.hpp)
find_path(LZ4_INCLUDE_DIR lz4.h)
find_library(LZ4_LIBRARY lz4)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(FlannHeaders REQUIRED_VARS FLANN_INCLUDE_DIR LZ4_INCLUDE_DIR LZ4_LIBRARY)
if(FlannHeaders_FOUND AND NOT TARGET gisym_flann_headers)
  add_library(gisym_flann_headers INTERFACE IMPORTED)
  set_target_properties(gisym_flann_headers PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${FLANN_INCLUDE_DIR};${LZ4_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${LZ4_LIBRARY}")
endif()
