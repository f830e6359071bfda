# The message types (messages.hpp, topics.hpp, fields.hpp; header only): what code that fills or
# reads samples without a bus needs (the participants' cores, the in-process mission run).
add_library(grapple_messages INTERFACE)
target_include_directories(grapple_messages INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(grapple_messages INTERFACE grapple_mission_phase)

# grapple_bus: the typed pub/sub API of bus.hpp with both backends compiled in (style.md 5).
# Vendor types stay inside src/ (style.md 4); one file per concern.
grapple_library(grapple_bus
  SOURCES
    src/participant.cpp
    src/network.cpp
    src/security.cpp
    src/cyclone/participant.cpp
    src/cyclone/security.cpp
    src/cyclone/writer_reader.cpp
    src/cyclone/convert.cpp
    src/cyclone/discovery.cpp
    src/cyclone/waitset.cpp
    src/fastdds/participant.cpp
    src/fastdds/security.cpp
    src/fastdds/writer_reader.cpp
    src/fastdds/convert.cpp
    src/fastdds/discovery.cpp
    src/fastdds/waitset.cpp
  PUBLIC_DEPS
    Threads::Threads
    grapple_messages
  PRIVATE_DEPS
    grapple_idl_fastdds
    grapple_idl_cyclone
    fmt::fmt)
# What each participant announces in discovery (bus.hpp Announcement).
set_source_files_properties(src/network.cpp PROPERTIES COMPILE_DEFINITIONS "GRAPPLE_VERSION=\"${PROJECT_VERSION}\"")
# Cyclone's DDS Security plugins: Debian's libddsc0debian puts them outside the library path.
find_path(GRAPPLE_CYCLONE_SECURITY_DIR libdds_security_auth.so
  PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/libddsc0debian /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE} /usr/local/lib
  NO_DEFAULT_PATH)
if(GRAPPLE_CYCLONE_SECURITY_DIR)
  set_source_files_properties(src/cyclone/security.cpp PROPERTIES
    COMPILE_DEFINITIONS "GRAPPLE_CYCLONE_SECURITY_DIR=\"${GRAPPLE_CYCLONE_SECURITY_DIR}\"")
else()
  message(WARNING "Cyclone DDS Security plugins (libdds_security_auth.so) not found: --secure on cyclonedds will "
                  "fail naming the expected path")
endif()
