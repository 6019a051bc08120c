# The CLI is tested as users run it: the built binary, success and failure paths.
if(EXISTS /usr/bin/python3)
  set(ROUGHVIB_PYTHON /usr/bin/python3)  # Debian's, which has numpy/scipy/jsonschema
else()
  set(ROUGHVIB_PYTHON ${Python3_EXECUTABLE})
endif()
set(CLITEST ${ROUGHVIB_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/clitest.py $<TARGET_FILE:roughvib>)

add_test(NAME cli.predict.table1_json COMMAND ${CLITEST} predict-table1)
# Issue 15: a body the load holds on the rough surface (1e-9 kg: F/m t_min^2 / 2 = 10 um per
# sustained-contact step) ends in persistent contact within seconds (it took 74 s per 4e-5 s
# of simulated time, all 400 points closed); a 1000 N load runs on, its penetration flagged.
add_test(NAME cli.simulate.light_rough_slider_ends
         COMMAND ${CLITEST} simulate-ends ${PROJECT_SOURCE_DIR}/examples/scenes/rough-fig11-corrected.json 10
                 persistent-contact -- body.mass_kg=1e-9)
add_test(NAME cli.simulate.heavy_load_penetration_flagged
         COMMAND ${CLITEST} simulate-ends ${PROJECT_SOURCE_DIR}/examples/scenes/rough-fig11-corrected.json 60
                 bouncing penetration_exceedances=1 max_penetration_m=1e-7
                 "warning~penetrated deeper than numerics.penetration_tolerance_m" -- load_N=1000)
add_test(NAME cli.simulate.fftw_wisdom
         COMMAND ${CLITEST} fftw-wisdom ${PROJECT_SOURCE_DIR}/examples/scenes/slider-ideal.json
                 ${CMAKE_CURRENT_BINARY_DIR}/fftw-wisdom-test)
add_test(NAME cli.predict.experiment_json COMMAND ${CLITEST} predict-experiment)
add_test(NAME cli.reproduce.json COMMAND ${CLITEST} reproduce)
add_test(NAME cli.schema.params_up_to_date
         COMMAND ${CLITEST} schema ${PROJECT_SOURCE_DIR}/data_schema/params.schema.json)
add_test(NAME cli.schema.sweep_up_to_date
         COMMAND ${CLITEST} schema ${PROJECT_SOURCE_DIR}/data_schema/sweep.schema.json sweep)
add_test(NAME cli.schema.reference_up_to_date
         COMMAND ${CLITEST} reference ${PROJECT_SOURCE_DIR}/data_schema/config-reference.md)
# Issue 26: the outputs' layout (results.h5, summary.json, the cache) generated from the one
# description of each result struct.
add_test(NAME cli.schema.results_up_to_date
         COMMAND ${CLITEST} results-reference ${PROJECT_SOURCE_DIR}/data_schema/results.md)
add_test(NAME cli.predict.example_params
         COMMAND ${CLITEST} validate-examples ${PROJECT_SOURCE_DIR}/data_schema/params.schema.json
                 ${PROJECT_SOURCE_DIR}/examples/params)

# name | exit code | regex | arguments
function(cli_expect name code regex)
  add_test(NAME cli.${name} COMMAND ${CLITEST} expect ${code} ${regex} -- ${ARGN})
endfunction()
cli_expect(schema.all_needs_markdown 2 "schema all: give --markdown" schema all)
cli_expect(schema.results_needs_markdown 2 "schema results: give --markdown" schema results)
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

# Simulator (issue 5): each shipped scene builds only what it needs.
set(SCENES ${PROJECT_SOURCE_DIR}/examples/scenes)
add_test(NAME cli.schema.scene_up_to_date
         COMMAND ${CLITEST} schema ${PROJECT_SOURCE_DIR}/data_schema/scene.schema.json scene)
add_test(NAME cli.simulate.scenes_validate
         COMMAND ${CLITEST} validate-scenes ${PROJECT_SOURCE_DIR}/data_schema/scene.schema.json ${SCENES})
foreach(reading "" "-corrected")
  foreach(ball ball-ideal ball-sawtooth)
    add_test(NAME cli.simulate.built.${ball}${reading}
             COMMAND ${CLITEST} simulate-built ${SCENES}/${ball}${reading}.json +impact:scalar-law
                     -impact:lcp-lemke-normal -impact:lcp-lemke-normal+friction
                     -tangential-unknowns +body:point-1dof -outputs:x,phi,xdot,phidot,impact-log)
  endforeach()
  add_test(NAME cli.simulate.built.slider-ideal${reading}
           COMMAND ${CLITEST} simulate-built ${SCENES}/slider-ideal${reading}.json
                   +impact:lcp-lemke-normal -tangential-unknowns +body:slider-2dof -lcp:6)
  add_test(NAME cli.simulate.built.slider-sawtooth${reading}
           COMMAND ${CLITEST} simulate-built ${SCENES}/slider-sawtooth${reading}.json
                   +impact:lcp-lemke-normal+friction +tangential-unknowns -impact:lcp-lemke-normal)
endforeach()
cli_expect(simulate.unknown_key 2 "bad-scene.json: body.colour: unknown key" simulate
           ${CMAKE_CURRENT_SOURCE_DIR}/data/bad-scene.json)
cli_expect(simulate.bad_set 2 "restitution.normal: value 1.5 is outside the allowed range 0 <= normal < 1"
           simulate ${SCENES}/ball-ideal.json --set restitution.normal=1.5)
cli_expect(simulate.point_pair 2 "contacts.kind: \"pair\" needs body.kind \"slider\"" simulate
           ${SCENES}/ball-ideal.json --set contacts.kind=pair)
cli_expect(simulate.human 0 "impact period \\(2nd half\\): 8.39121743.e-05 s" simulate
           ${SCENES}/ball-ideal-corrected.json)
cli_expect(simulate.persistent 0 "regime: zeno" simulate ${SCENES}/ball-sawtooth-corrected.json
           --set load_N=1e3 --set duration_s=1e-4)
# Issue 34: every scene x 20 extreme settings, short, each within 60 s and 2 GiB, exit 0 with a
# regime or exit 2 with a one-line message (tests/cli/extremes_matrix.py).
add_test(NAME cli.simulate.extremes_matrix
         COMMAND ${ROUGHVIB_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/extremes_matrix.py
                 $<TARGET_FILE:roughvib> ${SCENES} --jobs 2)
set_tests_properties(cli.simulate.extremes_matrix PROPERTIES LABELS "extremes;simulate" TIMEOUT 600)
add_test(NAME cli.convergence.ball_ideal COMMAND ${CLITEST} convergence ${SCENES}/ball-ideal-corrected.json)
cli_expect(convergence.human 0 "exact flight, exact events" convergence ${SCENES}/ball-sawtooth.json
           --repeats 1 --phases 2)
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
cli_expect(io.import_nonuniform 2 "gap.csv: time column, data row 3: time is not uniform.*--resample"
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
# roughvib fit / synth-series (issue 7): contract checks in tests/fit/fit_cli_test.py.
set(FITCLITEST ${ROUGHVIB_PYTHON} ${PROJECT_SOURCE_DIR}/tests/fit/fit_cli_test.py
    $<TARGET_FILE:roughvib> ${PROJECT_SOURCE_DIR})
add_test(NAME cli.schema.series_up_to_date COMMAND ${FITCLITEST} schema series)
add_test(NAME cli.schema.fitspec_up_to_date COMMAND ${FITCLITEST} schema fitspec)
add_test(NAME cli.fit.examples COMMAND ${FITCLITEST} examples)
add_test(NAME cli.fit.sec6_json COMMAND ${FITCLITEST} sec6)
add_test(NAME cli.fit.both_free_json COMMAND ${FITCLITEST} both-free)
add_test(NAME cli.fit.scipy_oracle COMMAND ${FITCLITEST} scipy)
add_test(NAME cli.fit.synth_reproducible COMMAND ${FITCLITEST} synth-reproducible)
add_test(NAME cli.fit.output_file COMMAND ${FITCLITEST} output-file)
add_test(NAME cli.fit.deterministic COMMAND ${FITCLITEST} deterministic)
set(FITDATA ${PROJECT_SOURCE_DIR}/tests/fit/data)
set(SEC6_SLIDER --mass-kg 0.002 --width-m 0.0109 --kl 0.2 --kr 0.25)
cli_expect(fit.human 0 "Identifiability: identifiable, conditional on: eps fixed at 0.1.*xi_deg +free +1.9555009"
           fit ${PROJECT_SOURCE_DIR}/fits/paper-sec6-xi.json)
cli_expect(fit.both_free_human 0 "NOT IDENTIFIABLE.*eps-xi curve of equal fit"
           fit ${PROJECT_SOURCE_DIR}/fits/both-free.json)
cli_expect(fit.flags_only 0 "loss +huber:1.*CONVERGED"
           fit --series ${PROJECT_SOURCE_DIR}/examples/series/synthetic-fig14-load-16ms.csv
           --model eq40 --free xi --fix eps=0.1 --loss huber:1)
cli_expect(fit.flags_prior 0 "eps +prior +0.1"
           fit --series ${PROJECT_SOURCE_DIR}/examples/series/synthetic-fig15-speed-045N.json
           --free xi --prior eps=0.1:0.05)
cli_expect(fit.flag_overrides_spec 0 "eps +fixed +0.2"
           fit ${PROJECT_SOURCE_DIR}/fits/paper-sec6-xi.json --fix eps=0.2)
cli_expect(fit.csv_slider_flags 0 "CONVERGED" fit --series ${FITDATA}/bare.csv ${SEC6_SLIDER}
           --free xi --fix eps=0.1)
cli_expect(fit.peaks_json 0 "peaks-small.json \\(3 points\\)" fit --series ${FITDATA}/peaks-small.json
           ${SEC6_SLIDER} --free xi --fix eps=0.1)
cli_expect(fit.missing_slider 2 "bare.csv: the slider is incomplete. missing: mass_kg \\(--mass-kg\\)"
           fit --series ${FITDATA}/bare.csv --kl 0.2 --kr 0.25 --free xi --fix eps=0.1)
cli_expect(fit.cannot_reach 2 "fit failed: the model cannot reach the data: xi_deg = 45"
           fit --series ${FITDATA}/unreachable.csv ${SEC6_SLIDER} --free xi --fix eps=0.1)
cli_expect(fit.fixed_out_of_bounds 2 "fixed.eps: value 1 is outside the allowed range 0 <= eps < 1"
           fit --series ${FITDATA}/bare.csv ${SEC6_SLIDER} --free xi --fix eps=1)
cli_expect(fit.too_few_points 2 "1 point\\(s\\) cannot determine 2 free parameters"
           fit ${PROJECT_SOURCE_DIR}/fits/paper-sec6-xi.json --free eps)
cli_expect(fit.no_series 2 "no series" fit --free xi --fix eps=0.1)
cli_expect(fit.bad_prior 2 "--prior eps=0.1: \"0.1\" must read A:B"
           fit ${PROJECT_SOURCE_DIR}/fits/paper-sec6-xi.json --prior eps=0.1)
cli_expect(fit.unknown_parameter 2 "\"mu\" is not a fit parameter"
           fit ${PROJECT_SOURCE_DIR}/fits/paper-sec6-xi.json --free mu)
cli_expect(io.import_units_fill 0 "gap +2 +2 +m +um" info ${CMAKE_CURRENT_BINARY_DIR}/io-units.h5)
add_test(NAME cli.io.import_units_fill_setup COMMAND roughvib import ${IO_DATA}/nounit.csv --units um
         -o ${CMAKE_CURRENT_BINARY_DIR}/io-units.h5)
set_tests_properties(cli.io.import_units_fill_setup PROPERTIES FIXTURES_SETUP io_units)
set_tests_properties(cli.io.import_units_fill PROPERTIES FIXTURES_REQUIRED io_units)
# roughvib lcp (Siconos .dat files under tests/sim/data/)
set(LCP_DATA ${PROJECT_SOURCE_DIR}/tests/sim/data)
cli_expect(lcp.human 0 "status: solved after [0-9]+ pivots.*0 +3 +0 +-5.*1 +1 +0 +-1"
           lcp ${LCP_DATA}/lcp-upper2.dat)
cli_expect(lcp.json 0 "\"pivots\": [0-9]+.*\"residual\": 0\\.0.*\"status\": \"solved\".*\"z\": \\[\n *3\\.0,\n *1\\.0\n *\\]"
           lcp ${LCP_DATA}/lcp-upper2.dat --json)
cli_expect(lcp.json_provenance 0 "\"provenance\": \\{.*\"command\": \"lcp\""
           lcp ${LCP_DATA}/lcp-upper2.dat --json)
cli_expect(lcp.ray 0 "\"status\": \"ray\"" lcp ${LCP_DATA}/lcp-ray.dat --json)
cli_expect(lcp.max_pivots 0 "status: max-pivots after 1 pivots" lcp ${LCP_DATA}/lcp-upper2.dat
           --max-pivots 1)
cli_expect(lcp.missing_file 2 "no-such\\.dat: cannot open the LCP file" lcp ${LCP_DATA}/no-such.dat)
cli_expect(lcp.bad_number 2 "lcp-bad-number\\.dat:7: expected a finite number for M\\(1,1\\) \\(entry 4 of 4, column-major\\), found '1\\.5\\.0'"
           lcp ${LCP_DATA}/lcp-bad-number.dat)
cli_expect(lcp.bad_dimensions 2 "lcp-bad-dims\\.dat:4: M is 3 x 2, expected n x n = 3 x 3"
           lcp ${LCP_DATA}/lcp-bad-dims.dat)
cli_expect(lcp.truncated 2 "lcp-truncated\\.dat: unexpected end of file after line 8: expected q\\(1\\)"
           lcp ${LCP_DATA}/lcp-truncated.dat)
cli_expect(lcp.bad_tolerance 2 "tolerance" lcp ${LCP_DATA}/lcp-upper2.dat --tolerance -1)
cli_expect(lcp.lexicographic 0 "\"pivot_rule\": \"lexicographic\".*\"status\": \"solved\""
           lcp ${LCP_DATA}/lcp-upper2.dat --json --pivot-rule lexicographic)
cli_expect(lcp.bad_rule 2 "pivot-rule" lcp ${LCP_DATA}/lcp-upper2.dat --pivot-rule bland)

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
cli_expect(signal.spectrum_bad_output_type 2 "unsupported output type \\(expected SPECTRUM.h5, .hdf5 or .csv\\)"
           spectrum ${SIGNAL_DATA}/constant.csv -o ${CMAKE_CURRENT_BINARY_DIR}/s.txt)
cli_expect(signal.spectrum_segment_too_long 2 "segment_length = 1000 samples is longer than the record \\(64 samples\\)"
           spectrum ${SIGNAL_DATA}/constant.csv --welch 1000 -o ${CMAKE_CURRENT_BINARY_DIR}/s.csv)
cli_expect(signal.spectrum_bad_window 2 "window = \"kaiser\" is not a known window"
           spectrum ${SIGNAL_DATA}/constant.csv --window kaiser -o ${CMAKE_CURRENT_BINARY_DIR}/s.csv)

# HDF5 outputs: run files, spectrum files, streamed Welch, sweeps (hdf5out_test.py, h5py).
set(H5OUT ${ROUGHVIB_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/hdf5out_test.py $<TARGET_FILE:roughvib>)
set(H5OUT_WORK ${CMAKE_CURRENT_BINARY_DIR}/hdf5out)
add_test(NAME cli.simulate.h5_layout
         COMMAND ${H5OUT} simulate-h5 ${SCENES}/slider-sawtooth-corrected.json ${H5OUT_WORK}/simulate)
add_test(NAME cli.simulate.h5_layout_ball
         COMMAND ${H5OUT} simulate-h5 ${SCENES}/ball-sawtooth-corrected.json ${H5OUT_WORK}/simulate-ball)
cli_expect(simulate.bad_output_type 2 "unsupported output type \\(expected RUN.h5, RUN.hdf5 or RUN.csv\\)"
           simulate ${SCENES}/ball-ideal.json -o run.txt)
add_test(NAME cli.spectrum.h5_equals_csv COMMAND ${H5OUT} spectrum-h5 ${H5OUT_WORK}/spectrum)
add_test(NAME cli.spectrum.h5_streamed_bounded_memory COMMAND ${H5OUT} spectrum-stream ${H5OUT_WORK}/stream)
add_test(NAME cli.sweep.mpi_equals_threads
         COMMAND ${H5OUT} sweep-mpi ${CMAKE_CURRENT_SOURCE_DIR}/data/sweep-small.json ${H5OUT_WORK}/sweep)
add_test(NAME cli.sweep.examples_validate
         COMMAND ${H5OUT} schema ${PROJECT_SOURCE_DIR}/data_schema/sweep.schema.json
                 ${PROJECT_SOURCE_DIR}/examples/sweeps/sawtooth-load-speed.json
                 ${CMAKE_CURRENT_SOURCE_DIR}/data/sweep-small.json
                 --invalid ${CMAKE_CURRENT_SOURCE_DIR}/data/sweep-bad-key.json)
cli_expect(sweep.bad_key 2 "sweep-bad-key.json.*axes\\[0\\]\\.valuess.*unknown key"
           sweep ${CMAKE_CURRENT_SOURCE_DIR}/data/sweep-bad-key.json -o ${H5OUT_WORK}/bad.h5)
cli_expect(sweep.bad_value 2 "grid point 1.*load_N.*-2.*--set load_N=-2"
           sweep ${CMAKE_CURRENT_SOURCE_DIR}/data/sweep-bad-value.json -o ${H5OUT_WORK}/bad.h5)
add_test(NAME cli.import.rate_Hz_without_time_base COMMAND ${H5OUT} import-rate ${H5OUT_WORK}/import-rate)
cli_expect(sweep.example 0 "18 grid points of .*slider-sawtooth-corrected.json"
           sweep ${PROJECT_SOURCE_DIR}/examples/sweeps/sawtooth-load-speed.json -o ${H5OUT_WORK}/example-sweep.h5)
# Section 4.4 (issue 6): rough scenes, ensembles, measured profiles.
add_test(NAME cli.ensemble.rough_small COMMAND ${CLITEST} rough-ensemble ${SCENES}/rough-fig11-corrected.json)
add_test(NAME cli.simulate.rough_profiles
         COMMAND ${CLITEST} rough-profile-errors ${SCENES}/rough-fig11-corrected.json
                 ${CMAKE_CURRENT_BINARY_DIR}/rough-profiles)
cli_expect(simulate.rough_needs_profile 2 "a rough counter surface needs contacts.kind \\\"profile\\\""
           simulate ${SCENES}/rough-fig11.json --set contacts.kind=pair)
cli_expect(convergence.rough 0 "fixed step, paper \\(0.1 us, 0.01 um\\)" convergence
           ${SCENES}/rough-fig11-corrected.json --phases 2 --set duration_s=0.002
           --set contacts.profile.points=100 --set contacts.profile.spacing_m=1e-4
           --set surface.profile.points=2000)
foreach(reading "" "-corrected")
  add_test(NAME cli.simulate.built.rough-fig11${reading}
           COMMAND ${CLITEST} rough-built ${SCENES}/rough-fig11${reading}.json)
endforeach()

# The Section 4.4 readings study (README) on a tiny ensemble: every reading runs and prints its row
# and its command (the full study: scripts/section44_readings.py build/bin/roughvib).
add_test(NAME scripts.section44_readings
         COMMAND ${ROUGHVIB_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/section44_readings.py $<TARGET_FILE:roughvib>
                 --realisations 2 --wear-cycles 1)
set_tests_properties(scripts.section44_readings PROPERTIES
                     PASS_REGULAR_EXPRESSION "dropped from rest: `roughvib ensemble"
                     FAIL_REGULAR_EXPRESSION "failed:")

# Issue 17: values a record cannot hold, said as a person would.
cli_expect(import.rate_zero 2 "--rate-Hz: must be > 0, got 0\n" import ${CMAKE_CURRENT_SOURCE_DIR}/data/negative-load.csv
           -o ${CMAKE_CURRENT_BINARY_DIR}/never.h5 --rate-Hz 0)
cli_expect(import.rate_absurd 2 "a rate of 1e-300 Hz. expected a rate between 1e-06 and 1e.12 Hz" import
           ${PROJECT_SOURCE_DIR}/tests/cli/data/no-rate.csv -o ${CMAKE_CURRENT_BINARY_DIR}/never.h5 --rate-Hz 1e-300)
cli_expect(import.load_flag_negative 2 "--load-N: must be > 0, got -1" import
           ${CMAKE_CURRENT_SOURCE_DIR}/data/negative-load.csv -o ${CMAKE_CURRENT_BINARY_DIR}/never.h5 --load-N -1)
cli_expect(import.load_in_file_negative 2 "negative-load.csv:2: load_N = -0.5: must be > 0" import
           ${CMAKE_CURRENT_SOURCE_DIR}/data/negative-load.csv -o ${CMAKE_CURRENT_BINARY_DIR}/never.h5)
cli_expect(import.unknown_unit_warned 0 "unit .furlongs. is not one roughvib knows. its samples are kept as written"
           import ${CMAKE_CURRENT_SOURCE_DIR}/data/furlongs.csv -o ${CMAKE_CURRENT_BINARY_DIR}/furlongs.h5)
cli_expect(simulate.unbounded_duration_refused 2 "is 2e.15 samples per channel, 2.98e.07 GiB for 2 channel.s. .1.49e.08 GiB with the copies made after the run., beyond the 2 GiB memory budget"
           simulate ${SCENES}/ball-ideal.json --set duration_s=1e9 --json)
# Issue 34: at v_s = 1e4 m/s the steady start launches the ball ~2.9 m above 14 um teeth; one
# flight crosses ~1e7 teeth, which made the search's piece guard report a false contact metres
# above the surface (run failed, exit 1). The flight outlasts duration_s (v0 ~ 2.1e3 m/s against
# F/m = 1e5 m/s^2: ~0.04 s), so no impact is the right answer.
cli_expect(simulate.sawtooth_fast_flight 0 "regime: no-impacts"
           simulate ${SCENES}/ball-sawtooth.json --set speed_m_s=1e4)
set_tests_properties(cli.simulate.sawtooth_fast_flight PROPERTIES TIMEOUT 60)
# A damaged value's bytes in a message are escaped: the message stays one line (issue 17).
cli_expect(info.control_bytes_escaped 2 "control-char.csv:4: .*\\\\xc2\\\\x85x" info ${CMAKE_CURRENT_SOURCE_DIR}/data/control-char.csv)

# Issue 34 (items 1, 8): one nesting limit and finite numbers for every JSON input; fit sigmas
# that would overflow the cost refused, Ceres/glog silent (json_limits_test.py).
foreach(check deep overflow sigma)
  add_test(NAME cli.json_limits.${check}
           COMMAND ${ROUGHVIB_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/json_limits_test.py
                   $<TARGET_FILE:roughvib> ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/json-limits-${check} ${check})
endforeach()
