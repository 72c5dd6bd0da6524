# Generates the C++ types of every IDL message with fastddsgen at build time, into the build
# tree (never committed). One command handles all files: fastddsgen also regenerates what a
# file #includes, so per-file commands would write the same outputs concurrently. Without
# -typeobject: Fast DDS 2.9 would announce the types' XTypes TypeInformation in discovery, which
# other DDS implementations reject (docs/messages.md, "Interoperability").
set(REACT_IDL_FILES
    common.idl
    formation.idl
    trajectory.idl
    robot_state.idl
    scan.idl
    obstacles.idl
    map.idl
    agent_status.idl)

set(gen_root ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(gen_dir ${gen_root}/react/msg)
set(idl_paths)
set(gen_sources)
set(gen_headers)
foreach(idl ${REACT_IDL_FILES})
  get_filename_component(stem ${idl} NAME_WE)
  list(APPEND idl_paths ${CMAKE_CURRENT_SOURCE_DIR}/${idl})
  foreach(suffix "" PubSubTypes)
    list(APPEND gen_sources ${gen_dir}/${stem}${suffix}.cxx)
    list(APPEND gen_headers ${gen_dir}/${stem}${suffix}.h)
  endforeach()
endforeach()

# The IDL files, for the other DDS implementation's generator (tests/interop).
set(REACT_IDL_PATHS ${idl_paths} PARENT_SCOPE)

add_custom_command(
  OUTPUT ${gen_sources} ${gen_headers}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}
  COMMAND ${FASTDDSGEN} -cs -replace -d ${gen_dir} -I ${CMAKE_CURRENT_SOURCE_DIR}
          ${idl_paths}
  DEPENDS ${idl_paths}
  COMMENT "fastddsgen: generating react::msg types from ${CMAKE_CURRENT_SOURCE_DIR}"
  VERBATIM)

# Generated code is compiled without the project's warning flags (not our code) and its
# headers are SYSTEM includes so they never trip -Werror in project code.
add_library(react_msgs STATIC ${gen_sources} ${gen_headers})
add_library(react::msgs ALIAS react_msgs)
target_include_directories(react_msgs SYSTEM PUBLIC ${gen_root})
target_compile_options(react_msgs PRIVATE -w)
target_link_libraries(react_msgs PUBLIC fastcdr fastrtps)
set_target_properties(react_msgs PROPERTIES POSITION_INDEPENDENT_CODE ON)
