// transport_intruder: a participant that is not one of the run's processes
// and tries to command a valve: it publishes full-thrust commands for one
// agent into that agent's cloud partition of a run, for a while, and says
// whether any reader ever matched (docs/security.md, tests/e2e/secure_test.py).
//
//   transport_intruder --vendor V --domain D --run RUN --cloud CLOUD --agent I
//                      --agents N --seconds S [--names-key FILE]
//                      [--identity-ca F --certificate F --private-key F
//                       --permissions-ca F --governance F --permissions F]
//
// With --names-key it uses the run's opaque names (the worst case: it stole
// the key too); with the six files it joins with DDS Security.
// Prints one JSON line: {"published": n, "max_matched_readers": m} (its own
// participant has no reader, so m counts the run's), or, when the vendor
// refuses its writer, {"refused": "why"} with exit code 3. Exit 2: usage.

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <map>
#include <stdexcept>
#include <string>
#include <thread>

#include "opaque_names.hpp"
#include "smcpc/transport/factory.hpp"

namespace {

using namespace smcpc;

std::string read_key(const std::string& path) {
  std::ifstream in(path);
  std::string key((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  while (!key.empty() && (key.back() == '\n' || key.back() == '\r')) key.pop_back();
  if (key.empty()) throw std::invalid_argument("no key in " + path);
  return key;
}

int usage(const char* why) {
  std::fprintf(stderr, "transport_intruder: %s (see the comment at the top of intruder.cpp)\n",
               why);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::map<std::string, std::string> a;
  for (int i = 1; i + 1 < argc; i += 2) a[argv[i]] = argv[i + 1];
  for (const char* k :
       {"--vendor", "--domain", "--run", "--cloud", "--agent", "--agents", "--seconds"}) {
    if (!a.count(k)) return usage((std::string("missing ") + k).c_str());
  }
  transport::DdsOptions o;
  o.domain_id = std::stoi(a["--domain"]);
  o.run = a["--run"];
  const auto agents = static_cast<std::size_t>(std::stoul(a["--agents"]));
  const auto agent = static_cast<std::uint32_t>(std::stoul(a["--agent"]));
  const std::string partition = "smcpc/cloud/" + a["--cloud"];
  auto& route = o.routes[bus::index(bus::Topic::command)];
  route.partition_of_agent.assign(agents, partition);
  route.writes = {partition};
  o.writes = {};
  o.writes[bus::index(bus::Topic::command)] = true;
  if (a.count("--names-key")) service::OpaqueNames(read_key(a["--names-key"])).apply(o);
  if (a.count("--permissions")) {
    o.security =
        transport::SecurityFiles{a["--identity-ca"],    a["--certificate"], a["--private-key"],
                                 a["--permissions-ca"], a["--governance"],  a["--permissions"]};
  }
  std::unique_ptr<transport::DdsBus> bus;
  try {
    bus = transport::make_dds_bus(a["--vendor"], o);
  } catch (const std::exception& e) {
    std::string why = e.what();
    for (auto& c : why) c = c == '"' ? '\'' : c;
    std::printf("{\"refused\": \"%s\"}\n", why.c_str());
    return 3;
  }
  const auto end = std::chrono::steady_clock::now() +
                   std::chrono::milliseconds(static_cast<long>(std::stod(a["--seconds"]) * 1000));
  long published = 0;
  int matched = 0;
  // Bounded: it stops by itself after --seconds.
  for (bus::Step k = 0; std::chrono::steady_clock::now() < end; ++k) {
    bus::CommandSample c{agent, k % 1000, std::vector<double>(9, 1.0)};
    bus->publish(c);
    ++published;
    matched = std::max(matched, bus->matched_readers(bus::Topic::command));
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::printf("{\"published\": %ld, \"max_matched_readers\": %d}\n", published, matched);
  return 0;
}
