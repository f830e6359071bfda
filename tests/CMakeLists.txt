# Tests mirror sources (style.md 10): tests/<component>/ for each component folder.
foreach(dir IN LISTS GRAPPLE_COMPONENTS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
