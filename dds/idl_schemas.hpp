// The IDL text of each registered type as third-party decoders need it: an
// MCAP schema or a Foxglove WebSocket channel with encoding "omgidl", named
// by the type's scoped name ("mapunc::msg::ProbVectorMap"), whose data is the
// defining idl/ file with everything it includes inlined and no preprocessor
// lines (Foxglove's OMG IDL parser resolves no #include). Built from idl/ at
// build time (cmake/FlattenIdl.cmake), so it cannot drift from the types.
#pragma once

#include <string>

namespace mapunc::dds {

inline constexpr const char* kIdlSchemaEncoding = "omgidl";
inline constexpr const char* kCdrMessageEncoding = "cdr";

/// The self-contained IDL text defining `type_name` (a scoped name in
/// module mapunc::msg); throws std::out_of_range naming it when no idl/ file
/// defines it.
const std::string& IdlSchemaText(const std::string& type_name);

}  // namespace mapunc::dds
