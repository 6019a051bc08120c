add_library(roughvib_cli
  app.cpp
  fft_wisdom.cpp
  progress.cpp
  lcp.cpp
  output.cpp
  read_flags.cpp
  predict.cpp
  reproduce.cpp
  schema.cpp
  simulate.cpp
  convergence.cpp
  info.cpp
  import.cpp
  validate.cpp
  export.cpp
  fit.cpp
  spectrum.cpp
  peaks.cpp
  analyze.cpp
  synth.cpp
  ensemble.cpp
)
target_include_directories(roughvib_cli PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(roughvib_cli PUBLIC roughvib_report roughvib_campaign roughvib_study roughvib_fit roughvib_sim roughvib_signal roughvib_io roughvib_model roughvib_common
                      CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(roughvib main.cpp)
target_link_libraries(roughvib PRIVATE roughvib_cli)

# `roughvib sweep`: threads on one machine; OpenMPI ranks under mpirun (optional at build time:
# without MPI the sweep runs on threads only).
target_sources(roughvib_cli PRIVATE sweep.cpp)
enable_language(C)  # FindMPI probes the C wrapper (mpicc)
find_package(MPI COMPONENTS C)
if(MPI_C_FOUND)
  # The C API only: OpenMPI's mpi.h would pull in the deprecated C++ bindings (libmpi_cxx).
  target_compile_definitions(roughvib_cli PRIVATE ROUGHVIB_HAVE_MPI OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
  target_link_libraries(roughvib_cli PRIVATE MPI::MPI_C)
endif()
