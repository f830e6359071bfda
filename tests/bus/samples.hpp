// Deterministic test samples: makeSample<T>(i, n) fills every field of T with a value that
// depends on i and on the field's position, every sequence with n elements and strings with
// about n characters, so both processes of a test build the same expected sample and a
// dropped, swapped or truncated field shows up as an inequality.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "grapple/bus/messages.hpp"

namespace grapple::bus::testing {

template <class T>
T makeSample(std::uint64_t i, std::size_t n);

// The index a sample was made from (its header.seq).
template <class T>
std::uint64_t sampleIndex(const T& s) { return s.header.seq; }

}  // namespace grapple::bus::testing
