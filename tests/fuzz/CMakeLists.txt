# libFuzzer targets for the text importers, built with Debian's clang when present (the main
# build uses g++; these compile the reader sources again with -fsanitize=fuzzer,address,undefined).
# scripts/fuzz.sh runs each for a fixed time; ctest runs each briefly (fuzz.*).
find_program(ROUGHVIB_CLANGXX NAMES clang++-14 clang++)
set(FUZZ_OK FALSE)
if(ROUGHVIB_CLANGXX)
  execute_process(COMMAND ${ROUGHVIB_CLANGXX} -print-file-name=libclang_rt.fuzzer-x86_64.a
                  OUTPUT_VARIABLE FUZZ_RT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(FUZZ_RT AND EXISTS "${FUZZ_RT}")
    set(FUZZ_OK TRUE)
  endif()
endif()

if(NOT FUZZ_OK)
  add_test(NAME fuzz.skipped COMMAND ${CMAKE_COMMAND} -E echo
           "fuzz targets skipped: clang++ with libFuzzer (clang, libclang-rt-14-dev) not found")
  set_tests_properties(fuzz.skipped PROPERTIES SKIP_REGULAR_EXPRESSION "skipped")
  return()
endif()

set(FUZZ_FLAGS -std=c++20 -O1 -g -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
    -I${PROJECT_SOURCE_DIR}/src)
set(IO ${PROJECT_SOURCE_DIR}/src/io)
set(FUZZ_SOURCES ${IO}/internal/text.cpp ${IO}/internal/timebase.cpp ${IO}/internal/time_names.cpp ${IO}/units.cpp ${IO}/options.cpp ${IO}/source.cpp ${IO}/metadata.cpp
    ${IO}/record.cpp ${IO}/formats/csv.cpp ${IO}/formats/lvm.cpp ${IO}/formats/uff58.cpp
    ${PROJECT_SOURCE_DIR}/src/common/format.cpp)
set(FUZZ_OBJECTS)
foreach(src ${FUZZ_SOURCES})
  get_filename_component(stem ${src} NAME_WE)
  set(obj ${CMAKE_CURRENT_BINARY_DIR}/obj/${stem}.o)
  add_custom_command(OUTPUT ${obj}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/obj
    COMMAND ${ROUGHVIB_CLANGXX} ${FUZZ_FLAGS} -c ${src} -o ${obj}
    DEPENDS ${src} IMPLICIT_DEPENDS CXX ${src} COMMENT "clang (fuzz) ${stem}.cpp" VERBATIM)
  list(APPEND FUZZ_OBJECTS ${obj})
endforeach()

set(FUZZERS)
foreach(t csv lvm uff)
  set(bin ${CMAKE_BINARY_DIR}/bin/fuzz_${t})
  add_custom_command(OUTPUT ${bin}
    COMMAND ${ROUGHVIB_CLANGXX} ${FUZZ_FLAGS} -fsanitize=fuzzer ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${t}.cpp
            ${FUZZ_OBJECTS} -o ${bin}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${t}.cpp ${FUZZ_OBJECTS}
    IMPLICIT_DEPENDS CXX ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${t}.cpp COMMENT "clang (fuzz) fuzz_${t}" VERBATIM)
  list(APPEND FUZZERS ${bin})
  # Short run: 5 s per parser on the seed corpus (and the peer files when present); regression
  # inputs in regressions/ replay first. scripts/fuzz.sh runs longer.
  add_test(NAME fuzz.${t} COMMAND ${CMAKE_SOURCE_DIR}/scripts/fuzz.sh --bin ${CMAKE_BINARY_DIR}/bin
           --seconds 5 --only ${t})
endforeach()
add_custom_target(fuzzers ALL DEPENDS ${FUZZERS})
