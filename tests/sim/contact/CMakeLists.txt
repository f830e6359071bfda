grapple_test(grapple_contact_test
  SOURCES
    contact_law_test.cpp
    impact_test.cpp
  DEPS grapple_contact
)
