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
