// grapple's vendor-neutral typed publish/subscribe API (style.md 5: a narrow bus with a
// written contract, after rmw.h). Vendor types never appear here; both backends (Fast DDS C++
// API, Cyclone DDS C API) are compiled into every binary and chosen at run time.
//
// Contract, per call: [blocks?] [allocates?] [thread-safety]. "Thread-compatible" means one
// object must not be used from two threads at once; distinct objects may.
// Every vendor failure surfaces as BusError (one error type at the boundary, style.md 6).
//
// Transport defaults (work on loopback for every vendor pair, ~25 participants per host; on
// another interface see ParticipantOptions::iface/peers and docs/distributed.md):
//  * Cyclone: dds_create_domain with generated XML: interface lo, unicast peers 127.0.0.1 on the
//    SPDP ports of participant indices 0..kMaxParticipantIndex, MaxAutoParticipantIndex raised,
//    ExplicitlyPublishQosSetToDefault. Set CYCLONEDDS_URI to replace all of it with your own
//    config (then the domain is created from that file and nothing of ours applies).
//  * Fast DDS: UDPv4 only (no SHM, no data sharing), whitelisted to 127.0.0.1, initial peers
//    127.0.0.1 on the same SPDP ports. Set FASTRTPS_DEFAULT_PROFILES_FILE to replace it: the
//    participant then starts from that file's default participant profile (name set by us).
//    Plan/event writers publish asynchronously through a flow controller (64 KiB/ms) so
//    multi-MB samples reach Cyclone readers; state/command writers send synchronously (low
//    latency) and must stay below ~64 KB per sample towards Cyclone readers (tests/bus checks
//    2,000-element sequences there, 100,000 on plans and events).
//  * Both: a participant lease of kParticipantLeaseS (announced every second), not the vendors'
//    10 s (Cyclone) / 20 s (Fast DDS): a participant that dies (SIGKILL, a lost host) leaves its
//    peers' matches within that time, so a reliable keep-all writer to a dead reader blocks at
//    most that long (below the 10 s write bound) and a restarted participant takes its place.
//  Entity QoS (reliability, durability, history, resource limits, ...) is always ours: it is the
//  contract of the topic table, and both sides must agree.
#pragma once

#include <bit>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "grapple/bus/messages.hpp"
#include "grapple/bus/topics.hpp"

namespace grapple::bus {

class BusError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Vendor { kCycloneDds, kFastDds };

// Highest participant index (per host and domain) the default loopback discovery reaches.
inline constexpr int kMaxParticipantIndex = 31;
// How long the peers of a participant that stops announcing itself (it died) keep it [s]. Also
// how long a participant may pause (SIGSTOP, a debugger, starved) before its peers drop its
// matches and what it had in flight: 5 s (announced every second) rides out a few lost
// announcements on a real network and keeps a dead reader's block of a keep-all writer below
// the 10 s write bound.
inline constexpr int kParticipantLeaseS = 5;

// Throws the BusError of Writer/Reader::requireMatch (out of line so the message is one place).
[[noreturn]] void throwNoMatch(const std::string& endpoint, std::string_view peer_kind, int wanted,
                               int matched, std::chrono::milliseconds timeout);

// Longest run id (bytes).
inline constexpr std::size_t kMaxRunIdLength = 128;
// A run id is a DDS partition name, and a partition name with '*', '?' or '[' is a pattern
// that matches other runs' partitions ('*' joins every run on the domain). Valid: "" (the
// default partition) or 1..kMaxRunIdLength of letters, digits, '.', '_' and '-'.
// runIdProblem: "" for a valid id, else "run id '...': ..." naming the first bad character
// (for command-line validators); checkRunId throws that as BusError. Participant::open checks it.
std::string runIdProblem(std::string_view run_id);
void checkRunId(std::string_view run_id);

// "cyclonedds" | "fastdds". Throws BusError naming the bad value and listing the valid ones.
Vendor parseVendor(std::string_view name);
std::string_view vendorName(Vendor v);
// GRAPPLE_DDS if set (validated by parseVendor), else cyclonedds.
Vendor defaultVendor();

// The network (docs/distributed.md). iface: an interface name ("eth0") or one of this host's
// IPv4 addresses; "" = $GRAPPLE_DDS_IFACE, else loopback. peers: host names or IPv4 addresses
// whose participants discovery reaches by unicast (this host's own address is always one);
// {} = $GRAPPLE_DDS_PEERS (comma-separated), else multicast discovery on a non-loopback
// interface. Peers need a non-loopback interface.
struct NetworkOptions {
  std::string iface;
  std::vector<std::string> peers;
};

// DDS Security (docs/security.md): both vendors' builtin plugins (PKI-DH authentication,
// Access-Permissions access control, AES-GCM-GMAC cryptography) loaded from the files
// scripts/make-security.sh writes into `dir`:
//   dir/ca.pem (identity and permissions CA), dir/governance.p7s,
//   dir/<identity>/cert.pem, key.pem, permissions.p7s.
// dir "" = unsecured. A secured participant meets only participants the CA authenticated, and
// creates a writer/reader only where its permissions allow (else BusError at creation or, on
// the remote side, no match). Security applies also over a user's CYCLONEDDS_URI /
// FASTRTPS_DEFAULT_PROFILES_FILE (its settings replace the file's security ones).
struct SecurityOptions {
  std::string dir;
  std::string identity;  // "" = ParticipantOptions::name
};
// "" when `dir` holds the files every identity shares (ca.pem, governance.p7s), else a message
// naming the missing or unreadable one (for command-line validators). [allocates]
std::string securityDirProblem(std::string_view dir);
struct ParticipantOptions;
// Throws the BusError Participant::open(options) would throw for its security files (a missing
// file, identity or plugin library named), before anything is created. [allocates]
void checkSecurity(const ParticipantOptions& options);

struct ParticipantOptions {
  Vendor vendor = Vendor::kCycloneDds;
  int domain = 0;              // DDS domain id, 0..232
  std::string run_id;          // DDS partition for every writer/reader ("" = default partition)
  std::string name;            // participant name, e.g. "plant"; appears in discovery
  NetworkOptions net;
  // A launcher's participant: the participants it starts, announced (Announcement::starts) so
  // launchers on other hosts know who runs where before anything starts.
  std::vector<std::string> starts;
  SecurityOptions security;  // --secure DIR (and --identity NAME where a program takes it)
};

// The network of a participant, resolved (interface and peers looked up on this host).
struct Network {
  bool loopback = true;
  std::string interface_name;           // "lo", "eth0", ...
  std::string address;                  // its IPv4 address, dotted
  std::vector<std::string> peer_addresses;  // dotted IPv4, this host's first, no duplicates
  bool multicast = false;               // discovery by multicast (no peers on a real interface)
};
// Resolves options.net (or the GRAPPLE_DDS_IFACE / GRAPPLE_DDS_PEERS
// environment) on this host. Throws BusError naming the interface (listing this host's) or the
// peer that does not resolve. [allocates] [thread-safe]
Network resolveNetwork(const ParticipantOptions& options);
// Splits "a,b,c" (empty items dropped).
std::vector<std::string> splitList(std::string_view text);

// The vendor configuration Participant::open generates for `options` (Cyclone: the domain XML;
// Fast DDS: the XML profile it loads), as a user would adapt it and pass it back through
// CYCLONEDDS_URI / FASTRTPS_DEFAULT_PROFILES_FILE; when that variable is already set, a line
// saying the user's file applies. With options.security, the security settings too (Cyclone:
// a <Security> element; Fast DDS: a propertiesPolicy), which apply even over a user's file.
// Throws BusError like resolveNetwork, and like Participant::open for missing security files.
// [allocates]
std::string ddsConfig(const ParticipantOptions& options);

// What every grapple participant announces in discovery (its participant USER_DATA): who it is
// and where it runs, so a launcher on another host can wait for it and a refusal can name it.
struct Announcement {
  std::string name;     // "plant", "controller", ...
  std::string vendor;   // "cyclonedds" | "fastdds"
  std::string host;     // gethostname()
  long pid = 0;
  std::string version;  // grapple's version
  std::string run_id;
  std::vector<std::string> starts;  // a launcher's: the participants it starts
};
// "grapple/1;name=plant;vendor=...;host=...;pid=...;version=...;run=...[;starts=a+b]" and back (nullopt
// for user data that is not a grapple announcement).
std::string encodeAnnouncement(const Announcement& a);
std::optional<Announcement> decodeAnnouncement(std::string_view data);
// The announcement of a participant opened with `options` in this process.
Announcement selfAnnouncement(const ParticipantOptions& options);
// grapple's version (CMake project version).
std::string_view grappleVersion();

// A participant seen in discovery.
struct ParticipantInfo {
  std::string guid;    // hex GUID prefix
  std::string vendor;  // from the GUID
  std::string name;    // entity name, "" when discovery lacks it
  std::optional<Announcement> announcement;  // a grapple participant's
};

// QoS as seen on the wire, for discovery / `grapple-monitor info`.
struct QosSummary {
  bool reliable = false;
  bool transient_local = false;
  int history_depth = 0;  // -1 = keep-all; 0 = unknown (only Cyclone writers/readers announce
                          // HISTORY in discovery; Fast DDS endpoints always report 0)
  std::vector<std::string> partitions;
};

struct EndpointInfo {
  std::string topic;
  std::string type_name;
  bool is_writer = false;
  std::string vendor;            // "cyclonedds", "fastdds", or "unknown (0xVVVV)" from the GUID
  std::string participant_guid;  // hex GUID prefix of the owning participant
  std::string participant_name;  // when discovery carries it, else ""
  std::string participant_host;  // from the owner's announcement, else ""
  QosSummary qos;
};

struct TopicInfo {
  std::string name;
  std::string type_name;
  int writers = 0;
  int readers = 0;
  std::vector<EndpointInfo> endpoints;
};

template <class T>
class Writer {
 public:
  virtual ~Writer() = default;
  // Publishes one sample. [blocks: only while the keep-all history is full (1000 samples not yet
  // acknowledged by every reader, or a reader holding 100000), at most 10 s, then BusError]
  // [allocates: vendor serialization buffers] [thread-compatible]
  virtual void write(const T& sample) = 0;
  // Waits until at least `count` readers match. [blocks up to timeout] [no alloc]
  // Returns false on time-out (callers turn that into a clear error).
  // Caveat (DDS, both vendors): this says the WRITER matched the reader; the reader may match
  // the writer a little later and misses volatile samples written in between (seen Fast DDS ->
  // Cyclone). Before the first volatile sample that matters, the reader side should
  // waitForMatch too and signal it (e.g. lockstep: the consumer answers, the producer waits).
  virtual bool waitForMatch(int count, std::chrono::milliseconds timeout) = 0;
  virtual int matchedReaders() const = 0;
  // Waits until every matched reliable reader acknowledged every sample written so far
  // (before closing a writer whose last samples matter). [blocks up to timeout] [no alloc]
  // Returns false on time-out, or when a matched reader left before acknowledging.
  virtual bool waitForAcknowledgments(std::chrono::milliseconds timeout) = 0;
  // "writer grapple/robot_state (cyclonedds, domain 3, partition 'run-7')". [allocates]
  virtual std::string describe() const = 0;
  // waitForMatch, and on time-out a BusError naming the topic, vendor, domain, partition,
  // the wait and the count seen. [blocks up to timeout] [thread-compatible]
  void requireMatch(int count, std::chrono::milliseconds timeout) {
    if (!waitForMatch(count, timeout)) throwNoMatch(describe(), "reader", count, matchedReaders(), timeout);
  }

  // The header of this writer's next sample: step and time as given, writer_id the
  // participant's name (ParticipantOptions::name), seq this writer's count of stamps from 0.
  // The bus stamps, so every sample of a writer has a seq one above the last and a reader's loss
  // accounting (the logger's seq_gaps) holds by construction. A sample sent again as it was
  // (the plant's re-sent step 0) is written again without a new stamp and keeps its seq.
  // Nested headers (a step_state's robot and target) are stamped by the writer of their own
  // topic, whether or not it writes them. [allocates: the id string] [thread-compatible]
  void stamp(msg::Header& header, std::uint64_t step, double sim_time_s) { stamper_.stamp(header, step, sim_time_s); }
  // stamp(sample.header, step, sim_time_s), then write(sample).
  void publish(T& sample, std::uint64_t step, double sim_time_s) {
    stamp(sample.header, step, sim_time_s);
    write(sample);
  }
  const std::string& writerId() const { return stamper_.writer_id; }
  // The stamper itself, for code that fills samples without knowing the bus (the plant core).
  msg::HeaderStamper& stamper() { return stamper_; }

 private:
  friend class Participant;
  msg::HeaderStamper stamper_;
};

// What every Reader<T> has regardless of T; WaitSet::attach takes readers by this face.
class ReaderBase {
 public:
  virtual ~ReaderBase() = default;
  // Waits until at least `count` writers match. [blocks up to timeout] [no alloc]
  virtual bool waitForMatch(int count, std::chrono::milliseconds timeout) = 0;
  virtual int matchedWriters() const = 0;
  virtual std::string describe() const = 0;  // as Writer::describe
  // As Writer::requireMatch, counting matched writers.
  void requireMatch(int count, std::chrono::milliseconds timeout) {
    if (!waitForMatch(count, timeout)) throwNoMatch(describe(), "writer", count, matchedWriters(), timeout);
  }
};

template <class T>
class Reader : public ReaderBase {
 public:
  // Takes the oldest unread sample into `out`. [blocks up to timeout; 0 = poll]
  // [allocates: in `out` only when a sequence or string must grow; the vendors allocate
  // internally per received sample] [thread-compatible]
  // Returns false on time-out.
  virtual bool take(T& out, std::chrono::nanoseconds timeout) = 0;
  // Convenience around take().
  std::optional<T> take(std::chrono::nanoseconds timeout) {
    T out;
    if (take(out, timeout)) return out;
    return std::nullopt;
  }
  // Which DDS writer sent the sample the last successful take() returned: an id, non-zero,
  // the same for every sample of one writer and different for two writers seen by this reader
  // (Cyclone: the publication instance handle; Fast DDS: a 64-bit hash of the writer's GUID).
  // 0 before the first take. Unlike header.writer_id (plain data, anyone can write any name),
  // this is what the middleware says. [no block] [no alloc]
  virtual std::uint64_t lastWriter() const = 0;
  // The participant that owns the writer of the last sample taken: its hex GUID prefix, as in
  // ParticipantInfo::guid (so its Announcement can be looked up); "" before the first take or
  // when the middleware no longer knows the writer. [no block] [allocates]
  virtual std::string lastWriterParticipant() const = 0;
};

// Which readers of a WaitSet have a sample to take: bit i is the reader attach() numbered i.
// A plain value (no allocation), cheap to copy.
class ReadySet {
 public:
  constexpr ReadySet() = default;
  constexpr explicit ReadySet(std::uint64_t bits) : bits_(bits) {}
  constexpr bool contains(int index) const {
    return index >= 0 && index < 64 && ((bits_ >> index) & 1u) != 0;
  }
  constexpr bool empty() const { return bits_ == 0; }
  constexpr int count() const { return std::popcount(bits_); }
  constexpr std::uint64_t bits() const { return bits_; }
  constexpr ReadySet& insert(int index) {
    bits_ |= std::uint64_t{1} << index;
    return *this;
  }
  friend constexpr bool operator==(ReadySet, ReadySet) = default;

 private:
  std::uint64_t bits_ = 0;
};

// Waits on several readers of one participant at once, with the vendor's own wait primitive
// (Cyclone: dds_waitset + one read condition per reader; Fast DDS: dds::WaitSet + one
// ReadCondition per reader): no timer, no sleep, no poll; the time-out is a deadline only.
// Level-triggered: a reader is in the ready set while it holds a sample that take() would
// return, and leaves it once take() has drained it. So a reader that is not taken from stays
// ready and wait() returns at once: take what wait() reports before waiting again. A pure
// instance-state change (a writer left, no sample) never makes a reader ready; wait() drops it
// from the reader's queue itself.
// One vendor per wait-set: readers of the participant that created it (or of another
// participant of the same vendor); a reader of the other vendor is refused (BusError).
// Readers must outlive the wait-set.
// Typical step loop (a participant needing robot_state and target_state of one step):
//   auto ws = participant->createWaitSet();
//   const int rs_i = ws->attach(*robot), ts_i = ws->attach(*target);
//   bool have_rs = false, have_ts = false;
//   while (!(have_rs && have_ts)) {
//     const ReadySet r = ws->waitUntil(deadline);
//     if (r.empty()) throw ...;  // deadline passed
//     if (r.contains(rs_i) && !have_rs) have_rs = robot->take(rs, std::chrono::nanoseconds(0));
//     if (r.contains(ts_i) && !have_ts) have_ts = target->take(ts, std::chrono::nanoseconds(0));
//   }
class WaitSet {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr int kMaxReaders = 64;

  virtual ~WaitSet() = default;
  // Adds `reader`; returns its index in ReadySet (0, 1, ... in attach order).
  // [no block] [allocates] [thread-compatible; not during wait()]
  // Throws BusError for a reader of another vendor, one already attached, or more than
  // kMaxReaders.
  virtual int attach(ReaderBase& reader) = 0;
  // Number of attached readers. [no block] [no alloc]
  virtual int size() const = 0;
  // Blocks until at least one attached reader has a sample to take, or the deadline passes;
  // returns the readers that have one (empty on time-out; at once when one is already ready).
  // [blocks up to the deadline; a deadline in the past = poll] [no alloc]
  // [thread-compatible: one wait() at a time, and no take() on an attached reader from
  // another thread during it]
  virtual ReadySet waitUntil(Clock::time_point deadline) = 0;
  ReadySet wait(std::chrono::nanoseconds timeout) { return waitUntil(Clock::now() + timeout); }
};

class Participant {
 public:
  virtual ~Participant() = default;
  // [blocks: vendor start-up, ~ms] [allocates] [thread-safe]. Throws BusError.
  static std::unique_ptr<Participant> open(const ParticipantOptions& options);

  virtual Vendor vendor() const = 0;
  virtual const ParticipantOptions& options() const = 0;

  // Writers/readers on a fixed topic with its QoS profile (topics.hpp) and the run partition.
  // [allocates] [thread-safe]. Throws BusError. Must not outlive the participant.
  template <class T>
  std::unique_ptr<Writer<T>> createWriter(const Topic<T>& topic);
  template <class T>
  std::unique_ptr<Reader<T>> createReader(const Topic<T>& topic);

  // Everything discovery has seen on this domain (all partitions), this participant's own
  // endpoints excluded. [blocks for `settle` so discovery can run] [allocates] [thread-safe]
  virtual std::vector<TopicInfo> discoverTopics(std::chrono::milliseconds settle) = 0;
  // Every participant discovery has seen on this domain (any partition), this one excluded.
  // [blocks for `settle`] [allocates] [thread-safe]
  virtual std::vector<ParticipantInfo> discoverParticipants(std::chrono::milliseconds settle) = 0;

  // An empty wait-set over readers of this participant's vendor. [allocates] [thread-safe]
  // Throws BusError. Must not outlive the participant.
  virtual std::unique_ptr<WaitSet> createWaitSet() = 0;
};

}  // namespace grapple::bus
