# Round trip of a small sample over the bus, per vendor pair (run_roundtrip.sh runs all four
# and Cyclone's ddsperf ping/pong beside them).
grapple_benchmark(grapple-bus-roundtrip SOURCES roundtrip.cpp DEPS grapple_bus CLI11::CLI11 fmt::fmt)
