# Pure algorithm libraries first, then the adapters that connect them to the outside.
add_subdirectory(core)
add_subdirectory(log)
add_subdirectory(formation)
add_subdirectory(trajectory)
add_subdirectory(planning)
add_subdirectory(assignment)
add_subdirectory(config)
add_subdirectory(dds)
