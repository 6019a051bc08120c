# Reports: reproduction of the paper's numbers, simulated spectra; later the campaign report.
add_library(roughvib_report
  sim_spectra.cpp
)
target_include_directories(roughvib_report PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(roughvib_report PUBLIC roughvib_sim roughvib_signal roughvib_model)

# Section 4.4's ensembles: realisations x wear cycles on threads, averaged spectra (Fig. 11).
find_package(Threads REQUIRED)
target_sources(roughvib_report PRIVATE rough_ensemble.cpp)
target_link_libraries(roughvib_report PUBLIC Threads::Threads)
