#pragma once
// DIR/summary.json: one JSON object that the run control and the report both fill in. The
// run control writes the keys of the run (status, timing, final diagnostics); the report
// merges the deposit read-out (the keys below) into it; the sweep reads both.
#include <string>

#include <nlohmann/json.hpp>

namespace cfddem::orch::summary {

// Run control.
inline constexpr const char* kStatus = "status";  // complete | stopped | failed
inline constexpr const char* kReason = "reason";  // why a run stopped or failed
inline constexpr const char* kWindows = "windows";              // windows completed
inline constexpr const char* kSimulatedTime = "simulated_time";  // s, time reached
inline constexpr const char* kWindowsPlanned = "windows_planned";
inline constexpr const char* kSimulatedTimePlanned = "simulated_time_planned";
inline constexpr const char* kConfigHash = "config_hash";
inline constexpr const char* kFinalDiagnostics = "final_diagnostics";  // "fluid/<key>", "dem/<key>"
// The report (docs/case.md "What the user reads out of a run").
inline constexpr const char* kGenerated = "particles_generated";
inline constexpr const char* kDeposited = "particles_deposited";
inline constexpr const char* kPenetrated = "particles_penetrated";
inline constexpr const char* kCaptureEfficiency = "capture_efficiency";
inline constexpr const char* kCapturedBy = "captured_by";  // {grain, particle, grain_share, definition}
inline constexpr const char* kContactDefinition = "contact_definition";  // {choice, definition, ...}
inline constexpr const char* kMeanCoordination = "mean_coordination_number";  // {including_grains, particles_only}
inline constexpr const char* kPorosityEq17 = "porosity_eq17";
inline constexpr const char* kPorosityYang = "porosity_yang";
inline constexpr const char* kPorosityGeometric = "porosity_geometric";
inline constexpr const char* kPmContactShare = "pm_contact_share";
inline constexpr const char* kMorphology = "morphology";
inline constexpr const char* kImpactSpeed = "impact_speed";
inline constexpr const char* kPressureDropFinal = "pressure_drop_final";

/// The summary in `runDir`, or an empty object when there is none. With `tolerant`, an
/// unparsable file also reads as empty (the run control rewrites it); otherwise it throws.
nlohmann::json read(const std::string& runDir, bool tolerant);
/// Writes `j` as the summary of `runDir` (two-space indented, newline-terminated), through
/// a temporary and a rename: the old summary or the new one, never an empty file.
void write(const std::string& runDir, const nlohmann::json& j);
/// Sets every key of `fields` in the summary of `runDir`, keeping the others.
void merge(const std::string& runDir, const nlohmann::json& fields);

}  // namespace cfddem::orch::summary
