#pragma once
// A reader of ULog, PX4's flight log format (PX4 documentation, "ULog File Format",
// docs.px4.io/main/en/dev_log/ulog_file_format): a 16-byte header (the magic
// "ULog" 01 12 35, a version byte, a start time in microseconds), then messages of
// a 3-byte header (uint16 payload size, uint8 type) and a payload, little endian:
//   definitions  'B' flag bits, 'F' formats, 'I' information, 'M' multi-part
//                information, 'P' parameters, 'Q' default parameters;
//   data         'A' subscriptions (a topic instance gets a msg_id), 'D' data rows,
//                'L' and 'C' logged strings, 'S' sync, 'O' dropouts, 'R'
//                unsubscriptions, 'P' parameter changes.
// Unknown message types are skipped (the format's rule for forward compatibility);
// an unknown incompatible flag is refused. With the DATA_APPENDED flag, a message
// that runs across the first appended offset is the torn end of the main data: the
// reader continues at the offset (the format's rule for appended data).
//
// Why written here: Debian has no ULog library (pyulog, PX4's own, is Python and
// not packaged); the format is small and fully specified.
//
// Everything is checked against the file's size before it is read: a truncated or
// malformed file is an InputError naming the file and the byte offset of the
// message at fault ("file: byte 1234: ..."), never a read past the end.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace tubewatch {

/// One field of a format: a basic type ("float", "uint64_t", ...) or another
/// format's name (nested), scalar (count 1) or an array type[count].
struct UlogField {
  std::string type;
  std::string name;
  std::size_t count = 1;
};

/// A format ('F'): "name:type field;type field;...".
struct UlogFormat {
  std::string name;
  std::vector<UlogField> fields;
};

/// One subscription ('A'): a topic instance and its data rows ('D' payloads after
/// the msg_id, as logged; a row may be shorter than its format when trailing
/// padding was not logged).
struct UlogTopic {
  std::string name;
  std::uint8_t multi_id = 0;
  std::uint16_t msg_id = 0;
  std::vector<std::vector<std::uint8_t>> rows;
};

/// A dropout ('O'): the logger lost `duration_ms` of data before byte `offset`.
struct UlogDropout {
  std::size_t offset = 0;
  std::uint16_t duration_ms = 0;
};

/// A logged string ('L', or 'C' with its tag).
struct UlogMessage {
  std::uint8_t level = 0;
  std::uint64_t timestamp_us = 0;
  std::string text;
};

class UlogFile {
 public:
  std::string source;            ///< the file it was read from
  std::uint8_t version = 0;
  std::uint64_t start_us = 0;    ///< the header's time stamp
  bool data_appended = false;    ///< the DATA_APPENDED incompatible flag
  std::map<std::string, UlogFormat> formats;
  std::map<std::string, std::string> info;  ///< 'I' with a char[] value (sys_name, ver_hw, ...)
  std::vector<UlogTopic> topics;            ///< in subscription order
  std::vector<UlogDropout> dropouts;
  std::vector<UlogMessage> messages;

  /// The instance `multi_id` of topic `name`, or null when it was not subscribed.
  const UlogTopic* topic(std::string_view name, std::uint8_t multi_id = 0) const noexcept;

  /// True when the topic's format has the field: "x", or an array element "velocity[1]".
  bool has_field(const UlogTopic& topic, std::string_view field) const;

  /// The field's value in every row of the topic, as doubles (exact for every
  /// basic type but 64-bit integers beyond 2^53, which are rounded to nearest).
  /// "timestamp" is read the same way. A row too short for the field (trailing
  /// data not logged) gives NaN. Throws InputError when the topic's format is
  /// missing, or names a field, type or nested format that does not exist.
  std::vector<double> series(const UlogTopic& topic, std::string_view field) const;

 private:
  // Byte offset and basic type of a field in the topic's rows.
  struct Located {
    std::size_t offset = 0;
    std::string type;
  };
  std::optional<Located> locate(const std::string& format, std::string_view field, int depth) const;
  std::size_t format_size(const std::string& format, int depth) const;
};

/// Reads a ULog file whole. Throws InputError (file, byte offset) on a file that
/// does not exist, is not ULog, or is truncated or malformed.
UlogFile read_ulog(const std::filesystem::path& file);

/// The same from bytes in memory; `source` names them in errors.
UlogFile parse_ulog(const std::vector<std::uint8_t>& bytes, const std::string& source);

/// True when the bytes start with ULog's magic (what read_flight_log looks at).
bool is_ulog(const std::vector<std::uint8_t>& first_bytes) noexcept;

}  // namespace tubewatch
