#include "tools/command_registry.hpp"

namespace mapunc::tools {

std::map<std::string, CommandInfo>& Commands() {
  // A function-local static: the commands' RegisterCommand objects run during
  // static initialisation, in no particular order between files.
  static std::map<std::string, CommandInfo> commands;
  return commands;
}

}  // namespace mapunc::tools
