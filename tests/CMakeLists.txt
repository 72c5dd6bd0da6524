add_subdirectory(support)
add_subdirectory(core)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/config/CMakeLists.txt) # TEMP until config lands
  add_subdirectory(config)
endif()
add_subdirectory(dds)
