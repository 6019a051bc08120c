# One library per folder; dependencies point one way (a folder uses only those listed after it):
#   cli -> report -> campaign -> study -> fit, sim, signal -> io -> model -> common
add_subdirectory(common)
add_subdirectory(model)
add_subdirectory(io)
add_subdirectory(sim)
add_subdirectory(signal)
add_subdirectory(fit)
add_subdirectory(study)
add_subdirectory(campaign)
add_subdirectory(report)
add_subdirectory(cli)
