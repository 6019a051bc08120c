configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/model/version.h @ONLY)
add_library(roughvib_model
  closed_form.cpp
  parameters.cpp
  config.cpp
  provenance.cpp
  internal/root_finding.cpp
)
target_include_directories(roughvib_model PUBLIC ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(roughvib_model PUBLIC nlohmann_json::nlohmann_json)
