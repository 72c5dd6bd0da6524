add_subdirectory(core)
add_subdirectory(log)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/config/CMakeLists.txt) # TEMP until config lands
  add_subdirectory(config)
endif()
add_subdirectory(dds)
