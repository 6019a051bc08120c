add_library(roughvib_io
  atomic_file.cpp
  record.cpp
)
target_include_directories(roughvib_io PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(roughvib_io PUBLIC roughvib_model nlohmann_json::nlohmann_json)
