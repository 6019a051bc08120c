# Writers of outputs: the campaign's summary.json, series.csv, peaks.csv, results.h5 and
# report.html; the run file of `simulate`; the sweep result file.
add_library(roughvib_report
  campaign_outputs.cpp
  html_report.cpp
  results_h5.cpp
  results_doc.cpp
  run_file.cpp
  sweep_file.cpp
  internal/display_unit.cpp
  internal/h5_table.cpp
  internal/html_text.cpp
  internal/svg_plot.cpp
)
target_include_directories(roughvib_report PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(roughvib_report PUBLIC roughvib_campaign roughvib_study roughvib_io)
roughvib_unity(roughvib_report 4)  # top-level CMakeLists.txt says why
