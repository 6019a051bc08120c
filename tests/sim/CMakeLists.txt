roughvib_gtest(sim_tests engine_test.cpp extreme_test.cpp)
target_link_libraries(sim_tests PRIVATE roughvib_sim)
roughvib_gtest(sim_lcp_tests
  lcp_test.cpp
  siconos_lcp_test.cpp
)
target_link_libraries(sim_lcp_tests PRIVATE roughvib_sim nlohmann_json::nlohmann_json)
