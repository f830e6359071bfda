# Shared test helpers first, then tests mirror sources (style.md 10): tests/<component>/ for each
# component folder.
add_subdirectory(support)
foreach(dir IN LISTS GRAPPLE_COMPONENTS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
