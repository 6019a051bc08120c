# Tests mirror src/: one folder per module. Data from ../shared is optional: tests that need it
# skip with a message when it is absent.
set(ROUGHVIB_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "Shared material (paper, peers' files)")
find_package(Python3 COMPONENTS Interpreter)

function(roughvib_gtest name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE
    ROUGHVIB_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ROUGHVIB_SHARED_DIR="${ROUGHVIB_SHARED_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(common)
add_subdirectory(model)
add_subdirectory(sim)
add_subdirectory(io)
add_subdirectory(cli)
add_subdirectory(signal)
add_subdirectory(fit)
add_subdirectory(study)
add_subdirectory(campaign)
add_subdirectory(report)
add_subdirectory(fuzz)
