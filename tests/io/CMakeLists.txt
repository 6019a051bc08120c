roughvib_gtest(io_tests format_test.cpp options_test.cpp metadata_test.cpp record_test.cpp csv_test.cpp
  lvm_test.cpp uff58_test.cpp units_test.cpp hdf5_record_test.cpp)
target_link_libraries(io_tests PRIVATE roughvib_io)
# hdf5_record_test.cpp calls io/internal/hdf5_util.h (libhdf5 types in its declarations).
find_package(HDF5 REQUIRED COMPONENTS C)
target_include_directories(io_tests PRIVATE ${HDF5_INCLUDE_DIRS})

# Binary importers (TDMS, MDF, MAT, WAV) and the reader interface: tests call each FormatReader's
# open/sniff directly.
roughvib_gtest(io_binary_tests source_test.cpp tdms_test.cpp wav_test.cpp mat_test.cpp mdf_test.cpp)
target_link_libraries(io_binary_tests PRIVATE roughvib_io PkgConfig::MATIO)
target_include_directories(io_binary_tests PRIVATE ${PROJECT_SOURCE_DIR})

# The libFuzzer targets (tests/io/fuzz/: fuzz_<format>.cpp, built with clang, run by
# scripts/fuzz.sh) are also compiled into the unit tests, each entry point under its own name
# (<Format>FuzzOneInput), which replay every input in tests/io/fuzz/regressions/<format>/ and
# corpus/<format>/ (fuzz_replay_test.cpp).
set(_fuzz_targets csv:Csv lvm:Lvm uff58:Uff58 tdms:Tdms mdf:Mdf wav:Wav mat:Mat hdf5:Hdf5)
foreach(pair ${_fuzz_targets})
  string(REPLACE ":" ";" pair ${pair})
  list(GET pair 0 file)
  list(GET pair 1 symbol)
  target_sources(io_binary_tests PRIVATE fuzz/fuzz_${file}.cpp)
  set_source_files_properties(fuzz/fuzz_${file}.cpp PROPERTIES COMPILE_DEFINITIONS LLVMFuzzerTestOneInput=${symbol}FuzzOneInput)
endforeach()
target_sources(io_binary_tests PRIVATE fuzz_replay_test.cpp)
target_compile_definitions(io_binary_tests PRIVATE ROUGHVIB_FUZZ_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fuzz")
add_subdirectory(fuzz)

# The six real MAT recordings (shared/data/real, MANIFEST.md #1-#6) against scipy.io.loadmat and
# a numpy spectrum; each skips with a message when the files are absent. Needs numpy, scipy and
# h5py: Debian's python3 as tests/cli picks it (that choice is made there, later in the tree).
if(EXISTS /usr/bin/python3)
  set(_real_mat_python /usr/bin/python3)
else()
  set(_real_mat_python ${Python3_EXECUTABLE})
endif()
foreach(key cwru-97 cwru-105 cwru-130 cwru-109 mfpt-outer mfpt-isb)
  add_test(NAME io.real_mat.${key}
           COMMAND ${_real_mat_python} ${CMAKE_CURRENT_SOURCE_DIR}/real_mat_test.py $<TARGET_FILE:roughvib>
                   ${ROUGHVIB_SHARED_DIR} ${key})
  set_tests_properties(io.real_mat.${key} PROPERTIES SKIP_RETURN_CODE 77)
endforeach()
foreach(key uff lvm tdms)
  add_test(NAME io.real_files.${key}
           COMMAND ${_real_mat_python} ${CMAKE_CURRENT_SOURCE_DIR}/real_files_test.py $<TARGET_FILE:roughvib>
                   ${ROUGHVIB_SHARED_DIR} ${key})
  set_tests_properties(io.real_files.${key} PROPERTIES SKIP_RETURN_CODE 77)
endforeach()

# A DAQ's own metadata (issue 27): MAT structs with unit fields and nested operating points, a
# CSV header line analyze cannot use, formats roughvib cannot read; files written at test time.
foreach(check mat-struct csv-load-unit foreign-format)
  add_test(NAME io.daq.${check}
           COMMAND ${_real_mat_python} ${CMAKE_CURRENT_SOURCE_DIR}/daq_metadata_test.py $<TARGET_FILE:roughvib>
                   ${check})
endforeach()

# The real headerless table (shared/data/real, MANIFEST.md #7, IMS) against numpy.loadtxt; skips
# with a message when the file is absent.
add_test(NAME io.real_csv.ims
         COMMAND ${_real_mat_python} ${CMAKE_CURRENT_SOURCE_DIR}/real_csv_test.py $<TARGET_FILE:roughvib>
                 ${ROUGHVIB_SHARED_DIR})
set_tests_properties(io.real_csv.ims PROPERTIES SKIP_RETURN_CODE 77)

# Issue 17's reproducers (shared/data/repro): each damaged file ends in under 5 s with exit 2 and
# one line naming it; skips with a message when the folder is absent.
add_test(NAME io.repro_damaged_files
         COMMAND ${_real_mat_python} ${CMAKE_CURRENT_SOURCE_DIR}/repro_test.py $<TARGET_FILE:roughvib>
                 ${ROUGHVIB_SHARED_DIR} ${CMAKE_CURRENT_BINARY_DIR}/repro)
set_tests_properties(io.repro_damaged_files PROPERTIES SKIP_RETURN_CODE 77)

# Issue 17: HDF5 records damaged where libhdf5 does not notice (an extent far beyond the stored
# bytes, non-UTF-8 string bytes), written with h5py.
add_test(NAME io.hdf5_damage
         COMMAND ${_real_mat_python} ${CMAKE_CURRENT_SOURCE_DIR}/hdf5_damage_test.py $<TARGET_FILE:roughvib>
                 ${CMAKE_CURRENT_BINARY_DIR}/hdf5-damage)

# Issue 17: SIGTERM / SIGINT during `import` leave no temporary and the previous output; a
# SIGKILL's temporary is removed by the next run.
add_test(NAME io.kill_import
         COMMAND ${_real_mat_python} ${CMAKE_CURRENT_SOURCE_DIR}/kill_test.py $<TARGET_FILE:roughvib>
                 ${CMAKE_CURRENT_BINARY_DIR}/kill)

# Issue 17's mutation run, short form: 2 deterministic mutants of every peer file and shipped
# record (about 300), read by `info --json` under a 10 s limit; any crash, hang, implausible
# import or unclear message fails (scripts/mutation_run.py; the long form is in the README).
add_test(NAME io.mutation_run_short
         COMMAND ${_real_mat_python} ${PROJECT_SOURCE_DIR}/scripts/mutation_run.py $<TARGET_FILE:roughvib>
                 --peers ${ROUGHVIB_SHARED_DIR}/data/peers --records ${PROJECT_SOURCE_DIR}/examples/campaign-sp400
                 --per-file 2 --timeout-s 10 --workdir ${CMAKE_CURRENT_BINARY_DIR}/mutants)
set_tests_properties(io.mutation_run_short PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
# The mutants the sanitizer form of that run found, rebuilt and read as a user would.
add_test(NAME io.mutant_regressions
         COMMAND ${_real_mat_python} ${CMAKE_CURRENT_SOURCE_DIR}/mutant_regression_test.py $<TARGET_FILE:roughvib>
                 ${ROUGHVIB_SHARED_DIR} ${CMAKE_CURRENT_BINARY_DIR}/mutant-regressions)
set_tests_properties(io.mutant_regressions PROPERTIES SKIP_RETURN_CODE 77)
# Issue 34: a full disk or a file-size limit while writing HDF5 (import, spectrum, analyze): exit
# 2, one line naming the file and the cause, the previous output intact, no temporaries; the
# tmpfs form runs as root only.
add_test(NAME io.full_disk
         COMMAND ${_real_mat_python} ${CMAKE_CURRENT_SOURCE_DIR}/full_disk_test.py $<TARGET_FILE:roughvib>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/full-disk)
set_tests_properties(io.full_disk PROPERTIES TIMEOUT 900)
# Issue 34: FIFOs, devices and NUL bytes in names, on the command line and in a campaign.
add_test(NAME io.special_files
         COMMAND ${_real_mat_python} ${CMAKE_CURRENT_SOURCE_DIR}/special_files_test.py $<TARGET_FILE:roughvib>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/special-files)
