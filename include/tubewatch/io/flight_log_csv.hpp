#pragma once
// Reading and writing flight logs (FlightLog, flight_log.hpp) as CSV.
//
// Two formats, told apart by the first non-blank line:
//  - tubewatch CSV (LogFormat::kTubewatchCsv): a header line naming the columns
//      t,x,y,z,ux,uy,uz,wx,wy,wz,wp_index[,true_x,true_y,true_z]
//    (seconds; measured position, metres; velocity command; current way point,
//    metres; its index; true position from the simulator, metres). The columns may
//    come in any order; each must appear once; the three truth columns come
//    together or not at all; an unknown column name is an error (a typo must not
//    pass silently).
//  - the authors' format (LogFormat::kAuthorsCommandTxt), the one of
//    ../shared/data/tello-u2is/command.txt: no header, 11 numeric columns
//      ux,uy,uz,x,y,z,wx,wy,wz,wp_index,t
//    detected when the first line is all numbers.
//
// Every row is checked: the column count, every field a finite number (no NaN, no
// inf) within its physical range (core/bad_input.hpp: positions, true positions and
// way points within +/-10 km, commands within +/-100, |t| <= 1e7 s), wp_index an
// integer, t strictly increasing (a repeated or earlier time is an error). Blank
// lines (and a trailing '\r' of CRLF files) are ignored. The first bad row throws
// InputError naming the file, the 1-based line and the column; nothing partial is
// ever returned. An input with no data row is an error too. A message quotes at
// most 60 characters of the offending text, non-printable bytes escaped (\x07).
#include <filesystem>
#include <iosfwd>
#include <string>

#include "tubewatch/io/flight_log.hpp"

namespace tubewatch {

/// Reads a flight log from a file, detecting its format (see the file comment); a
/// PX4 ULog file (its magic bytes) is read by read_px4_flight_log
/// (px4_flight_log.hpp). Throws InputError (file, line, column; for ULog the byte
/// offset) on a missing file or any bad row.
FlightLog read_flight_log(const std::filesystem::path& file);

struct Px4Conversion;  // px4_flight_log.hpp
/// The same, and for a PX4 ULog file what the conversion kept and left out in
/// *px4_report (when given; untouched for a CSV log). The file is read once, so
/// a pipe (/dev/stdin) works too.
FlightLog read_flight_log(const std::filesystem::path& file, Px4Conversion* px4_report);

/// Reads a flight log from a stream; `source_name` is used in error messages and
/// stored in FlightLog::source. Throws InputError like the file version.
FlightLog read_flight_log(std::istream& in, const std::string& source_name);

/// Writes `log` in the given format. kTubewatchCsv writes the header and adds the
/// true_x,true_y,true_z columns when the samples carry a truth (all of them must, or
/// none). kAuthorsCommandTxt writes the 11 headerless columns (truth is dropped).
/// Numbers are written in the shortest form that reads back to the same double, so
/// write-then-read is exact. The log is checked before anything is written (finite
/// values, strictly increasing t, consistent truth): SettingError if it is not a
/// valid log. Throws Error when the stream fails.
void write_flight_log(std::ostream& out, const FlightLog& log,
                      LogFormat format = LogFormat::kTubewatchCsv);

/// Writes `log` to a file (see the stream version). The file is written to a
/// temporary name beside it and renamed when complete, so a failed write never
/// leaves a truncated log that looks complete. Throws Error on an I/O failure.
void write_flight_log(const std::filesystem::path& file, const FlightLog& log,
                      LogFormat format = LogFormat::kTubewatchCsv);

}  // namespace tubewatch
