# react_interop_tests: the fleet's topics seen from outside, against real processes: react_inspect
# list, echo and hz against the running multi-process fleet; another DDS implementation (Eclipse
# Cyclone DDS, in C, with the types its idlc generates from idl/) reading and writing them; and a
# Fast DDS application on the same domain that announces its TypeObjects.

# Cyclone DDS's C types of every REACT message, generated from idl/ at build time (never
# committed) and compiled without the project's warnings (not our code).
set(cyclone_dir ${CMAKE_CURRENT_BINARY_DIR}/cyclone)
set(cyclone_sources)
foreach(idl ${REACT_IDL_PATHS})
  get_filename_component(stem ${idl} NAME_WE)
  add_custom_command(
    OUTPUT ${cyclone_dir}/${stem}.c ${cyclone_dir}/${stem}.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${cyclone_dir}
    COMMAND ${CYCLONEDDS_IDLC} -I ${PROJECT_SOURCE_DIR}/idl -o ${cyclone_dir} ${idl}
    DEPENDS ${REACT_IDL_PATHS}
    COMMENT "idlc: generating Cyclone DDS C types from ${idl}"
    VERBATIM)
  list(APPEND cyclone_sources ${cyclone_dir}/${stem}.c)
endforeach()
add_library(react_cyclone_msgs STATIC ${cyclone_sources})
target_include_directories(react_cyclone_msgs SYSTEM PUBLIC ${cyclone_dir})
target_compile_options(react_cyclone_msgs PRIVATE -w)
target_link_libraries(react_cyclone_msgs PUBLIC CycloneDDS::ddsc)

add_executable(react_cyclone_peer cyclone_peer.c)
set_target_properties(react_cyclone_peer PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)
target_compile_options(react_cyclone_peer PRIVATE -Wall -Wextra -Wpedantic
                       $<$<BOOL:${REACT_WERROR}>:-Werror>)
target_link_libraries(react_cyclone_peer PRIVATE react_cyclone_msgs m)

# Somebody else's Fast DDS application: foreign.idl with fastddsgen -typeobject.
set(foreign_dir ${CMAKE_CURRENT_BINARY_DIR}/fastdds)
set(foreign_idl ${CMAKE_CURRENT_SOURCE_DIR}/foreign.idl)
set(foreign_sources ${foreign_dir}/foreign.cxx ${foreign_dir}/foreignPubSubTypes.cxx
                    ${foreign_dir}/foreignTypeObject.cxx)
add_custom_command(
  OUTPUT ${foreign_sources}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${foreign_dir}
  COMMAND ${FASTDDSGEN} -typeobject -cs -replace -d ${foreign_dir} ${foreign_idl}
  DEPENDS ${foreign_idl}
  COMMENT "fastddsgen: generating the foreign type of the TypeObject peer"
  VERBATIM)
add_library(react_foreign_msgs STATIC ${foreign_sources})
target_include_directories(react_foreign_msgs SYSTEM PUBLIC ${foreign_dir})
target_compile_options(react_foreign_msgs PRIVATE -w)
target_link_libraries(react_foreign_msgs PUBLIC fastcdr fastrtps)
react_executable(react_fastdds_typeobject_peer SOURCES fastdds_typeobject_peer.cpp
                 DEPS react_foreign_msgs)

react_test(react_interop_tests
  SOURCES interop_test.cpp
  DEPS react_system_run react_dds_test_support nlohmann_json::nlohmann_json
  LABELS "interop;multiprocess"
  RESOURCE_LOCK dds_domain)
target_compile_definitions(
  react_interop_tests
  PRIVATE REACT_INSPECT="$<TARGET_FILE:react_inspect>"
          REACT_CYCLONE_PEER="$<TARGET_FILE:react_cyclone_peer>"
          REACT_TYPEOBJECT_PEER="$<TARGET_FILE:react_fastdds_typeobject_peer>")
add_dependencies(react_interop_tests react_inspect react_cyclone_peer
                 react_fastdds_typeobject_peer)
