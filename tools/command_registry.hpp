// `mapunc <command> ...` subcommands register themselves here, so each
// command lives in its own file (tools/cmd_*.cpp) and the dispatcher in
// tools/mapunc_main.cpp never changes when one is added.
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

std::map<std::string, CommandInfo>& Commands();

struct RegisterCommand {
  RegisterCommand(const std::string& name, const std::string& summary, CommandFn fn) {
    Commands()[name] = CommandInfo{summary, std::move(fn)};
  }
};

}  // namespace mapunc::tools
