#!/usr/bin/env bash
# Quick start, command 2: install what is missing, build, run every test (ctest
# over GoogleTest) and end with ctest's summary.
#   bash scripts/test.sh                 Release build in build/
#   bash scripts/test.sh --sanitize      -fsanitize=address,undefined build in build-asan/
# The long randomized runs (label `long`) are left out; run them with
#   ctest --test-dir build -L long --output-on-failure
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup-debian.sh
dir=build
# With the Python package (its pytest suite, pip install, the example: label python).
opts=(-DCMAKE_BUILD_TYPE=Release -DTUBEWATCH_PYTHON=ON)
if [[ "${1:-}" == "--sanitize" ]]; then
  dir=build-asan
  # -O1 -g1 (function names and line tables for the sanitizers' stack traces):
  # the sanitizers' instrumentation at -O2 -g more than doubles the build time,
  # which dominates the CI run.
  opts=(-DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG"
        -DTUBEWATCH_SANITIZE=ON -DTUBEWATCH_BUILD_BENCH=OFF)
fi
skip=long
# Under the sanitizers, the browser test (label browser: a web page in Chromium) is
# left out; the plain build runs it.
# Fourteen of the slowest tests under the sanitizers (13-53 s each there) are left out
# of that run only, to keep .ci/run under 30 minutes on 2 cores (issue 13); the plain
# run has them, and the sanitizer run covers their code through faster tests:
#   DroneModel.ZonotopeClosedLoopContainsTheTrueFlight (the zonotope: FlightCertificate.*),
#   DroneModel.IdentificationIsPhysicalProvedAndCrossValidated (identify_drone:
#     DroneModel.AirframeIntervalsSpanTheFitsWithoutEachBlock, CliIdentify.*),
#   CliPlan.CertifiesAndTheMonitorReChecksTheCertificate (the library: CertificateFile.*),
#   MissionCertified.ReachesTheGoalWithoutContactOrAlarmForSeeds1To5 (34 s there; seed 1:
#     MissionScenario.CertifiedFliesItsFirstPlanWithItsCertificate),
#   CertifyingTree.MoreIterationsNeverGiveADearerPlan (28 s; the tree: CertifyingTree.*),
#   MissionScenario.CertifiedModeHoldsWhenAGustLeavesTheModel (24 s; the replan's start
#     set: MissionCertified.AReplanFromTheMonitorsStateInFlightHolds),
#   CliPlan.RepairsAFlightBesideAPostAndTheMonitorConfirmsIt (26 s; the repair:
#     PathRepair.*; the CLI's certificate and re-check: CertificateFile.*),
#   CliPlan.TheCertifyingTreePlansAroundAPostAndTheMonitorConfirmsItsCertificate (18 s;
#     the tree: CertifyingTree.*),
#   DroneModel.HeldOutRealFlightHoldsAt3sOpenLoop (23 s; the identification and the
#     open loop it scores: DroneModel.AirframeIntervalsSpanTheFitsWithoutEachBlock,
#     CliIdentify.*),
#   IdentifyDroneSplit.ProvedUnderTheSplitMonitorAndHoldsOnAFlightItWasNotFittedTo (two
#     identifications of the real flight, 10 s in the plain build; the split monitor:
#     AirframeSplit.*, UniteTubes.*; the identification: as above),
#   CliIdentify.DroneModelOnTheRealFlightIsPhysicalAndProved (17 s; identify_drone:
#     as above; the CLI's identify: the other CliIdentify.*),
#   DroneModel.ZonotopeModeIsInsideTheBoxModeAndNarrower (16 s; the zonotope mode:
#     FlightCertificate.*, CertifyingTree.*),
#   Demo.TheSafeFlightHoldsAt1sAndTheUnsafeOneIsFlagged (13 s; the demo's pipeline
#     runs in .ci/run's demo phase, and its parts have their own tests),
#   ZonotopeKernels.SampledFlightsOfAPointAirframeStayInTheZonotopeTubesOfARealFlight
#     (1.2 s in the plain build; the zonotope's tick: the one-tick test beside it).
exclude=()
if [[ "$dir" == build-asan ]]; then
  skip="long|browser"
  exclude=(-E "^(DroneModel\.ZonotopeClosedLoopContainsTheTrueFlight|DroneModel\.IdentificationIsPhysicalProvedAndCrossValidated|CliPlan\.CertifiesAndTheMonitorReChecksTheCertificate|MissionCertified\.ReachesTheGoalWithoutContactOrAlarmForSeeds1To5|CertifyingTree\.MoreIterationsNeverGiveADearerPlan|MissionScenario\.CertifiedModeHoldsWhenAGustLeavesTheModel|CliPlan\.RepairsAFlightBesideAPostAndTheMonitorConfirmsIt|CliPlan\.TheCertifyingTreePlansAroundAPostAndTheMonitorConfirmsItsCertificate|DroneModel\.HeldOutRealFlightHoldsAt3sOpenLoop|IdentifyDroneSplit\.ProvedUnderTheSplitMonitorAndHoldsOnAFlightItWasNotFittedTo|CliIdentify\.DroneModelOnTheRealFlightIsPhysicalAndProved|DroneModel\.ZonotopeModeIsInsideTheBoxModeAndNarrower|Demo\.TheSafeFlightHoldsAt1sAndTheUnsafeOneIsFlagged|ZonotopeKernels\.SampledFlightsOfAPointAirframeStayInTheZonotopeTubesOfARealFlight)$")
fi
cmake -S . -B "$dir" "${opts[@]}" >/dev/null
cmake --build "$dir" -j2
ctest --test-dir "$dir" -LE "$skip" "${exclude[@]}" --output-on-failure -j2
