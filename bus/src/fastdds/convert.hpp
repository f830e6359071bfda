// msg:: <-> Fast DDS C++ bindings (fastddsgen). Only bus/src/fastdds sees these types.
#pragma once

#include <grapple_idl_fastdds/grapple.h>
#include <grapple_idl_fastdds/grapplePubSubTypes.h>

#include "grapple/bus/fields.hpp"
#include "grapple/bus/messages.hpp"

namespace grapple::bus::fastdds {

// put: copies `m` into the IDL object; get: the reverse. Both reuse the capacity of the
// destination's vectors and strings (allocation only when one must grow).
#define GRAPPLE_FASTDDS_DECLARE(M, X)            \
  void put(grapple::idl::X& x, const msg::M& m); \
  void get(msg::M& m, const grapple::idl::X& x);
GRAPPLE_FOR_EACH_STRUCT(GRAPPLE_FASTDDS_DECLARE)
#undef GRAPPLE_FASTDDS_DECLARE

template <class T>
struct Traits;
#define GRAPPLE_FASTDDS_TRAITS(M)                    \
  template <>                                        \
  struct Traits<msg::M> {                            \
    using Idl = grapple::idl::M;                     \
    using PubSubType = grapple::idl::M##PubSubType;  \
  };
GRAPPLE_FOR_EACH_TOPIC_TYPE(GRAPPLE_FASTDDS_TRAITS)
#undef GRAPPLE_FASTDDS_TRAITS

}  // namespace grapple::bus::fastdds
