if(TARGET grapple-launch)
  grapple_test(grapple_launch_test
    SOURCES launch_test.cpp cpu_placement_test.cpp
    DEPS grapple_launch nlohmann_json::nlohmann_json grapple_test_support
    TIMEOUT 120
    LABELS bus)
  add_dependencies(grapple_launch_test grapple-launch grapple-plant grapple-capture-planner grapple-detumbler)
  if(TARGET grapple-controller AND TARGET grapple-logger)
    grapple_test(grapple_launch_mission_test
      SOURCES launch_mission_test.cpp
      DEPS nlohmann_json::nlohmann_json grapple_test_support
      TIMEOUT 600
      LABELS bus)
    add_dependencies(grapple_launch_mission_test grapple-launch grapple-plant grapple-capture-planner
                     grapple-detumbler grapple-controller grapple-logger grapple-analyze)
    grapple_test(grapple_launch_faults_test
      SOURCES launch_faults_test.cpp
      DEPS nlohmann_json::nlohmann_json grapple_test_support
      TIMEOUT 600
      LABELS bus)
    add_dependencies(grapple_launch_faults_test grapple-launch grapple-plant grapple-capture-planner
                     grapple-detumbler grapple-controller grapple-logger grapple-analyze)
    grapple_test(grapple_launch_force_limit_test
      SOURCES launch_force_limit_test.cpp
      DEPS grapple_capture grapple_scenario nlohmann_json::nlohmann_json grapple_test_support
      TIMEOUT 600
      LABELS bus)
    add_dependencies(grapple_launch_force_limit_test grapple-launch grapple-plant grapple-capture-planner
                     grapple-controller grapple-logger)
    # Two network namespaces as two hosts (root only; skipped otherwise): docs/distributed.md.
    grapple_test(grapple_launch_distributed_test
      SOURCES launch_distributed_test.cpp
      DEPS nlohmann_json::nlohmann_json grapple_test_support
      TIMEOUT 300
      LABELS bus)
    add_dependencies(grapple_launch_distributed_test grapple-launch grapple-plant grapple-capture-planner
                     grapple-detumbler grapple-controller grapple-logger)
    grapple_test(grapple_launch_realtime_test
      SOURCES launch_realtime_test.cpp
      DEPS nlohmann_json::nlohmann_json grapple_test_support
      TIMEOUT 600
      LABELS bus
      SERIAL)
    add_dependencies(grapple_launch_realtime_test grapple-launch grapple-plant grapple-capture-planner
                     grapple-detumbler grapple-controller grapple-logger)
  endif()
endif()

# DDS Security (docs/security.md): secured missions on each vendor, strangers refused, bad input.
if(TARGET grapple-launch AND TARGET grapple-controller AND TARGET grapple-logger AND TARGET grapple-monitor)
  grapple_test(grapple_launch_security_test
    SOURCES launch_security_test.cpp
    DEPS nlohmann_json::nlohmann_json fmt::fmt grapple_test_support
    TIMEOUT 300
    LABELS bus)
  add_dependencies(grapple_launch_security_test grapple-launch grapple-plant grapple-capture-planner
                   grapple-detumbler grapple-controller grapple-logger grapple-analyze grapple-monitor
                   grapple-test-zero-commander)
endif()
