#pragma once
// What bad input gets, the rules every reader shares (README, issue 13):
//  - an error message quotes at most kMaxQuotedChars characters of the offending
//    text, every byte that is not printable ASCII escaped (\xHH, \t, \n, \r), a
//    backslash and a quote too: never a raw byte on the operator's terminal;
//  - numbers outside the physical ranges below are errors naming the field.
// Header-only, no dependency: any layer may use it.
#include <cstddef>
#include <string>
#include <string_view>

namespace tubewatch {

/// The most characters of offending text an error message shows (escapes included).
inline constexpr std::size_t kMaxQuotedChars = 60;

/// Physical ranges of a flight (metres, velocity command units, seconds): a value
/// beyond them is a corrupt input, never a flight.
inline constexpr double kMaxAbsPosition = 1e4;  ///< positions and way points: +/-10 km
inline constexpr double kMaxAbsCommand = 1e2;   ///< velocity commands: +/-100
inline constexpr double kMaxAbsTime = 1e7;      ///< times: +/-10^7 s (about 116 days)

namespace detail {
/// escape_text() without the "..." marker; `cut` tells whether the text was cut.
inline std::string escape_prefix(std::string_view text, std::size_t max_chars, bool& cut) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  out.reserve(text.size() < max_chars ? text.size() + 8 : max_chars);
  cut = false;
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    char esc[4];
    std::size_t n = 0;
    if (c == '\\' || c == '\'') {
      esc[n++] = '\\';
      esc[n++] = ch;
    } else if (c >= 0x20 && c < 0x7f) {
      esc[n++] = ch;
    } else if (c == '\t' || c == '\n' || c == '\r') {
      esc[n++] = '\\';
      esc[n++] = c == '\t' ? 't' : (c == '\n' ? 'n' : 'r');
    } else {
      esc[n++] = '\\';
      esc[n++] = 'x';
      esc[n++] = kHex[c >> 4];
      esc[n++] = kHex[c & 0xf];
    }
    if (out.size() + n > max_chars) {
      cut = true;
      break;
    }
    out.append(esc, n);
  }
  return out;
}
}  // namespace detail

/// `text` made safe to print: printable ASCII (0x20..0x7e) is kept, except '\\'
/// and '\'' which are escaped; '\t', '\n', '\r' become those escapes and every
/// other byte (controls, DEL, bytes >= 0x80, so no raw UTF-8 either) becomes \xHH.
/// The result holds at most `max_chars` characters of escaped text (an escape is
/// never cut); when the text is longer it is cut there and "..." is appended.
inline std::string escape_text(std::string_view text, std::size_t max_chars = kMaxQuotedChars) {
  bool cut = false;
  std::string out = detail::escape_prefix(text, max_chars, cut);
  if (cut) out += "...";
  return out;
}

/// escape_text() between single quotes, for a message: 'abc', '\x07\x00', or,
/// when cut, 'the first characters'... (N bytes).
inline std::string quote_text(std::string_view text, std::size_t max_chars = kMaxQuotedChars) {
  bool cut = false;
  const std::string e = detail::escape_prefix(text, max_chars, cut);
  if (!cut) return "'" + e + "'";
  return "'" + e + "'... (" + std::to_string(text.size()) + " bytes)";
}

}  // namespace tubewatch
