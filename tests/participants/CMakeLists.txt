# Tests of the participants that live in participants/ (the plant's, planner's and detumbler's
# node tests sit beside their libraries in tests/sim and tests/planners).
foreach(dir common controller logger launch analyze campaign replay)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
