// mapunc: the project's command-line tool. Each subcommand is a file
// tools/cmd_<name>.cpp (in the mapunc_tools library) that registers itself
// with RegisterCommand; this dispatcher picks one by name.
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "common/args.hpp"
#include "tools/command_registry.hpp"

namespace {
void PrintUsage(FILE* out) {
  std::fprintf(out,
               "usage: mapunc <command> [options]   (mapunc <command> --help for details)\n"
               "       every program also takes --version and --log-level debug|info|warn|error\n\n"
               "commands:\n");
  for (const auto& [name, info] : mapunc::tools::Commands())
    std::fprintf(out, "  %-12s %s\n", name.c_str(), info.summary.c_str());
}
}  // namespace

int main(int argc, char** argv) {
  if (argc >= 2 && !std::strcmp(argv[1], "--version")) {
    std::printf("mapunc %s\n", mapunc::Version());
    return 0;
  }
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
    PrintUsage(argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  auto& commands = mapunc::tools::Commands();
  auto it = commands.find(argv[1]);
  if (it == commands.end()) {
    std::fprintf(stderr, "mapunc: error: unknown command '%s'\n", argv[1]);
    PrintUsage(stderr);
    return 2;
  }
  try {
    return it->second.run(argc - 1, argv + 1);
  } catch (const std::exception& e) {
    return mapunc::ReportFailure(std::string("mapunc ") + argv[1], e);
  }
}
