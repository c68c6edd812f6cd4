#pragma once
/// The report of `vdt verify --physics`: verification by replay (verify/)
/// and the physical run together, in verify's schema plus "physics".

#include <nlohmann/json.hpp>

#include "vdt/physics/physics.hpp"
#include "vdt/verify/verify.hpp"

namespace vdt::physics {

/// The engine's version as text ("2.2.2" for mj_version() 222).
std::string engine_version_text(int version);

/// The "physics" object: engine, version, timestep_s, simulated_s, wall_s.
nlohmann::ordered_json physics_to_json(const PhysicsResult& result);

/// Both verdicts: passes when the replay found no problem and the physical
/// run found none and met every goal.
bool physically_ok(const VerifyReport& replay, const PhysicsResult& physical);

/// verify's report with the physical problems appended, the goals and the
/// objects' final poses taken from the physical end state, and "physics".
nlohmann::ordered_json report_to_json(const VerifyReport& replay, const PhysicsResult& physical,
                                      const Scene& scene);

}  // namespace vdt::physics
