add_library(roughvib_io
  atomic_file.cpp
  record.cpp
)
target_include_directories(roughvib_io PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(roughvib_io PUBLIC roughvib_model nlohmann_json::nlohmann_json)

# Binary formats (TDMS, MDF, MAT, WAV): libmatio and libsndfile through pkg-config, zlib for
# MDF ##DZ blocks.
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET GLOBAL matio)
pkg_check_modules(SNDFILE REQUIRED IMPORTED_TARGET sndfile)
find_package(ZLIB REQUIRED)
target_sources(roughvib_io PRIVATE
  formats/binary_common.cpp
  formats/tdms.cpp
  formats/wav.cpp
  formats/mat.cpp
  formats/mat_check.cpp
  formats/mdf.cpp
)
target_link_libraries(roughvib_io PRIVATE PkgConfig::MATIO PkgConfig::SNDFILE ZLIB::ZLIB)
