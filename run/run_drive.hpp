// The drive a run plays: found (or generated when the directory holds none)
// and the recorded rate of its cameras, the nominal rate their topics are
// measured against.
#pragma once

#include <map>
#include <string>

#include "run/run_options.hpp"

namespace mapunc::run {

/// The one version directory (holding scene.json) of `dataroot`: "" when there
/// is none, "?" when there are several.
std::string FindDriveVersion(const std::string& dataroot);

/// Resolves o->version; when o->drive holds no drive, generates the default one
/// there first (`mapunc synth --preset default`, run as o->self). Throws
/// ArgError for an ambiguous drive, std::runtime_error when generation fails or a
/// scene of o->scenes is not in the drive (naming it and the scenes there are).
void EnsureDrive(RunOptions* o);

/// Per camera topic: frames over time of the scenes the run plays (o.scenes,
/// all when empty). Empty (with a message on stderr) when the drive cannot be read.
std::map<std::string, double> RecordedCameraRates(const RunOptions& o);

}  // namespace mapunc::run
