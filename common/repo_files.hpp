// Where the files shipped with mapunc (configs/, configs/dds/) are, seen from a
// program that may run in any working directory.
#pragma once

#include <string>

namespace mapunc {

/// The directory of the running executable ("." when /proc/self/exe cannot be read).
std::string ExecutableDir();

/// Finds a file shipped in the repository: `path` itself when it exists (absolute, or
/// relative to the working directory), else relative to the repository root seen from the
/// running executable (<exe dir>/../.., as build/bin/<exe> sits there), canonical either
/// way. Returns `path` unchanged when neither exists (the caller reports it).
std::string ResolveRepoFile(const std::string& path);

}  // namespace mapunc
