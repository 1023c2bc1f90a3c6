// smcpc: the command-line interface (simulate, launch, explain).

#include <spdlog/spdlog.h>

#include <cstring>
#include <exception>
#include <iostream>

#include "commands.hpp"

namespace {

void usage(std::ostream& out) {
  out << "usage: smcpc <command> [options]\n\n"
         "commands:\n"
         "  simulate CONFIG --out DIR [--set key=value]... [--allow-unstable]\n"
         "      run the scenario in one process (in-process bus, lockstep) and write\n"
         "      DIR/trajectory.csv and DIR/summary.json\n"
         "  launch CONFIG [--out DIR] [--vendor V] [--set key=value]... [--host H]\n"
         "      run the scenario as separate processes over DDS (plant, gateways, one\n"
         "      cloud-node daemon per cloud, recorder) and write DIR/trajectory.csv,\n"
         "      DIR/summary.json and DIR/logs/\n"
         "  explain CONFIG [--set key=value]... [--json] [--matrices]\n"
         "      show the resolved delays, gains, observer and the stability verdict\n\n"
         "exit codes: 0 success, 1 run failed or refused, 2 usage or configuration error\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0) {
    usage(argc < 2 ? std::cerr : std::cout);
    return argc < 2 ? 2 : 0;
  }
  spdlog::set_pattern("[%Y-%m-%d %H:%M:%S.%e] [%n] [%l] %v");
  try {
    if (std::strcmp(argv[1], "simulate") == 0) return smcpc::cli::run_simulate(argc, argv);
    if (std::strcmp(argv[1], "explain") == 0) return smcpc::cli::run_explain(argc, argv);
    if (std::strcmp(argv[1], "launch") == 0) return smcpc::cli::run_launch(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "smcpc: error: " << e.what() << '\n';
    return 1;
  }
  std::cerr << "smcpc: unknown command '" << argv[1] << "'\n\n";
  usage(std::cerr);
  return 2;
}
