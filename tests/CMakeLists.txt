add_subdirectory(support)
add_subdirectory(core)
add_subdirectory(config)
add_subdirectory(dds)
