// `tubewatch convert`: any flight log tubewatch reads (tubewatch CSV, the authors'
// command.txt, a PX4 ULog file) to tubewatch CSV, with what the conversion kept
// and left out.
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "command.hpp"
#include "tubewatch/io/flight_log_csv.hpp"
#include "tubewatch/io/px4_flight_log.hpp"

namespace tubewatch::cli {
namespace {

struct ConvertOptions {
  std::string log;
  std::string out;
  std::string format = "tubewatch";
  bool json = false;
};

void run_convert(const ConvertOptions& o) {
  Px4Conversion rep;
  const FlightLog log = read_flight_log(o.log, &rep);
  const bool ulog = !rep.command_topic.empty();  // set only for a PX4 ULog file
  write_flight_log(o.out, log, o.format == "authors" ? LogFormat::kAuthorsCommandTxt : LogFormat::kTubewatchCsv);
  const double duration = log.samples.back().t - log.samples.front().t;
  if (o.json) {
    nlohmann::json j;
    j["log"] = o.log;
    j["out"] = o.out;
    j["input_format"] = ulog ? "px4-ulog" : (log.format == LogFormat::kAuthorsCommandTxt ? "authors" : "tubewatch");
    j["samples"] = log.samples.size();
    j["duration_s"] = duration;
    if (ulog) {
      j["position_rows"] = rep.position_rows;
      j["left_out"] = {{"invalid", rep.invalid},
                       {"on_ground", rep.on_ground},
                       {"before_command", rep.before_command},
                       {"not_increasing", rep.not_increasing}};
      j["command_topic"] = rep.command_topic;
      j["held_components"] = rep.held_components;
      j["land_detector"] = rep.land_detector;
      j["dropouts"] = rep.dropouts;
      j["dropout_s"] = rep.dropout_s;
    }
    std::cout << j.dump(2) << '\n';
    return;
  }
  std::cerr << "tubewatch convert: " << o.log << " -> " << o.out << ": " << log.samples.size() << " samples, "
            << duration << " s\n";
  if (ulog) {
    std::cerr << "  PX4 ULog: " << rep.position_rows << " local positions; left out " << rep.invalid << " invalid, "
              << rep.on_ground << " on the ground" << (rep.land_detector ? "" : " (no land detector logged: all kept)")
              << ", " << rep.before_command << " before the first velocity setpoint, " << rep.not_increasing
              << " not increasing in time\n"
              << "  commands: velocity setpoints of " << rep.command_topic << " (NED turned to ENU, z up), "
              << rep.held_components << " components held over a NaN ('not set')\n"
              << "  dropouts: " << rep.dropouts << " (" << rep.dropout_s << " s)\n";
  }
}

const Registration register_convert{
    {60, "convert", "Convert a flight log (tubewatch CSV, the authors' format, PX4 ULog) to tubewatch CSV",
     [](CLI::App& sub) {
       auto o = std::make_shared<ConvertOptions>();
       sub.add_option("--log", o->log, "Flight log to read (a .ulg file is read as PX4 ULog)")
           ->required()
           ->check(CLI::ExistingFile);
       sub.add_option("--out", o->out, "CSV to write")->required();
       sub.add_option("--format", o->format, "Output format: tubewatch or authors")
           ->check(CLI::IsMember({"tubewatch", "authors"}))
           ->capture_default_str();
       sub.add_flag("--json", o->json, "Print a JSON summary on stdout");
       sub.callback([o] { run_convert(*o); });
     }}};

}  // namespace
}  // namespace tubewatch::cli
