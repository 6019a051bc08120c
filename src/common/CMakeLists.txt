# What every module uses and none owns: the error types, strict configuration files (one
# description per config struct drives parsing, writing, JSON Schema and docs), number
# formatting, bracketed root finding, threads, progress reporting and provenance.
find_package(Threads REQUIRED)
configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/common/version.h @ONLY)
add_library(roughvib_common
  errors.cpp
  config.cpp
  format.cpp
  parallel.cpp
  provenance.cpp
  root_finding.cpp
  statistics.cpp
)
target_include_directories(roughvib_common PUBLIC ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(roughvib_common PUBLIC nlohmann_json::nlohmann_json Threads::Threads
                      PRIVATE Eigen3::Eigen)
