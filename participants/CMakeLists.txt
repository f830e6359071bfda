# One thin main per participant (style.md 3), the launcher, the in-process mission and the
# offline analysis CLI.
foreach(dir common mission_log bus_demo plant capture_planner detumbler controller logger launch in_process analyze campaign replay)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
