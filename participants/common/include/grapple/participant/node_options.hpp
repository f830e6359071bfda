// The options every participant takes from the common flags (cli.hpp addCommonFlags,
// --strict-writers): each participant's NodeOptions derives from this and adds its own, with
// its own default for wait_s. Header only.
#pragma once

#include <string>
#include <utility>

#include "grapple/bus/bus.hpp"

namespace grapple::participant {

struct CommonOptions {
  std::string scenario;
  bus::Vendor vendor = bus::Vendor::kCycloneDds;
  int domain = 0;
  std::string run_id;
  bus::NetworkOptions net;  // --iface / --peers
  bus::SecurityOptions security;  // --secure DIR (the identity: the participant's name)
  // Take inputs only from writers whose participant announces the expected role in this run
  // (participant/one_writer.hpp; grapple-launch sets it). false: the first writer binds. The
  // logger records every writer of its run and ignores it.
  bool strict_writers = false;
  double realtime = 0.0;  // 0: lockstep; X > 0: paced at X times wall clock
  double wait_s = 10.0;   // the participant's longest wall wait (each NodeOptions says for what)

  // The bus options of this participant, announced under `name`.
  bus::ParticipantOptions participantOptions(std::string name) const {
    return {.vendor = vendor, .domain = domain, .run_id = run_id, .name = std::move(name), .net = net, .starts = {},
            .security = security};
  }
};

}  // namespace grapple::participant
