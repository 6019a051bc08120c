# Reports: reproduction of the paper's numbers, simulated spectra; later the campaign report.
add_library(roughvib_report
  sim_spectra.cpp
)
target_include_directories(roughvib_report PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(roughvib_report PUBLIC roughvib_sim roughvib_signal roughvib_model)

# Run files and summaries of `simulate` / `sweep` (data_schema/run.md).
target_sources(roughvib_report PRIVATE run_output.cpp sweep.cpp)
target_link_libraries(roughvib_report PUBLIC roughvib_io)
