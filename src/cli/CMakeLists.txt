add_library(roughvib_cli
  app.cpp
  output.cpp
  predict.cpp
  reproduce.cpp
  schema.cpp
  info.cpp
  import.cpp
  validate.cpp
  export.cpp
  spectrum.cpp
  peaks.cpp
)
target_include_directories(roughvib_cli PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(roughvib_cli PUBLIC roughvib_model roughvib_io CLI11::CLI11 nlohmann_json::nlohmann_json)
target_link_libraries(roughvib_cli PUBLIC roughvib_signal)

add_executable(roughvib main.cpp)
target_link_libraries(roughvib PRIVATE roughvib_cli)
