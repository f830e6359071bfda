// msg:: <-> Fast DDS C++ bindings, field lists from fields.hpp.
#include "convert.hpp"

#include <type_traits>

namespace grapple::bus::fastdds {
namespace {

// Leaves: same C++ type on both sides (scalars, std::array, std::vector, std::string) copy;
// enums travel as octet (idl/grapple.idl).
template <class T>
  requires(!std::is_enum_v<T>)
void put(T& x, const T& m) { x = m; }
template <class T>
  requires(!std::is_enum_v<T>)
void get(T& m, const T& x) { m = x; }

template <class E>
  requires std::is_enum_v<E>
void put(std::uint8_t& x, const E& m) { x = static_cast<std::uint8_t>(m); }
template <class E>
  requires std::is_enum_v<E>
void get(E& m, const std::uint8_t& x) { m = static_cast<E>(x); }

}  // namespace

#define GRAPPLE_PUT(f) put(x.f(), m.f);
#define GRAPPLE_GET(f) get(m.f, x.f());
#define GRAPPLE_FASTDDS_DEFINE(M, X)                                                 \
  void put(grapple::idl::X& x, const msg::M& m) { GRAPPLE_FIELDS_##M(GRAPPLE_PUT) } \
  void get(msg::M& m, const grapple::idl::X& x) { GRAPPLE_FIELDS_##M(GRAPPLE_GET) }
GRAPPLE_FOR_EACH_STRUCT(GRAPPLE_FASTDDS_DEFINE)

}  // namespace grapple::bus::fastdds
