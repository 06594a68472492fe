// Lenient parser of the Tello SDK 2.0 state datagram (see tello_state.hpp).
#include "tubewatch/tello/tello_state.hpp"

#include <charconv>
#include <cmath>
#include <string>

#include "tubewatch/core/bad_input.hpp"
#include "tubewatch/core/error.hpp"

namespace tubewatch {
namespace {

constexpr std::string_view kSource = "tello state";

std::string_view trim(std::string_view s) {
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!s.empty() && blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && blank(s.back())) s.remove_suffix(1);
  return s;
}

double parse_number(std::string_view key, std::string_view text) {
  text = trim(text);
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);  // from_chars rejects '+'
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || ptr != text.data() + text.size() || !std::isfinite(v)) {
    throw InputError({std::string(kSource), 0, std::string(key)},
                     "not a finite number: " + quote_text(text));
  }
  return v;
}

// Known keys with their slot; `mpry` is handled apart (three values).
std::optional<double>* slot(TelloState& s, std::string_view key) {
  struct Entry {
    std::string_view name;
    std::optional<double> TelloState::*member;
  };
  static constexpr Entry kEntries[] = {
      {"mid", &TelloState::mid},     {"x", &TelloState::x},         {"y", &TelloState::y},
      {"z", &TelloState::z},         {"pitch", &TelloState::pitch}, {"roll", &TelloState::roll},
      {"yaw", &TelloState::yaw},     {"vgx", &TelloState::vgx},     {"vgy", &TelloState::vgy},
      {"vgz", &TelloState::vgz},     {"templ", &TelloState::templ}, {"temph", &TelloState::temph},
      {"tof", &TelloState::tof},     {"h", &TelloState::h},         {"bat", &TelloState::bat},
      {"baro", &TelloState::baro},   {"time", &TelloState::time},   {"agx", &TelloState::agx},
      {"agy", &TelloState::agy},     {"agz", &TelloState::agz},
  };
  for (const Entry& e : kEntries) {
    if (e.name == key) return &(s.*e.member);
  }
  return nullptr;
}

bool starts_number(char c) {
  return (c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.';
}

}  // namespace

TelloState parse_tello_state(std::string_view datagram) {
  TelloState s;
  bool any = false;
  std::size_t pos = 0;
  while (pos <= datagram.size()) {
    const std::size_t end = std::min(datagram.find(';', pos), datagram.size());
    const std::string_view field = trim(datagram.substr(pos, end - pos));
    pos = end + 1;
    if (field.empty()) continue;

    std::string_view key, value;
    if (const std::size_t colon = field.find(':'); colon != std::string_view::npos) {
      key = trim(field.substr(0, colon));
      value = field.substr(colon + 1);
    } else {
      // No colon (the guide's `vgy%d`): split at the first character that can
      // start a number, and accept it only for a known key.
      std::size_t i = 0;
      while (i < field.size() && !starts_number(field[i])) ++i;
      key = trim(field.substr(0, i));
      value = field.substr(i);
      if (key != "mpry" && slot(s, key) == nullptr) continue;  // unknown: ignore
    }

    if (key == "mpry") {
      std::array<double, 3> v{};
      std::string_view rest = value;
      for (int k = 0; k < 3; ++k) {
        const std::size_t comma = rest.find(',');
        if ((k < 2) != (comma != std::string_view::npos)) {
          throw InputError({std::string(kSource), 0, "mpry"},
                           "expected three comma-separated numbers: " + quote_text(trim(value)));
        }
        v[static_cast<std::size_t>(k)] = parse_number("mpry", rest.substr(0, comma));
        rest = k < 2 ? rest.substr(comma + 1) : std::string_view{};
      }
      s.mpry = v;
      any = true;
    } else if (std::optional<double>* p = slot(s, key)) {
      *p = parse_number(key, value);
      any = true;
    }
    // Unknown keys with a colon are ignored too.
  }
  if (!any) {
    throw InputError({std::string(kSource), 0, ""},
                     "no known Tello state field in " + quote_text(trim(datagram)));
  }
  return s;
}

}  // namespace tubewatch
