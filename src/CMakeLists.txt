# One library per folder; dependencies point one way:
#   cli -> report -> fit/sim/signal -> model/io
add_subdirectory(model)
add_subdirectory(io)
add_subdirectory(sim)
add_subdirectory(cli)
