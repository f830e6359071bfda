// Message <-> JSON, generated for every struct from its one field list (grapple/bus/fields.hpp);
// a static_assert checks each list against its struct's member count.
#include "grapple/monitor/json.hpp"

#include <type_traits>

#include "grapple/bus/fields.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace grapple::monitor {
namespace {

using json = Json;

template <class E, std::size_t N>
std::string_view nameOf(E v, const std::array<std::pair<E, std::string_view>, N>& table) {
  for (const auto& [e, n] : table) {
    if (e == v) return n;
  }
  return "UNKNOWN";  // a value outside the enum (corrupt sample): shown, never thrown
}

template <class E, std::size_t N>
E parseName(std::string_view name, const std::array<std::pair<E, std::string_view>, N>& table,
            std::string_view what) {
  std::string valid;
  for (const auto& [e, n] : table) {
    if (n == name) return e;
    valid += valid.empty() ? "" : ", ";
    valid += n;
  }
  throw IntrospectError("unknown " + std::string(what) + " '" + std::string(name) +
                        "' (valid: " + valid + ")");
}

constexpr std::array<std::pair<msg::ClockMode, std::string_view>, 2> kClockModes{{
    {msg::ClockMode::kLockstep, "LOCKSTEP"}, {msg::ClockMode::kRealtime, "REALTIME"}}};
constexpr std::array<std::pair<msg::CommandMode, std::string_view>, 4> kCommandModes{{
    {msg::CommandMode::kTorque, "TORQUE"},
    {msg::CommandMode::kZero, "ZERO"},
    {msg::CommandMode::kSafe, "SAFE"},
    {msg::CommandMode::kEnd, "END"}}};
constexpr std::array<std::pair<msg::TaskMode, std::string_view>, 2> kTaskModes{{
    {msg::TaskMode::kPosition, "POSITION"}, {msg::TaskMode::kPose, "POSE"}}};
// The phase names from their one table (grapple/mission/phase.hpp).
constexpr std::array<std::pair<msg::Phase, std::string_view>, std::size(mission::kPhases)> phaseTable() {
  std::array<std::pair<msg::Phase, std::string_view>, std::size(mission::kPhases)> t{};
  for (std::size_t i = 0; i < t.size(); ++i) t[i] = {mission::kPhases[i], mission::phaseName(mission::kPhases[i])};
  return t;
}
constexpr auto kPhases = phaseTable();

// ---- reading: strict, every error names the key path -------------------------------------

std::string join(std::string_view path, std::string_view key) {
  if (path.empty()) return std::string(key);
  return std::string(path) + "." + std::string(key);
}

[[noreturn]] void fail(const std::string& path, const std::string& expected, const json& got) {
  std::string shown = got.dump();
  if (shown.size() > 80) shown = shown.substr(0, 77) + "...";
  throw IntrospectError((path.empty() ? std::string("<root>") : path) + ": expected " + expected +
                        ", got " + shown);
}

void read(const json& j, double& out, const std::string& path) {
  if (j.is_null()) {  // what dump() writes for a non-finite double
    out = std::numeric_limits<double>::quiet_NaN();
  } else if (j.is_number()) {
    out = j.get<double>();
  } else {
    fail(path, "a number", j);
  }
}

template <class U>
void readUnsigned(const json& j, U& out, const std::string& path) {
  if (!j.is_number_integer() || (j.is_number_integer() && !j.is_number_unsigned() &&
                                 j.get<std::int64_t>() < 0)) {
    fail(path, "a non-negative integer", j);
  }
  const std::uint64_t v = j.get<std::uint64_t>();
  if (v > std::numeric_limits<U>::max()) {
    fail(path, "an integer <= " + std::to_string(std::numeric_limits<U>::max()), j);
  }
  out = static_cast<U>(v);
}

void read(const json& j, std::uint64_t& out, const std::string& path) { readUnsigned(j, out, path); }
void read(const json& j, std::uint32_t& out, const std::string& path) { readUnsigned(j, out, path); }
void read(const json& j, std::uint8_t& out, const std::string& path) { readUnsigned(j, out, path); }

void read(const json& j, bool& out, const std::string& path) {
  if (!j.is_boolean()) fail(path, "true or false", j);
  out = j.get<bool>();
}

void read(const json& j, std::string& out, const std::string& path) {
  if (!j.is_string()) fail(path, "a string", j);
  out = j.get<std::string>();
}

template <std::size_t N>
void read(const json& j, std::array<double, N>& out, const std::string& path) {
  if (!j.is_array() || j.size() != N) fail(path, "an array of " + std::to_string(N) + " numbers", j);
  for (std::size_t i = 0; i < N; ++i) read(j[i], out[i], path + "." + std::to_string(i));
}

template <class E>
void read(const json& j, std::vector<E>& out, const std::string& path) {
  if (!j.is_array()) fail(path, "an array", j);
  out.resize(j.size());
  for (std::size_t i = 0; i < j.size(); ++i) read(j[i], out[i], path + "." + std::to_string(i));
}

template <class E, E (*Parse)(std::string_view)>
void readEnum(const json& j, E& out, const std::string& path) {
  if (!j.is_string()) fail(path, "an enum name (string)", j);
  try {
    out = Parse(j.get_ref<const std::string&>());
  } catch (const IntrospectError& e) {
    throw IntrospectError(path + ": " + e.what());
  }
}
void read(const json& j, msg::ClockMode& out, const std::string& path) {
  readEnum<msg::ClockMode, parseClockMode>(j, out, path);
}
void read(const json& j, msg::CommandMode& out, const std::string& path) {
  readEnum<msg::CommandMode, parseCommandMode>(j, out, path);
}
void read(const json& j, msg::TaskMode& out, const std::string& path) {
  readEnum<msg::TaskMode, parseTaskMode>(j, out, path);
}
void read(const json& j, msg::Phase& out, const std::string& path) {
  readEnum<msg::Phase, parsePhase>(j, out, path);
}

// Nested message structs go through the public fromJson overloads.
template <class T>
auto read(const json& j, T& out, const std::string& path) -> decltype(fromJson(j, out, path)) {
  fromJson(j, out, path);
}

// Reads the keys of one object and rejects missing and extra ones.
class Fields {
 public:
  Fields(const json& j, std::string_view path) : j_(j), path_(path) {
    if (!j.is_object()) fail(path_, "an object", j);
  }
  template <class T>
  Fields& operator()(const char* key, T& out) {
    const auto it = j_.find(key);
    const std::string p = join(path_, key);
    if (it == j_.end()) throw IntrospectError(p + ": missing");
    read(*it, out, p);
    seen_.insert(key);
    return *this;
  }
  // Call last: an unknown key is an error (a newer writer or a typo must not pass silently).
  void done() const {
    for (const auto& [k, v] : j_.items()) {
      if (seen_.count(k) == 0) throw IntrospectError(join(path_, k) + ": unknown key");
    }
  }

 private:
  const json& j_;
  std::string path_;
  std::set<std::string> seen_;
};

// ---- writing ------------------------------------------------------------------------------

json put(double v) { return v; }
json put(std::uint64_t v) { return v; }
json put(std::uint32_t v) { return v; }
json put(bool v) { return v; }
// IDL strings are octets; JSON text is UTF-8. A string that is not valid UTF-8 (a peer's
// malformed sample: tests/bus/payload_fuzz_test.cpp) is shown with each invalid byte as U+FFFD,
// so that every consumer's dump() (the logger's rows, grapple-monitor echo) can print it.
std::string validUtf8(const std::string& v) {
  const auto cont = [&](std::size_t i) { return i < v.size() && (static_cast<unsigned char>(v[i]) & 0xC0) == 0x80; };
  std::string out;
  bool changed = false;
  for (std::size_t i = 0; i < v.size();) {
    const auto c = static_cast<unsigned char>(v[i]);
    std::size_t n = c < 0x80 ? 1 : (c >> 5) == 0x6 && c >= 0xC2 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E && c <= 0xF4 ? 4 : 0;
    for (std::size_t k = 1; k < n; ++k)
      if (!cont(i + k)) n = 0;
    if (n == 3) {  // no overlong forms, no surrogates
      const auto c1 = static_cast<unsigned char>(v[i + 1]);
      if ((c == 0xE0 && c1 < 0xA0) || (c == 0xED && c1 >= 0xA0)) n = 0;
    }
    if (n == 4) {
      const auto c1 = static_cast<unsigned char>(v[i + 1]);
      if ((c == 0xF0 && c1 < 0x90) || (c == 0xF4 && c1 >= 0x90)) n = 0;
    }
    if (n == 0) {
      out += "\xEF\xBF\xBD";
      changed = true;
      ++i;
    } else {
      out.append(v, i, n);
      i += n;
    }
  }
  return changed ? out : v;
}
json put(const std::string& v) { return validUtf8(v); }
template <std::size_t N>
json put(const std::array<double, N>& v) {
  json a = json::array();
  for (double x : v) a.push_back(x);
  return a;
}
json put(const std::vector<double>& v) { return json(v); }
json put(const std::vector<std::uint8_t>& v) {
  json a = json::array();
  for (std::uint8_t x : v) a.push_back(static_cast<unsigned>(x));
  return a;
}
template <class E>
  requires std::is_enum_v<E>
json put(E v) {
  return std::string(toName(v));
}
// Nested message structs go through the public toJson overloads.
template <class T>
auto put(const T& v) -> decltype(toJson(v)) {
  return toJson(v);
}

// The number of members of an aggregate (each initialized from one `Any`): checks that a
// struct and its field list agree, so a field added to messages.hpp alone breaks the build
// here instead of going silently missing from every log.
struct Any {
  template <class T>
  operator T() const;  // declared only: used in unevaluated contexts
};
template <class T, class... A>
constexpr std::size_t memberCount(A... a) {
  if constexpr (requires { T{a..., Any{}}; })
    return memberCount<T>(a..., Any{});
  else
    return sizeof...(A);
}

}  // namespace

std::string_view toName(msg::ClockMode v) { return nameOf(v, kClockModes); }
std::string_view toName(msg::CommandMode v) { return nameOf(v, kCommandModes); }
std::string_view toName(msg::TaskMode v) { return nameOf(v, kTaskModes); }
std::string_view toName(msg::Phase v) { return nameOf(v, kPhases); }
msg::ClockMode parseClockMode(std::string_view n) { return parseName(n, kClockModes, "clock mode"); }
msg::CommandMode parseCommandMode(std::string_view n) {
  return parseName(n, kCommandModes, "command mode");
}
msg::TaskMode parseTaskMode(std::string_view n) { return parseName(n, kTaskModes, "task mode"); }
msg::Phase parsePhase(std::string_view n) { return parseName(n, kPhases, "phase"); }

// ---- every struct from its one field list (grapple/bus/fields.hpp) ---------------------------

#define GRAPPLE_JSON_PUT(f) j[#f] = put(v.f);
#define GRAPPLE_JSON_GET(f) fields(#f, o.f);
#define GRAPPLE_JSON_COUNT(f) +1
#define GRAPPLE_JSON_DEFINE(M, X)                                                                  \
  static_assert(memberCount<msg::M>() == 0 GRAPPLE_FIELDS_##M(GRAPPLE_JSON_COUNT),                  \
                "msg::" #M " and its field list in grapple/bus/fields.hpp differ in member count"); \
  json toJson(const msg::M& v) {                                                                   \
    json j = json::object();                                                                       \
    GRAPPLE_FIELDS_##M(GRAPPLE_JSON_PUT) return j;                                                 \
  }                                                                                                \
  void fromJson(const json& jv, msg::M& o, std::string_view path) {                                \
    Fields fields(jv, path);                                                                       \
    GRAPPLE_FIELDS_##M(GRAPPLE_JSON_GET) fields.done();                                            \
  }
GRAPPLE_FOR_EACH_STRUCT(GRAPPLE_JSON_DEFINE)
#undef GRAPPLE_JSON_DEFINE
#undef GRAPPLE_JSON_COUNT
#undef GRAPPLE_JSON_GET
#undef GRAPPLE_JSON_PUT

#define GRAPPLE_JSON_NAME(f) #f,
#define GRAPPLE_JSON_FIELD_LIST(M, X) \
  if (message_type == "grapple::msg::" #M) return {GRAPPLE_FIELDS_##M(GRAPPLE_JSON_NAME)};
std::vector<std::string_view> fieldNames(std::string_view message_type) {
  GRAPPLE_FOR_EACH_STRUCT(GRAPPLE_JSON_FIELD_LIST)
  throw IntrospectError("no field list for message type '" + std::string(message_type) + "'");
}
#undef GRAPPLE_JSON_FIELD_LIST
#undef GRAPPLE_JSON_NAME

}  // namespace grapple::monitor
