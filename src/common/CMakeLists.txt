# What every module uses and none owns: the error types, strict configuration files (one
# description per config struct drives parsing, writing, JSON Schema and docs; one per output
# struct drives the cache, summary.json, results.h5 and their docs), number
# formatting, bracketed root finding, threads, progress reporting and provenance.
find_package(Threads REQUIRED)
# version.h is written at build time (version.cmake): `git describe` of the tree being built.
set(ROUGHVIB_VERSION_H ${CMAKE_CURRENT_BINARY_DIR}/generated/common/version.h)
add_custom_target(roughvib_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DIN=${CMAKE_CURRENT_SOURCE_DIR}/version.h.in
          -DOUT=${ROUGHVIB_VERSION_H} -DPROJECT_VERSION=${PROJECT_VERSION} -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/version.cmake
  BYPRODUCTS ${ROUGHVIB_VERSION_H}
  COMMENT "version.h: git describe of the source tree")
add_library(roughvib_common
  errors.cpp
  config.cpp
  format.cpp
  output.cpp
  parallel.cpp
  provenance.cpp
  root_finding.cpp
  statistics.cpp
  text.cpp
)
target_include_directories(roughvib_common PUBLIC ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_dependencies(roughvib_common roughvib_version)
target_link_libraries(roughvib_common PUBLIC nlohmann_json::nlohmann_json Threads::Threads
                      PRIVATE Eigen3::Eigen)
roughvib_unity(roughvib_common 3 provenance.cpp)  # top-level CMakeLists.txt says why
