#pragma once
// The hexapod geometry file (schema: common/config/proto/geometry.proto) -> the plain
// hexapod::HexapodGeometry of the kinematics library, validated. Only the conversion lives
// here: the struct is the math's, so that no math library depends on Protobuf.
#include "hexapod/config/text_proto.hpp"
#include "hexapod/kinematics/hexapod_geometry.hpp"

#include <string>

namespace hexapod {

namespace config {
class HexapodGeometry;  // generated from geometry.proto
}

/// Loads and validates a geometry file. Throws ConfigError "<file>:<line>:<col>: <field>:
/// <what>" for syntax errors, unknown fields, missing content (fewer than 6 joints, no
/// payload...), out-of-range values (non-finite, mass <= 0, min >= max stroke, home lengths
/// outside the strokes...) and geometry the kinematics rejects (checkLegSet).
HexapodGeometry loadGeometry(const std::string& path);

/// The same checks on an already parsed message; `where` maps fields to lines.
HexapodGeometry geometryFromMessage(const config::HexapodGeometry& msg,
                                    const TextProtoLocations& where);

}  // namespace hexapod
