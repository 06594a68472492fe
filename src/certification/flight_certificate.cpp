#include "tubewatch/certification/flight_certificate.hpp"

// certify_flight: CertificateStepper (certificate_stepper.hpp) stepped to a verdict.
#include <chrono>
#include <utility>

#include "tubewatch/certification/certificate_stepper.hpp"

namespace tubewatch {

FlightCertificate certify_flight(const Scene& scene, const UncertainModel& model, const PiSettings& pi,
                                 const std::vector<Vec3>& path, const CertificateSettings& settings) {
  const auto wall0 = std::chrono::steady_clock::now();
  CertificateStepper stepper(scene, model, pi, path, settings);
  while (stepper.step() == CertificateStepper::Status::kFlying) {
  }
  FlightCertificate cert = std::move(stepper.certificate());
  cert.compute_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return cert;
}

}  // namespace tubewatch
