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
