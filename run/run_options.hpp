// The settings of one `mapunc run`, as tools/cmd_run.cpp parses them from
// the command line (which holds the defaults); every piece of the run reads
// them from here.
#pragma once

#include <string>
#include <vector>

#include "dds/topic_naming.hpp"

namespace mapunc::run {

struct RunOptions {
  std::string drive;                // dataroot of the drive (absolute)
  std::string version;              // its table version ("" until resolved)
  std::string out;                  // RUN_DIR: recording, logs, configs as used, summary
  std::string config_dir;           // the services' configs (<repo>/configs)
  std::string bin_dir;              // the service executables
  std::string self;                 // this `mapunc` executable, for subcommands
  std::vector<std::string> scenes;  // replay only these (empty: all)
  double rate{};                    // replay speed (0: flat out)
  bool lockstep{};
  int domain_id{};
  double startup_timeout_s{}, stop_timeout_s{};
  double max_duration_s{};  // 0: the whole drive
  bool figures{}, ablation{};
  std::string security_dir;   // DDS Security identities ("" : unsecured)
  dds::TopicNaming naming{};  // topic/type names of every participant of the run
};

}  // namespace mapunc::run
