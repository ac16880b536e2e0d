// lbde: reference 2D lattice Boltzmann - discrete element solver. Entry point.
#include <cstdio>
#include <exception>

#include "app/cli_args.hpp"
#include "app/commands.hpp"

int main(int argc, char** argv) {
  using namespace lbde::app;
  CliArgs args;
  try {
    args = parse_cli(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lbde: error: %s (lbde --help: usage)\n", e.what());  // one line; usage with --help only
    return kBadInput;
  }
  try {
    if (args.command == "help") {
      std::fputs(usage(), stdout);
      return kOk;
    }
    if (args.command == "run") return cmd_run(args);
    if (args.command == "info") return cmd_info(args);
    return cmd_keys(args);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lbde: error: %s\n", e.what());
    return kFailure;
  }
}
