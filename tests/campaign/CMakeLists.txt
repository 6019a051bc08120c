# Campaign analysis (issue 8): `roughvib analyze` / `synth` as users run them.
set(ROUGHVIB_PYTHON /usr/bin/python3)
set(CLITEST ${ROUGHVIB_PYTHON} ${PROJECT_SOURCE_DIR}/tests/cli/clitest.py $<TARGET_FILE:roughvib>)
set(CAMPAIGN_TEST ${ROUGHVIB_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/campaign_test.py $<TARGET_FILE:roughvib>
    ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/test-artifacts/campaign)
foreach(check kappa cache chromium synth rough rough_failure chromium_rough peaks_agree user_csv structural leading_fit
      mixed_units mains mains60 short_record unit_mistake)
  add_test(NAME cli.campaign.${check} COMMAND ${CAMPAIGN_TEST} ${check})
endforeach()
set_tests_properties(cli.campaign.kappa PROPERTIES FIXTURES_SETUP campaign_report)
set_tests_properties(cli.campaign.chromium PROPERTIES FIXTURES_REQUIRED campaign_report)
set_tests_properties(cli.campaign.rough PROPERTIES FIXTURES_SETUP campaign_rough_report)
set_tests_properties(cli.campaign.chromium_rough PROPERTIES FIXTURES_REQUIRED campaign_rough_report)
add_test(NAME cli.schema.campaign_up_to_date
         COMMAND ${CLITEST} schema ${PROJECT_SOURCE_DIR}/data_schema/campaign.schema.json campaign)
set(CAMPAIGN_BAD ${CMAKE_CURRENT_SOURCE_DIR}/data)
function(campaign_expect name regex dir)
  add_test(NAME cli.campaign.${name} COMMAND ${CLITEST} expect 2 ${regex} --
           analyze ${CAMPAIGN_BAD}/${dir} -o ${CMAKE_CURRENT_BINARY_DIR}/never-${name})
endfunction()
campaign_expect(bad_key "bad-key/campaign.json: slider.mass: unknown key" bad-key)
campaign_expect(bad_value "bad-value/campaign.json: recordings\\[0\\].load_N: value -0.45 .*outside" bad-value)
campaign_expect(missing_file "missing-file/campaign.json: recordings\\[0\\].file: \"nope.h5\": no such file" missing-file)
campaign_expect(conflict "recordings\\[0\\] \\(../../../io/data/run.csv\\): load_N = 0.5 N in the manifest contradicts load_N = 0.45 N in the recording's metadata" conflict)
campaign_expect(no_load "recordings\\[0\\] \\(../../../io/data/nounit.csv\\): load_N \\[N\\] is given neither in the manifest nor in the recording's metadata" no-load)
campaign_expect(fit_series "fit-series/campaign.json: fit.series: not allowed in a campaign" fit-series)
campaign_expect(rough_not_rough "rough-not-rough/campaign.json: simulate.rough.scene: .*slider-sawtooth-corrected.json\" is not a rough scene" rough-not-rough)
campaign_expect(rough_missing_scene "rough-missing-scene/campaign.json: simulate.rough.scene: \"no-such-scene.json\": no such file" rough-missing-scene)
campaign_expect(bad_fit "fixed.eps: value 1.5 is outside the allowed range 0 <= eps < 1" bad-fit)
cli_expect(campaign.not_a_campaign 2 "not a campaign: no campaign.json in this folder" analyze ${CAMPAIGN_BAD})

# A lab's own recordings (issue 27): examples/campaign-lab (accelerometer, MAT structs with the
# tach first and CSV with a tach column, mains, a structural mode) and two small campaigns synth
# writes (velocity in mm/s, displacement in um) analysed end to end against synth's truth.json.
foreach(variant acceleration velocity displacement)
  add_test(NAME cli.campaign.lab_${variant}
           COMMAND ${ROUGHVIB_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/lab_test.py $<TARGET_FILE:roughvib>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/test-artifacts/campaign-lab ${variant})
endforeach()

# The README's "Analyse your own recordings" section run as written (its campaign.json, header
# keys, command and h5py snippet) on CSV recordings made with numpy.
add_test(NAME readme.own_data
         COMMAND ${ROUGHVIB_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/readme_own_data_test.py $<TARGET_FILE:roughvib>
                 ${PROJECT_SOURCE_DIR}/README.md ${CMAKE_CURRENT_BINARY_DIR}/readme-own-data)

# The campaign library's own C++ tests: the leading-fit rule, the result descriptions (each
# output's fields once), the cache entry read back, BuildOutputs on a hand-made campaign, and
# `roughvib synth` with the manifest writer (what synth writes, the campaign parser reads back).
roughvib_gtest(campaign_tests analysis_test.cpp results_test.cpp outputs_test.cpp synth_test.cpp
               checks_test.cpp lines_scale_test.cpp)
target_link_libraries(campaign_tests PRIVATE roughvib_campaign)

# Recordings outside the campaign folder (issue 34): refused unless "allow_outside" or
# --allow-outside, with the message pinned (data_schema/campaign.md).
add_test(NAME cli.campaign.outside
         COMMAND ${ROUGHVIB_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/outside_test.py $<TARGET_FILE:roughvib>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/outside)
