// msg:: <-> Cyclone C bindings, field lists from fields.hpp.
#include "convert.hpp"

#include <algorithm>
#include <type_traits>

namespace grapple::bus::cyclone {
namespace {

// Leaves. Scalars of the same type copy; enums travel as octet (idl/grapple.idl).
template <class T>
  requires std::is_arithmetic_v<T>
void put(T& x, const T& m) { x = m; }
template <class T>
  requires std::is_arithmetic_v<T>
void get(T& m, const T& x) { m = x; }

template <class E>
  requires std::is_enum_v<E>
void put(std::uint8_t& x, const E& m) { x = static_cast<std::uint8_t>(m); }
template <class E>
  requires std::is_enum_v<E>
void get(E& m, const std::uint8_t& x) { m = static_cast<E>(x); }

template <std::size_t N>
void put(double (&x)[N], const std::array<double, N>& m) { std::copy(m.begin(), m.end(), x); }
template <std::size_t N>
void get(std::array<double, N>& m, const double (&x)[N]) { std::copy(x, x + N, m.begin()); }

void put(char*& x, const std::string& m) { x = const_cast<char*>(m.c_str()); }
void get(std::string& m, char* const& x) {
  if (x == nullptr) m.clear(); else m.assign(x);
}

void put(dds_sequence_double& x, const std::vector<double>& m) {
  x._maximum = x._length = static_cast<std::uint32_t>(m.size());
  x._buffer = const_cast<double*>(m.data());
  x._release = false;
}
void get(std::vector<double>& m, const dds_sequence_double& x) {
  m.assign(x._buffer, x._buffer + x._length);
}
void put(dds_sequence_octet& x, const std::vector<std::uint8_t>& m) {
  x._maximum = x._length = static_cast<std::uint32_t>(m.size());
  x._buffer = const_cast<std::uint8_t*>(m.data());
  x._release = false;
}
void get(std::vector<std::uint8_t>& m, const dds_sequence_octet& x) {
  m.assign(x._buffer, x._buffer + x._length);
}

}  // namespace

#define GRAPPLE_PUT(f) put(x.f, m.f);
#define GRAPPLE_GET(f) get(m.f, x.f);
#define GRAPPLE_CYCLONE_DEFINE(M, X)                                                \
  void put(grapple_idl_##X& x, const msg::M& m) { GRAPPLE_FIELDS_##M(GRAPPLE_PUT) } \
  void get(msg::M& m, const grapple_idl_##X& x) { GRAPPLE_FIELDS_##M(GRAPPLE_GET) }
GRAPPLE_FOR_EACH_STRUCT(GRAPPLE_CYCLONE_DEFINE)

}  // namespace grapple::bus::cyclone
