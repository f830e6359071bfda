grapple_executable(grapple-bus-demo SOURCES main.cpp DEPS grapple_bus grapple_number_flags CLI11::CLI11 fmt::fmt)
