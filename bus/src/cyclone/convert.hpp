// msg:: <-> Cyclone C bindings (idlc). Only bus/src/cyclone sees these types.
#pragma once

#include <grapple_idl_cyclone/grapple.h>

#include "grapple/bus/fields.hpp"
#include "grapple/bus/messages.hpp"

namespace grapple::bus::cyclone {

// put: fills the IDL struct so that it BORROWS `m`'s strings and sequence buffers
// (_release = false; no allocation). Valid only while `m` is alive and unchanged.
// get: copies the IDL struct into `m`; vectors and strings grow only when too small.
#define GRAPPLE_CYCLONE_DECLARE(M, X)                        \
  void put(grapple_idl_##X& x, const msg::M& m);             \
  void get(msg::M& m, const grapple_idl_##X& x);
GRAPPLE_FOR_EACH_STRUCT(GRAPPLE_CYCLONE_DECLARE)
#undef GRAPPLE_CYCLONE_DECLARE

template <class T>
struct Traits;
#define GRAPPLE_CYCLONE_TRAITS(M)                                                     \
  template <>                                                                         \
  struct Traits<msg::M> {                                                             \
    using Idl = grapple_idl_##M;                                                      \
    static const dds_topic_descriptor_t* descriptor() { return &grapple_idl_##M##_desc; } \
  };
GRAPPLE_FOR_EACH_TOPIC_TYPE(GRAPPLE_CYCLONE_TRAITS)
#undef GRAPPLE_CYCLONE_TRAITS

}  // namespace grapple::bus::cyclone
