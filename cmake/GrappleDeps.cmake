# Third-party dependencies, all from Debian 12 packages (scripts/setup.sh installs them).
find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(CycloneDDS REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(urdfdom REQUIRED PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/urdfdom/cmake)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)

find_program(FASTDDSGEN_EXECUTABLE fastddsgen REQUIRED)
find_program(IDLC_EXECUTABLE idlc HINTS /usr/bin REQUIRED)

# Bullet, double precision. Debian's BulletConfig.cmake names the single-precision libraries
# and a relative include dir (platform-notes.md), so the imported target is built by hand.
# Mixing precisions corrupts memory silently: BT_USE_DOUBLE_PRECISION travels with the target.
set(_grapple_bullet_libs)
foreach(_lib BulletDynamics BulletCollision LinearMath)
  find_library(GRAPPLE_${_lib}_F64 NAMES ${_lib}-float64 REQUIRED)
  list(APPEND _grapple_bullet_libs ${GRAPPLE_${_lib}_F64})
endforeach()
find_path(GRAPPLE_BULLET_INCLUDE_DIR btBulletDynamicsCommon.h PATH_SUFFIXES bullet REQUIRED)
add_library(grapple_bullet_f64 INTERFACE IMPORTED GLOBAL)
target_include_directories(grapple_bullet_f64 SYSTEM INTERFACE ${GRAPPLE_BULLET_INCLUDE_DIR})
target_compile_definitions(grapple_bullet_f64 INTERFACE BT_USE_DOUBLE_PRECISION)
target_link_libraries(grapple_bullet_f64 INTERFACE ${_grapple_bullet_libs})
add_library(Grapple::Bullet ALIAS grapple_bullet_f64)

# urdfdom's config exposes variables, not targets.
add_library(grapple_urdfdom INTERFACE IMPORTED GLOBAL)
target_include_directories(grapple_urdfdom SYSTEM INTERFACE ${urdfdom_INCLUDE_DIRS})
target_link_libraries(grapple_urdfdom INTERFACE ${urdfdom_LIBRARIES})
add_library(Grapple::urdfdom ALIAS grapple_urdfdom)
