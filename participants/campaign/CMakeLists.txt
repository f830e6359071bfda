# grapple-campaign: Monte Carlo campaigns (issue 17, docs/campaigns.md). The library reads
# campaign files, draws each run's values, writes dispersed scenarios, judges the pass bounds and
# keeps the results in SQLite; the main runs the pool (each run grapple-analyze mission or
# grapple-launch, as its own process).
grapple_library(grapple_campaign
  SOURCES campaign.cpp store.cpp report.cpp
  PUBLIC_DEPS nlohmann_json::nlohmann_json SQLite::SQLite3
  PRIVATE_DEPS grapple_scenario grapple_mission grapple_gnuplot yaml-cpp fmt::fmt)
target_include_directories(grapple_campaign PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
grapple_executable(grapple-campaign SOURCES main.cpp DEPS grapple_campaign grapple_process grapple_scenario grapple_number_flags CLI11::CLI11 fmt::fmt)
# It runs these per run.
add_dependencies(grapple-campaign grapple-analyze grapple-launch)
