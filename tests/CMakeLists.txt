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

# Repository rules a compiler does not check: includes point one way (src/CMakeLists.txt's order),
# no module reaches into another's internal/ headers, and equations are cited as Eq. (N).
# The repository's .clang-format holds for src/, tests/ and bench/ (clang-format from the test set).
add_test(NAME repo.format COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_format.sh
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
if(Python3_Interpreter_FOUND)
  # No function in src/ over 150 lines (scripts/check_functions.py, clang-tidy's count).
  add_test(NAME repo.functions COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check_functions.py
           --limit 150 src WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  add_test(NAME repo.layout COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check_layout.py
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endif()

# Every module's public header compiles on its own (what a user of one library includes).
set(_umbrella common/common.h model/model.h io/io.h signal/signal.h sim/sim.h fit/fit.h study/study.h
    campaign/campaign.h report/report.h cli/cli.h)
set(_umbrella_sources)
foreach(h ${_umbrella})
  string(REPLACE "/" "_" stem ${h})
  set(f ${CMAKE_CURRENT_BINARY_DIR}/public_headers/${stem}.cpp)
  file(CONFIGURE OUTPUT ${f} CONTENT "#include \"${h}\"\n")
  list(APPEND _umbrella_sources ${f})
endforeach()
add_library(public_headers_compile OBJECT ${_umbrella_sources})
target_link_libraries(public_headers_compile PRIVATE roughvib_cli)
