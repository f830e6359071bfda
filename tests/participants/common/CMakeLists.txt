# The participants' shared pieces, without a bus: the one-writer rule.
grapple_test(grapple_participant_common_test
  SOURCES one_writer_test.cpp
  DEPS grapple_participant_one_writer)

# The heartbeat on the bus, both vendors.
grapple_test(grapple_participant_heartbeat_test
  SOURCES heartbeat_test.cpp
  DEPS grapple_participant_heartbeat grapple_test_support
  LABELS bus)
