# libFuzzer targets of every reader we wrote, one convention: fuzz_<format>.cpp here, seeds in
# corpus/<format>/, inputs that once failed in regressions/<format>/. Each target is built with
# Debian's clang when present (the main build uses g++; the readers' sources are compiled again
# with -fsanitize=fuzzer,address,undefined) into bin/fuzz_<format>; scripts/fuzz.sh builds and
# runs them. The unit tests replay every regression and seed through the same entry points
# (tests/io/fuzz_replay_test.cpp); ctest also runs the text readers' targets for 5 s each (fuzz.*).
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
# What every target links: the record, its checks and options, units, metadata, text helpers.
set(FUZZ_BASE ${IO}/internal/text.cpp ${IO}/internal/timebase.cpp ${IO}/internal/time_names.cpp
    ${IO}/units.cpp ${IO}/options.cpp ${IO}/source.cpp ${IO}/metadata.cpp ${IO}/record.cpp
    ${PROJECT_SOURCE_DIR}/src/common/format.cpp)
# The code under test, by target.
set(FUZZ_csv ${IO}/formats/csv.cpp)
set(FUZZ_lvm ${IO}/formats/lvm.cpp)
set(FUZZ_uff58 ${IO}/formats/uff58.cpp)
set(FUZZ_tdms ${IO}/formats/tdms.cpp ${IO}/formats/binary_common.cpp)
set(FUZZ_mdf ${IO}/formats/mdf.cpp ${IO}/formats/binary_common.cpp)
set(FUZZ_wav ${IO}/formats/wav_check.cpp ${IO}/formats/binary_common.cpp)
set(FUZZ_mat ${IO}/formats/mat_check.cpp ${IO}/internal/hdf5_precheck.cpp ${IO}/formats/binary_common.cpp)
set(FUZZ_hdf5 ${IO}/internal/hdf5_precheck.cpp ${IO}/formats/binary_common.cpp)

set(FUZZ_TARGETS csv lvm uff58 tdms mdf wav mat hdf5)

# One object per source, shared by the targets that need it.
set(FUZZ_ALL ${FUZZ_BASE})
foreach(t ${FUZZ_TARGETS})
  list(APPEND FUZZ_ALL ${FUZZ_${t}})
endforeach()
list(REMOVE_DUPLICATES FUZZ_ALL)
foreach(src ${FUZZ_ALL})
  file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR}/src ${src})
  string(REGEX REPLACE "[/.]" "_" stem ${rel})
  set(obj ${CMAKE_CURRENT_BINARY_DIR}/obj/${stem}.o)
  add_custom_command(OUTPUT ${obj}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/obj
    COMMAND ${ROUGHVIB_CLANGXX} ${FUZZ_FLAGS} -MD -MF ${obj}.d -c ${src} -o ${obj}
    # The headers each source includes, from clang's depfile: IMPLICIT_DEPENDS is honoured by
    # the Makefile generators only, so under Ninja a changed header (io/record.h) left stale
    # objects whose Record layout differed from the entry point's (a SEGV in ~Record).
    DEPENDS ${src} DEPFILE ${obj}.d COMMENT "clang (fuzz) ${rel}" VERBATIM)
  set(OBJ_${stem} ${obj})
endforeach()

foreach(t ${FUZZ_TARGETS})
  set(objects)
  foreach(src ${FUZZ_BASE} ${FUZZ_${t}})
    file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR}/src ${src})
    string(REGEX REPLACE "[/.]" "_" stem ${rel})
    list(APPEND objects ${OBJ_${stem}})
  endforeach()
  list(REMOVE_DUPLICATES objects)
  set(bin ${CMAKE_BINARY_DIR}/bin/fuzz_${t})
  set(entry ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${t}.cpp)
  add_custom_command(OUTPUT ${bin}
    COMMAND ${ROUGHVIB_CLANGXX} ${FUZZ_FLAGS} -fsanitize=fuzzer -MD -MF ${bin}.d ${entry} ${objects} -lz -o ${bin}
    DEPENDS ${entry} ${objects} DEPFILE ${bin}.d COMMENT "clang (fuzz) fuzz_${t}" VERBATIM)
  add_custom_target(fuzz_${t} DEPENDS ${bin})
endforeach()

# The text readers' targets are built with everything and run by ctest for 5 s each (regression
# inputs replayed first); the binary formats' on demand (scripts/fuzz.sh builds what it runs).
add_custom_target(fuzzers ALL DEPENDS fuzz_csv fuzz_lvm fuzz_uff58)
foreach(t csv lvm uff58)
  add_test(NAME fuzz.${t} COMMAND ${PROJECT_SOURCE_DIR}/scripts/fuzz.sh --build ${CMAKE_BINARY_DIR}
           --no-build --seconds 5 ${t})
endforeach()
