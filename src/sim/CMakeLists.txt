# Section 4's simulator: scenes, the event loop with its two contact models (points on the
# idealised surface or a sawtooth; a rough profile on a rough counter surface), Poisson-Coulomb
# impacts with the Lemke LCP solver, rough profiles (generated, or read through io) and Eq. (39)
# run-in wear.
add_library(roughvib_sim
  lcp.cpp
  siconos_dat.cpp
  internal/lexico_ratio.cpp
  scene.cpp
  scene_values.cpp
  paper_scenes.cpp
  engine.cpp
  limits.cpp
  phases.cpp
  internal/event_loop.cpp
  internal/point_contacts.cpp
  internal/profile_contacts.cpp
  internal/impact.cpp
  profile.cpp
  rough_profiles.cpp
  wear.cpp
)
target_include_directories(roughvib_sim PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(roughvib_sim PUBLIC roughvib_model roughvib_io Eigen3::Eigen)
roughvib_unity(roughvib_sim 6)  # top-level CMakeLists.txt says why
