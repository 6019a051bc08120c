# Simulator: LCP solver (Lemke) and its Siconos file reader; the event-driven engine.
add_library(roughvib_sim
  lcp.cpp
  siconos_dat.cpp
  internal/lexico_ratio.cpp
  scene.cpp
  engine.cpp
  internal/impact.cpp
)
target_include_directories(roughvib_sim PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(roughvib_sim PUBLIC roughvib_model Eigen3::Eigen)

# Section 4.4: rough profiles (generated or measured, via io) and the many-contact engine.
target_sources(roughvib_sim PRIVATE profile.cpp rough_engine.cpp)
target_link_libraries(roughvib_sim PUBLIC roughvib_io)
