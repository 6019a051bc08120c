# The CLI is tested as users run it: the built binary, success and failure paths.
if(EXISTS /usr/bin/python3)
  set(ROUGHVIB_PYTHON /usr/bin/python3)  # Debian's, which has numpy/scipy/jsonschema
else()
  set(ROUGHVIB_PYTHON ${Python3_EXECUTABLE})
endif()
set(CLITEST ${ROUGHVIB_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/clitest.py $<TARGET_FILE:roughvib>)

add_test(NAME cli.predict.table1_json COMMAND ${CLITEST} predict-table1)
add_test(NAME cli.predict.experiment_json COMMAND ${CLITEST} predict-experiment)
add_test(NAME cli.reproduce.json COMMAND ${CLITEST} reproduce)
add_test(NAME cli.schema.params_up_to_date
         COMMAND ${CLITEST} schema ${PROJECT_SOURCE_DIR}/data_schema/params.schema.json)
add_test(NAME cli.predict.example_params
         COMMAND ${CLITEST} validate-examples ${PROJECT_SOURCE_DIR}/data_schema/params.schema.json
                 ${PROJECT_SOURCE_DIR}/examples/params)

# name | exit code | regex | arguments
function(cli_expect name code regex)
  add_test(NAME cli.${name} COMMAND ${CLITEST} expect ${code} ${regex} -- ${ARGN})
endfunction()
cli_expect(predict.human_table 0 "f_m +\\(40\\) +20511.3723 +Hz" predict --preset paper-table1)
cli_expect(predict.flags 0 "f_b +\\(8\\) +11917.2219" predict --mass-kg 4e-5 --load-N 2
           --speed-m-s 10 --xi-deg 4 --eps 0.5 --kl 0.2 --kr 0.25 --width-m 0.01)
cli_expect(predict.bad_eps 2 "eps = 1 is outside the allowed range 0 <= eps < 1" predict
           --preset paper-table1 --eps 1)
cli_expect(predict.bad_xi 2 "xi = 90 deg is outside the allowed range 0 < xi < 90 deg" predict
           --preset paper-table1 --xi-deg 90)
cli_expect(predict.missing 2 "missing: --load-N --speed-m-s --xi-deg --eps --kl --kr --width-m"
           predict --mass-kg 1)
cli_expect(predict.preset_and_params 2 "excludes" predict --preset paper-table1 --params
           ${PROJECT_SOURCE_DIR}/examples/params/paper-experiment.json)
cli_expect(predict.bad_params_key 2 "bad-key.json: mass: unknown key" predict --params
           ${CMAKE_CURRENT_SOURCE_DIR}/data/bad-key.json)
cli_expect(predict.bad_params_syntax 2 "bad-syntax.json:3:.*invalid JSON" predict --params
           ${CMAKE_CURRENT_SOURCE_DIR}/data/bad-syntax.json)
cli_expect(predict.bad_params_range 2 "bad-range.json: kr: value 0.7 is outside the allowed range 0 <= kr <= 0.5"
           predict --params ${CMAKE_CURRENT_SOURCE_DIR}/data/bad-range.json)
cli_expect(predict.no_steady_state 0 "regime: large-rocking" predict --preset paper-table1
           --eps 0.999999999999999)
cli_expect(unknown_subcommand 2 "error" frobnicate)
cli_expect(version 0 "roughvib 0\\.1\\.0" --version)
cli_expect(reproduce.human 0 "Sec. 6, Eq. \\(40\\), experiment +142 +141.771278" reproduce)

# io: info/import/validate/export (issue 3). h5py/h5dump checks in tests/io/cli_io_test.py.
set(IO_DATA ${PROJECT_SOURCE_DIR}/tests/io/data)
set(IO_CLITEST ${ROUGHVIB_PYTHON} ${PROJECT_SOURCE_DIR}/tests/io/cli_io_test.py $<TARGET_FILE:roughvib>)
foreach(check info-json round-trip raw-integers validate-broken atomic)
  add_test(NAME cli.io.${check} COMMAND ${IO_CLITEST} ${check} ${IO_DATA} ${ROUGHVIB_SHARED_DIR})
endforeach()
cli_expect(io.info_human 0 "gap +6 +25000 +m +um" info ${IO_DATA}/run.csv)
cli_expect(io.info_missing_file 2 "does not exist" info ${IO_DATA}/absent.csv)
cli_expect(io.info_unsupported 2 "junk.bin: unsupported or unrecognised file format" info ${IO_DATA}/junk.bin)
cli_expect(io.import_missing_channel 2 "run.csv: no channel \"depth\" \\(channels: \"gap\", \"force\"\\)"
           import ${IO_DATA}/run.csv --channel depth -o ${CMAKE_CURRENT_BINARY_DIR}/never.h5)
cli_expect(io.import_flag_conflict 2 "--load-N: contradicting metadata: load_N = 0.5, but the record already has load_N = 0.45"
           import ${IO_DATA}/run.csv --load-N 0.5 -o ${CMAKE_CURRENT_BINARY_DIR}/never.h5)
cli_expect(io.import_flag_override 0 "2 channel\\(s\\) x 6 samples"
           import ${IO_DATA}/run.csv --load-N 0.5 --override -o ${CMAKE_CURRENT_BINARY_DIR}/io-override.h5)
cli_expect(io.import_file_conflict 2 "contradict.csv:2: contradicting metadata: load_N = 0.9"
           import ${IO_DATA}/contradict.csv -o ${CMAKE_CURRENT_BINARY_DIR}/never.h5)
cli_expect(io.import_units_conflict 2 "file gives unit \"um\" but --units says \"mm\""
           import ${IO_DATA}/run.csv --channel gap --units mm -o ${CMAKE_CURRENT_BINARY_DIR}/never.h5)
cli_expect(io.import_nonmonotonic 2 "nonmono.csv:4: time column is not increasing: t = 0.5 s follows t = 1 s"
           import ${IO_DATA}/nonmono.csv -o ${CMAKE_CURRENT_BINARY_DIR}/never.h5)
cli_expect(io.import_nonuniform 2 "gap.csv:5: time column is not uniform.*--resample"
           import ${IO_DATA}/gap.csv -o ${CMAKE_CURRENT_BINARY_DIR}/never.h5)
cli_expect(io.import_resample 0 "1 channel\\(s\\) x 4 samples"
           import ${IO_DATA}/gap.csv --resample -o ${CMAKE_CURRENT_BINARY_DIR}/io-resampled.h5)
cli_expect(io.import_clipping_warning 0 "warning: .*clip.csv: channel \"gap\": gauge clipping: 12 samples from sample 10 pinned at value -5e-05 m"
           import ${IO_DATA}/clip.csv -o ${CMAKE_CURRENT_BINARY_DIR}/io-clip.h5)
cli_expect(io.import_bad_set 2 "--set load: expected KEY=VALUE"
           import ${IO_DATA}/run.csv --set load -o ${CMAKE_CURRENT_BINARY_DIR}/never.h5)
cli_expect(io.import_bad_metadata_value 2 "--set gauge_range_m: gauge_range_m = \"wide\" is not a finite number"
           import ${IO_DATA}/run.csv --set gauge_range_m=wide -o ${CMAKE_CURRENT_BINARY_DIR}/never.h5)
cli_expect(io.validate_not_hdf5 2 "run.csv: not an HDF5 file" validate ${IO_DATA}/run.csv)
cli_expect(io.export_missing_channel 2 "no channel \"depth\"" export ${IO_DATA}/run.csv --channel depth
           -o ${CMAKE_CURRENT_BINARY_DIR}/never.csv)

# Spectral CLI (issue 4): JSON contract of `peaks`, `spectrum` numbers against scipy, failures.
set(SIGNAL_CHECK ${ROUGHVIB_PYTHON} ${PROJECT_SOURCE_DIR}/tests/signal/cli_check.py $<TARGET_FILE:roughvib>)
add_test(NAME cli.signal.peaks_steady COMMAND ${SIGNAL_CHECK} peaks-steady)
add_test(NAME cli.signal.peaks_comb COMMAND ${SIGNAL_CHECK} peaks-comb)
add_test(NAME cli.signal.peaks_none COMMAND ${SIGNAL_CHECK} peaks-none)
add_test(NAME cli.signal.spectrum_csv COMMAND ${SIGNAL_CHECK} spectrum-csv)
add_test(NAME cli.signal.peaks_runup COMMAND ${SIGNAL_CHECK} peaks-runup)
set(SIGNAL_DATA ${PROJECT_SOURCE_DIR}/tests/signal/data)
cli_expect(signal.peaks_band_nyquist 2 "band = 100:20000 Hz: upper edge is above the Nyquist frequency 12500 Hz"
           peaks ${IO_DATA}/run.csv --channel gap --band 100:20000)
cli_expect(signal.peaks_bad_band 2 "--band \"abc\": expected LO:HI" peaks ${IO_DATA}/run.csv --band abc)
cli_expect(signal.spectrum_constant 2 "channel \"displacement\": record is constant \\(every one of its 64 samples = 2e-06\\)"
           spectrum ${SIGNAL_DATA}/constant.csv -o ${CMAKE_CURRENT_BINARY_DIR}/constant_spectrum.csv)
cli_expect(signal.spectrum_h5_unavailable 2 "only .csv spectrum output is available"
           spectrum ${SIGNAL_DATA}/constant.csv -o ${CMAKE_CURRENT_BINARY_DIR}/s.h5)
cli_expect(signal.spectrum_segment_too_long 2 "segment_length = 1000 samples is longer than the record \\(64 samples\\)"
           spectrum ${SIGNAL_DATA}/constant.csv --welch 1000 -o ${CMAKE_CURRENT_BINARY_DIR}/s.csv)
cli_expect(signal.spectrum_bad_window 2 "window = \"kaiser\" is not a known window"
           spectrum ${SIGNAL_DATA}/constant.csv --window kaiser -o ${CMAKE_CURRENT_BINARY_DIR}/s.csv)
