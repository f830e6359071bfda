// The network a participant uses (bus.hpp resolveNetwork) and what it announces in discovery
// (bus.hpp Announcement). Vendor-neutral: each backend turns a Network into its own config.
#include <arpa/inet.h>
#include <ifaddrs.h>
#include <net/if.h>
#include <netdb.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <memory>

#include <fmt/format.h>

#include "backend.hpp"

#ifndef GRAPPLE_VERSION
#define GRAPPLE_VERSION "unknown"
#endif

namespace grapple::bus {
namespace {

struct IfAddr {
  std::string name;
  std::string address;
  bool loopback = false;
  bool up = false;
};

// This host's IPv4 interfaces (one row per address).
std::vector<IfAddr> interfaces() {
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) throw BusError("listing this host's network interfaces failed (getifaddrs)");
  std::unique_ptr<ifaddrs, void (*)(ifaddrs*)> guard(list, freeifaddrs);
  std::vector<IfAddr> out;
  for (const ifaddrs* a = list; a != nullptr; a = a->ifa_next) {
    if (a->ifa_addr == nullptr || a->ifa_addr->sa_family != AF_INET) continue;
    char text[INET_ADDRSTRLEN] = {};
    inet_ntop(AF_INET, &reinterpret_cast<const sockaddr_in*>(a->ifa_addr)->sin_addr, text, sizeof text);
    out.push_back({a->ifa_name, text, (a->ifa_flags & IFF_LOOPBACK) != 0, (a->ifa_flags & IFF_UP) != 0});
  }
  return out;
}

std::string describe(const std::vector<IfAddr>& ifs) {
  std::string s;
  for (const IfAddr& i : ifs) s += fmt::format("{}{} {}{}", s.empty() ? "" : ", ", i.name, i.address, i.up ? "" : " (down)");
  return s.empty() ? "none with IPv4" : s;
}

bool isIpv4(const std::string& text) {
  in_addr a{};
  return inet_pton(AF_INET, text.c_str(), &a) == 1;
}

// HOST (a name or a dotted address) -> its first IPv4 address; BusError naming it.
std::string resolveHost(const std::string& host, std::string_view what) {
  if (isIpv4(host)) return host;
  addrinfo hints{};
  hints.ai_family = AF_INET;
  addrinfo* res = nullptr;
  const int rc = getaddrinfo(host.c_str(), nullptr, &hints, &res);
  if (rc != 0 || res == nullptr) {
    throw BusError(fmt::format("{} '{}' does not resolve to an IPv4 address: {}", what, host, gai_strerror(rc)));
  }
  char text[INET_ADDRSTRLEN] = {};
  inet_ntop(AF_INET, &reinterpret_cast<const sockaddr_in*>(res->ai_addr)->sin_addr, text, sizeof text);
  freeaddrinfo(res);
  return text;
}

std::string envOr(const std::string& value, const char* var) {
  if (!value.empty()) return value;
  const char* env = std::getenv(var);
  return env != nullptr ? std::string(env) : std::string();
}

std::string hostName() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

}  // namespace

std::vector<std::string> splitList(std::string_view text) {
  std::vector<std::string> out;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t comma = text.find(',', pos);
    std::string item(text.substr(pos, comma == std::string_view::npos ? std::string_view::npos : comma - pos));
    item.erase(0, item.find_first_not_of(" \t"));
    item.erase(item.find_last_not_of(" \t") + 1);
    if (!item.empty()) out.push_back(std::move(item));
    if (comma == std::string_view::npos) break;
    pos = comma + 1;
  }
  return out;
}

Network resolveNetwork(const ParticipantOptions& options) {
  const bool iface_from_env = options.net.iface.empty() && std::getenv("GRAPPLE_DDS_IFACE") != nullptr;
  const std::string iface = envOr(options.net.iface, "GRAPPLE_DDS_IFACE");
  const bool peers_from_env = options.net.peers.empty() && std::getenv("GRAPPLE_DDS_PEERS") != nullptr;
  const std::vector<std::string> peers =
      options.net.peers.empty() ? splitList(envOr("", "GRAPPLE_DDS_PEERS")) : options.net.peers;
  const std::string iface_what = iface_from_env ? "GRAPPLE_DDS_IFACE" : "interface";
  Network net;
  if (iface.empty()) {
    net.interface_name = "lo";
    net.address = "127.0.0.1";
  } else {
    const std::vector<IfAddr> ifs = interfaces();
    const bool by_address = isIpv4(iface);
    const auto it = std::find_if(ifs.begin(), ifs.end(),
                                 [&](const IfAddr& i) { return by_address ? i.address == iface : i.name == iface; });
    if (it == ifs.end()) {
      throw BusError(fmt::format("{} '{}': this host has no {} (its IPv4 interfaces: {})", iface_what, iface,
                                 by_address ? "interface with that address" : "IPv4 interface of that name",
                                 describe(ifs)));
    }
    if (!it->up) throw BusError(fmt::format("{} '{}' ({} {}) is down", iface_what, iface, it->name, it->address));
    net.loopback = it->loopback;
    net.interface_name = it->name;
    net.address = it->address;
  }
  if (net.loopback) {
    if (!peers.empty()) {
      throw BusError(fmt::format("peer '{}'{}: peers on other hosts need a network interface, not loopback "
                                 "(give --iface NAME|ADDRESS or GRAPPLE_DDS_IFACE)",
                                 peers.front(), peers_from_env ? " (from GRAPPLE_DDS_PEERS)" : ""));
    }
    net.peer_addresses = {net.address};
    return net;
  }
  if (peers.empty()) {
    net.multicast = true;
    return net;
  }
  net.peer_addresses.push_back(net.address);
  for (const std::string& p : peers) {
    const std::string a = resolveHost(p, peers_from_env ? "GRAPPLE_DDS_PEERS host" : "peer");
    if (a.rfind("127.", 0) == 0) {
      throw BusError(fmt::format("peer '{}' is a loopback address ({}): give the host's address on interface {}", p,
                                 a, net.interface_name));
    }
    if (std::find(net.peer_addresses.begin(), net.peer_addresses.end(), a) == net.peer_addresses.end())
      net.peer_addresses.push_back(a);
  }
  return net;
}

std::string_view grappleVersion() { return GRAPPLE_VERSION; }

std::string encodeAnnouncement(const Announcement& a) {
  // ';' and '=' cannot occur in names, vendors, run ids or versions; a host name has neither.
  std::string starts;
  for (const std::string& s : a.starts) starts += (starts.empty() ? "" : "+") + s;
  return fmt::format("grapple/1;name={};vendor={};host={};pid={};version={};run={}{}", a.name, a.vendor, a.host,
                     a.pid, a.version, a.run_id, a.starts.empty() ? "" : ";starts=" + starts);
}

std::optional<Announcement> decodeAnnouncement(std::string_view data) {
  constexpr std::string_view kTag = "grapple/1;";
  if (data.substr(0, kTag.size()) != kTag) return std::nullopt;
  Announcement a;
  data.remove_prefix(kTag.size());
  while (!data.empty()) {
    const std::size_t semi = data.find(';');
    const std::string_view item = data.substr(0, semi);
    const std::size_t eq = item.find('=');
    if (eq != std::string_view::npos) {
      const std::string_view key = item.substr(0, eq);
      const std::string value(item.substr(eq + 1));
      if (key == "name") a.name = value;
      else if (key == "vendor") a.vendor = value;
      else if (key == "host") a.host = value;
      else if (key == "version") a.version = value;
      else if (key == "run") a.run_id = value;
      else if (key == "starts") {
        std::size_t pos = 0;
        while (pos <= value.size()) {
          const std::size_t plus = value.find('+', pos);
          if (plus != pos) a.starts.push_back(value.substr(pos, plus == std::string::npos ? std::string::npos : plus - pos));
          if (plus == std::string::npos) break;
          pos = plus + 1;
        }
      }
      else if (key == "pid") std::from_chars(value.data(), value.data() + value.size(), a.pid);
    }
    if (semi == std::string_view::npos) break;
    data.remove_prefix(semi + 1);
  }
  return a;
}

Announcement selfAnnouncement(const ParticipantOptions& options) {
  return {options.name,     std::string(vendorName(options.vendor)), hostName(), static_cast<long>(getpid()),
          std::string(grappleVersion()), options.run_id, options.starts};
}

}  // namespace grapple::bus
