#include "app/cli_args.hpp"

#include <stdexcept>

namespace lbde::app {

const char* usage() {
  return "usage: lbde run SCENE.toml --out DIR [--set key=value]... [--unset key]... [--threads N] [--quiet] [--resume]\n"
         "         --resume  continue from DIR/checkpoint.bin (output.checkpoint_every / _minutes, or the\n"
         "                   checkpoint a SIGINT/SIGTERM wrote) with the same scene; outputs end bitwise\n"
         "                   as an uninterrupted run's\n"
         "       lbde info SCENE.toml [--set key=value]...\n"
         "       lbde keys            (the scene key reference, Markdown)\n"
         "exit status: 0 ok, 1 failure, 2 bad input, 3 diverged, 4 interrupted (SIGINT/SIGTERM)\n";
}

CliArgs parse_cli(int argc, char** argv) {
  CliArgs a;
  if (argc < 2) throw std::invalid_argument("no command given");
  a.command = argv[1];
  if (a.command == "-h" || a.command == "--help" || a.command == "help") {
    a.command = "help";
    return a;
  }
  if (a.command != "run" && a.command != "info" && a.command != "keys")
    throw std::invalid_argument("unknown command '" + a.command + "'");
  for (int i = 2; i < argc; ++i) {
    const std::string s = argv[i];
    auto value = [&](const char* opt) -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(std::string(opt) + " needs a value");
      return argv[++i];
    };
    if (s == "--set") {
      a.overrides.push_back(value("--set"));
    } else if (s.rfind("--set=", 0) == 0) {
      a.overrides.push_back(s.substr(6));
    } else if (s == "--unset") {
      a.unsets.push_back(value("--unset"));
    } else if (s == "--out") {
      a.out = value("--out");
    } else if (s == "--threads") {
      const std::string v = value("--threads");
      try {
        a.threads = std::stoi(v);
      } catch (...) {
        throw std::invalid_argument("--threads expects a whole number, got '" + v + "'");
      }
      if (a.threads < 0) throw std::invalid_argument("--threads must be >= 0 (got " + v + ")");
    } else if (s == "--resume") {
      a.resume = true;
    } else if (s == "--quiet" || s == "-q") {
      a.quiet = true;
    } else if (!s.empty() && s[0] == '-') {
      throw std::invalid_argument("unknown option '" + s + "'");
    } else if (a.scene.empty()) {
      a.scene = s;
    } else {
      throw std::invalid_argument("unexpected argument '" + s + "'");
    }
  }
  if (a.command != "keys" && a.scene.empty()) throw std::invalid_argument("no scene file given");
  if (a.command == "run" && a.out.empty()) throw std::invalid_argument("run needs --out DIR");
  if (a.resume && a.command != "run") throw std::invalid_argument("--resume is an option of run");
  return a;
}

}  // namespace lbde::app
