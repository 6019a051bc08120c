# Studies that run the simulator many times: simulated spectra over sawtooth phases (Fig. 6),
# rough-surface ensembles with Eq. (39) wear (Fig. 11), parameter sweeps, convergence studies (error against run time), the run summary of `simulate`.
add_library(roughvib_study
  run_summary.cpp
  sim_spectra.cpp
  rough_ensemble.cpp
  sweep.cpp
  convergence.cpp
  rough_convergence.cpp
)
target_include_directories(roughvib_study PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(roughvib_study PUBLIC roughvib_sim roughvib_signal roughvib_io roughvib_common
                      PRIVATE Eigen3::Eigen)
roughvib_unity(roughvib_study 4)  # top-level CMakeLists.txt says why
