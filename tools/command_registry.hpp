// `mapunc <command> ...` subcommands register themselves here, so each
// command lives in its own file (tools/cmd_*.cpp) and the dispatcher in
// tools/mapunc_main.cpp never changes when one is added. Tests call a
// command in-process through Commands().
#pragma once

#include <functional>
#include <map>
#include <string>

namespace mapunc::tools {

using CommandFn = std::function<int(int argc, char** argv)>;  // argv[0] is the command name

struct CommandInfo {
  std::string summary;
  CommandFn run;
};

/// Every registered command by name (tools/command_registry.cpp).
std::map<std::string, CommandInfo>& Commands();

struct RegisterCommand {
  RegisterCommand(const std::string& name, const std::string& summary, CommandFn fn) {
    Commands()[name] = CommandInfo{summary, std::move(fn)};
  }
};

}  // namespace mapunc::tools
