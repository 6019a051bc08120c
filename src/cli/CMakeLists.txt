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

# `roughvib sweep`: threads on one machine; OpenMPI ranks under mpirun when built with
# -DROUGHVIB_WITH_MPI=ON (scripts/test.sh sets it; the main job's build does not, so `roughvib`
# links libmpi only when asked). Only sweep.cpp sees mpi.h: switching MPI on recompiles one file.
option(ROUGHVIB_WITH_MPI "Link OpenMPI for `roughvib sweep` under mpirun" OFF)
target_sources(roughvib_cli PRIVATE sweep.cpp)
if(ROUGHVIB_WITH_MPI)
  enable_language(C)  # FindMPI probes the C wrapper (mpicc)
  find_package(MPI COMPONENTS C)
  if(MPI_C_FOUND)
    # The C API only: OpenMPI's mpi.h would pull in the deprecated C++ bindings (libmpi_cxx).
    set_source_files_properties(sweep.cpp PROPERTIES
      COMPILE_DEFINITIONS "ROUGHVIB_HAVE_MPI;OMPI_SKIP_MPICXX=1;MPICH_SKIP_MPICXX=1"
      INCLUDE_DIRECTORIES "${MPI_C_INCLUDE_DIRS}")
    # The libraries, not the MPI::MPI_C target: its include directories would reach every
    # source of roughvib_cli and recompile them all.
    target_link_libraries(roughvib_cli PRIVATE ${MPI_C_LIBRARIES})
    if(MPI_C_LINK_FLAGS)
      target_link_options(roughvib_cli PRIVATE ${MPI_C_LINK_FLAGS})
    endif()
  else()
    message(WARNING "ROUGHVIB_WITH_MPI=ON but no MPI found (Debian: libopenmpi-dev): sweep runs on threads only")
  endif()
endif()
roughvib_unity(roughvib_cli 11 sweep.cpp)  # top-level CMakeLists.txt says why
