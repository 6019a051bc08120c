# Reports: reproduction of the paper's numbers, simulated spectra; later the campaign report.
add_library(roughvib_report
  sim_spectra.cpp
)
target_include_directories(roughvib_report PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(roughvib_report PUBLIC roughvib_sim roughvib_signal roughvib_model)

# Run files and summaries of `simulate` / `sweep` (data_schema/run.md).
target_sources(roughvib_report PRIVATE run_output.cpp sweep.cpp)
target_link_libraries(roughvib_report PUBLIC roughvib_io)
# Campaign analysis (issue 8): manifest, synthetic campaigns, the pipeline, results.h5, report.html.
find_package(ZLIB REQUIRED)
enable_language(C)
find_package(HDF5 REQUIRED COMPONENTS C)
target_sources(roughvib_report PRIVATE campaign.cpp synth_campaign.cpp campaign_analysis.cpp results_h5.cpp html_report.cpp)
target_include_directories(roughvib_report PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(roughvib_report PRIVATE ${HDF5_DEFINITIONS})
target_link_libraries(roughvib_report PUBLIC roughvib_fit roughvib_io PRIVATE ZLIB::ZLIB ${HDF5_C_LIBRARIES})
# Section 4.4's ensembles: realisations x wear cycles on threads, averaged spectra (Fig. 11).
find_package(Threads REQUIRED)
target_sources(roughvib_report PRIVATE rough_ensemble.cpp)
target_link_libraries(roughvib_report PUBLIC Threads::Threads)
