# The paper's closed forms (Sections 2, 3, 6) and their validated parameters.
add_library(roughvib_model
  closed_form.cpp
  parameters.cpp
)
target_include_directories(roughvib_model PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(roughvib_model PUBLIC roughvib_common nlohmann_json::nlohmann_json)
roughvib_unity(roughvib_model 2)  # top-level CMakeLists.txt says why
