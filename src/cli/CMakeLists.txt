add_library(roughvib_cli
  app.cpp
  lcp.cpp
  output.cpp
  predict.cpp
  reproduce.cpp
  schema.cpp
  simulate.cpp
  convergence.cpp
  info.cpp
  import.cpp
  validate.cpp
  export.cpp
  fit.cpp
  spectrum.cpp
  peaks.cpp
  ensemble.cpp
  rough_convergence.cpp
)
target_include_directories(roughvib_cli PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(roughvib_cli PUBLIC roughvib_model roughvib_io roughvib_sim roughvib_fit roughvib_report roughvib_signal
                      CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(roughvib main.cpp)
target_link_libraries(roughvib PRIVATE roughvib_cli)
