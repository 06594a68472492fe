#pragma once
// The certificate file (JSON, format "tubewatch-certificate-1"): what a flight's
// certificate claims (certified, reason, flight time, clearance), what it was
// computed from (path, start set, sensor box, PI settings, limits, the commands
// sent before a start taken over in flight, the model's name and the scene's
// source) and the tube itself (one box per control period).
// Doubles are written with the shortest representation that reads back to the
// same double (nlohmann-json), so a reader gets the very boxes.
//
// recheck_certificate() is the independent check: it reads only the inputs from
// the file, recomputes the tube with the monitor's closed-loop engine under the
// model and scene it is given, and confirms the claim: certified again, and
// every recomputed box inside the file's box of the same period.
#include <filesystem>
#include <string>
#include <string_view>

#include "tubewatch/certification/flight_certificate.hpp"

namespace tubewatch {

/// What a certificate file holds besides the tube.
struct CertificateInputs {
  std::vector<Vec3> path;
  PiSettings pi;
  CertificateSettings settings;  ///< start set, sensor box, limits (explicit)
  std::string model_name, scene_source;
  bool certified = false;        ///< the file's claim
  std::vector<CertificateStep> steps;
};

/// Writes `cert` (computed with `pi` and `settings`) to `file` atomically.
void write_certificate(const std::filesystem::path& file, const FlightCertificate& cert, const PiSettings& pi,
                       const CertificateSettings& settings, const std::string& model_name,
                       const std::string& scene_source);

/// Reads a certificate file. Throws InputError naming the file and the field on
/// a malformed file (not JSON, a wrong format tag, a missing or non-finite number,
/// a box whose lower bound exceeds its upper bound, a command sent before
/// another it follows or after the flight's start).
CertificateInputs read_certificate(const std::filesystem::path& file);
/// The same from the file's text; `source` names it in the errors.
CertificateInputs parse_certificate(std::string_view text, const std::string& source);

struct CertificateCheck {
  bool confirmed = false;  ///< the file claims certified, and the recomputation agrees
  std::string reason;      ///< why not
  FlightCertificate recomputed;
};

/// Recomputes the certificate of `in` under `model` in `scene` and compares.
CertificateCheck recheck_certificate(const CertificateInputs& in, const Scene& scene, const UncertainModel& model);

}  // namespace tubewatch
