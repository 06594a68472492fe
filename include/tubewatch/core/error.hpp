#pragma once
// Typed errors: every public function that can fail on input throws one of
// these with what went wrong and where (file, line, field). The CLI turns them
// into a message on stderr and a non-zero exit code (apps/tubewatch/main.cpp).
#include <cstddef>
#include <stdexcept>
#include <string>

namespace tubewatch {

/// Where in an input a problem was found. Any part may be empty / zero.
struct SourceLocation {
  std::string file;   ///< path of the input file ("" when not from a file)
  std::size_t line = 0;  ///< 1-based line, 0 when unknown
  std::string field;  ///< the key, column or setting concerned
};

/// Base of all tubewatch errors.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

/// Bad input data: a malformed file, a NaN, a time going backwards, an
/// impossible scene. `what()` reads "file:line: field: message".
class InputError : public Error {
 public:
  InputError(SourceLocation where, const std::string& message)
      : Error(format(where, message)), where_(std::move(where)), message_(message) {}
  const SourceLocation& where() const noexcept { return where_; }
  const std::string& message() const noexcept { return message_; }

 private:
  static std::string format(const SourceLocation& w, const std::string& m) {
    std::string s;
    if (!w.file.empty()) s += w.file;
    if (w.line != 0) s += (s.empty() ? "line " : ":") + std::to_string(w.line);
    if (!w.field.empty()) s += (s.empty() ? "" : ": ") + w.field;
    return printable(s.empty() ? m : s + ": " + m);
  }
  // The last guard of issue 13's rule (core/bad_input.hpp): whatever a reader put
  // in the field or the message (a key, a value, a file name), no raw byte reaches
  // the operator's terminal: every byte outside printable ASCII but a line break
  // becomes \xHH. (The readers also cut what they quote to 60 characters.)
  static std::string printable(const std::string& text) {
    static constexpr char kHex[] = "0123456789abcdef";
    std::string out;
    out.reserve(text.size());
    for (const char ch : text) {
      const auto c = static_cast<unsigned char>(ch);
      if (c == '\n' || (c >= 0x20 && c < 0x7f)) {
        out += ch;
      } else {
        out += "\\x";
        out += kHex[c >> 4];
        out += kHex[c & 15];
      }
    }
    return out;
  }
  SourceLocation where_;
  std::string message_;
};

/// A computation that could not keep its guarantee (for example a validated
/// step that could not be proved). Never silently replaced by an infinite box.
class ValidationError : public Error {
 public:
  using Error::Error;
};

/// A bad setting or argument given by the caller (negative tolerance, ...).
class SettingError : public Error {
 public:
  using Error::Error;
};

}  // namespace tubewatch
