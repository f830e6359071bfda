grapple_executable(grapple-bus-demo SOURCES main.cpp DEPS grapple_bus CLI11::CLI11 fmt::fmt)
