find_package(Ceres REQUIRED)
add_library(roughvib_fit
  series.cpp
  spec.cpp
  synthetic.cpp
  fit.cpp
  internal/engine.cpp
  report.cpp
  internal/autodiff_check.cpp
)
target_include_directories(roughvib_fit PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(roughvib_fit PUBLIC roughvib_model nlohmann_json::nlohmann_json
                      PRIVATE Ceres::ceres Eigen3::Eigen)
roughvib_unity(roughvib_fit 4)  # top-level CMakeLists.txt says why
