# Continuous contact law of capture.md §3 (eq. 15-23): damping models, closed forms, the exact
# peak of the reduced one-body model and a reference integrator of eq. 16.
grapple_library(grapple_contact
  SOURCES
    src/contact_law.cpp
    src/impact.cpp
)
