roughvib_gtest(sim_tests engine_test.cpp extreme_test.cpp event_loop_test.cpp scene_values_test.cpp
  phases_test.cpp paper_scenes_test.cpp limits_test.cpp)
target_link_libraries(sim_tests PRIVATE roughvib_sim)
roughvib_gtest(sim_lcp_tests
  lcp_test.cpp
  siconos_lcp_test.cpp
)
target_link_libraries(sim_lcp_tests PRIVATE roughvib_sim nlohmann_json::nlohmann_json)

# Section 4.4: rough profiles, the many-contact engine, Eq. (39)'s energy per point.
roughvib_gtest(sim_rough_tests rough_test.cpp wear_test.cpp)
target_link_libraries(sim_rough_tests PRIVATE roughvib_sim roughvib_io)
