# Bindings of idl/grapple.idl, generated at build time (nothing generated is committed):
#   grapple_idl_fastdds  fastddsgen -> C++ (grapple_idl_fastdds/grapple.h, grapplePubSubTypes.h)
#   grapple_idl_cyclone  idlc -x final -> C, compiled as C (it uses _Alignof)
# Both live under one include root so a backend names its vendor's header explicitly and the
# two `grapple.h` never meet in one translation unit.
set(_idl ${CMAKE_CURRENT_SOURCE_DIR}/grapple.idl)
set(_gen ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(_fast ${_gen}/grapple_idl_fastdds)
set(_cyc ${_gen}/grapple_idl_cyclone)

add_custom_command(
  OUTPUT ${_fast}/grapple.h ${_fast}/grapple.cxx ${_fast}/grapplePubSubTypes.h ${_fast}/grapplePubSubTypes.cxx
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_fast}
  COMMAND ${FASTDDSGEN_EXECUTABLE} -replace -d ${_fast} ${_idl}
  DEPENDS ${_idl}
  COMMENT "fastddsgen grapple.idl"
  VERBATIM)
add_library(grapple_idl_fastdds STATIC ${_fast}/grapple.cxx ${_fast}/grapplePubSubTypes.cxx)
target_include_directories(grapple_idl_fastdds SYSTEM PUBLIC ${_gen})
target_link_libraries(grapple_idl_fastdds PUBLIC fastrtps fastcdr)

add_custom_command(
  OUTPUT ${_cyc}/grapple.h ${_cyc}/grapple.c
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_cyc}
  COMMAND ${IDLC_EXECUTABLE} -x final -o ${_cyc} ${_idl}
  DEPENDS ${_idl}
  COMMENT "idlc -x final grapple.idl"
  VERBATIM)
add_library(grapple_idl_cyclone STATIC ${_cyc}/grapple.c)
set_source_files_properties(${_cyc}/grapple.c PROPERTIES LANGUAGE C)
target_include_directories(grapple_idl_cyclone SYSTEM PUBLIC ${_gen})
target_link_libraries(grapple_idl_cyclone PUBLIC CycloneDDS::ddsc)
