// The (writer vendor, reader vendor) parameter of the bus suites that run on every vendor pair.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "grapple/bus/bus.hpp"

namespace grapple::bus::testing {

struct Pair {
  Vendor writer;
  Vendor reader;
};

// "CycloneToFastDds" etc., for INSTANTIATE_TEST_SUITE_P.
inline std::string pairName(const ::testing::TestParamInfo<Pair>& info) {
  const auto n = [](Vendor v) { return v == Vendor::kFastDds ? std::string("FastDds") : std::string("Cyclone"); };
  return n(info.param.writer) + "To" + n(info.param.reader);
}

}  // namespace grapple::bus::testing
