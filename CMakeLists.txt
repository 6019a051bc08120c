cmake_minimum_required(VERSION 3.25)
project(roughvib VERSION 0.1.0 DESCRIPTION "Roughness-induced slider vibration: rig data and physical model" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_compile_options(-Wall -Wextra -Wpedantic)

option(ROUGHVIB_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ROUGHVIB_BUILD_BENCH "Build the benchmarks under bench/" ON)
# Sanitizers for every target, e.g. -DROUGHVIB_SANITIZE=address,undefined (the mutation run's
# sanitizer form, README "Damaged and hostile input"). Empty: none.
set(ROUGHVIB_SANITIZE "" CACHE STRING "Comma-separated -fsanitize= list for every target (empty: none)")
if(ROUGHVIB_SANITIZE)
  add_compile_options(-fsanitize=${ROUGHVIB_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${ROUGHVIB_SANITIZE})
endif()

# Dependencies: Debian 12 packages only (scripts/install-deps.sh); README says why each is here.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 2.1 REQUIRED)

add_subdirectory(src)

if(ROUGHVIB_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(ROUGHVIB_BUILD_BENCH AND EXISTS ${PROJECT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
