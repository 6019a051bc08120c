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

# Build time (issue 16): every module is built as unity translation units (a few sources
# compiled as one; no two sources of a module may define the same name in their anonymous
# namespaces). Each of the 23 command-line sources compiled CLI11 and nlohmann-json's inline
# code again at -O3: 280 s of CPU for src/cli alone, 39% of the 715 s that `roughvib`'s 113
# sources took one by one, against 48 s as one unit; the whole target now takes 375 s of CPU in
# 23 units, 198 s on 2 cores with Ninja (g++ 12; precompiled headers saved 5%, -O2 7%, so
# neither is used). `roughvib_unity`
# takes the target and the sources per unit (about half the target's, so both cores work);
# sources named after it compile on their own (those that include version.h, which changes with
# each commit, or take flags of their own). -DROUGHVIB_UNITY_BUILD=OFF compiles every source
# alone (what to use when hunting a missing #include that a unity unit hides).
option(ROUGHVIB_UNITY_BUILD "Compile each module of src/ as a few unity units" ON)
function(roughvib_unity target batch)
  if(ROUGHVIB_UNITY_BUILD)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${batch})
    # In a unity unit every source is an #included file, and g++ warns when a class there holds
    # a type from an anonymous namespace (-Wsubobject-linkage), which it does not for a .cpp.
    target_compile_options(${target} PRIVATE -Wno-subobject-linkage)
    if(ARGN)
      set_source_files_properties(${ARGN} TARGET_DIRECTORY ${target} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
    endif()
  endif()
endfunction()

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
