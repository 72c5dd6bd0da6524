add_subdirectory(bench)
add_subdirectory(experiment)
add_subdirectory(inspect)
