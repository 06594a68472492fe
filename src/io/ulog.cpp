// The ULog reader (ulog.hpp: the format and the rules on bad input).
#include "tubewatch/io/ulog.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>

#include "tubewatch/core/bad_input.hpp"
#include "tubewatch/core/error.hpp"

namespace tubewatch {
namespace {

constexpr std::array<std::uint8_t, 7> kMagic{'U', 'L', 'o', 'g', 0x01, 0x12, 0x35};
constexpr std::size_t kHeaderBytes = 16;
constexpr int kMaxNesting = 16;  // formats nested deeper than this are refused (a cycle)

// The size in bytes of a basic type, 0 for a name that is not one.
std::size_t basic_size(std::string_view t) noexcept {
  if (t == "int8_t" || t == "uint8_t" || t == "bool" || t == "char") return 1;
  if (t == "int16_t" || t == "uint16_t") return 2;
  if (t == "int32_t" || t == "uint32_t" || t == "float") return 4;
  if (t == "int64_t" || t == "uint64_t" || t == "double") return 8;
  return 0;
}

template <class T>
T load(const std::uint8_t* p) noexcept {
  T v;
  std::memcpy(&v, p, sizeof v);  // ULog is little endian, as every machine tubewatch builds on
  return v;
}

double decode(std::string_view type, const std::uint8_t* p) noexcept {
  if (type == "float") return load<float>(p);
  if (type == "double") return load<double>(p);
  if (type == "int8_t") return load<std::int8_t>(p);
  if (type == "uint8_t" || type == "char") return load<std::uint8_t>(p);
  if (type == "bool") return load<std::uint8_t>(p) != 0 ? 1.0 : 0.0;
  if (type == "int16_t") return load<std::int16_t>(p);
  if (type == "uint16_t") return load<std::uint16_t>(p);
  if (type == "int32_t") return load<std::int32_t>(p);
  if (type == "uint32_t") return load<std::uint32_t>(p);
  if (type == "int64_t") return static_cast<double>(load<std::int64_t>(p));
  if (type == "uint64_t") return static_cast<double>(load<std::uint64_t>(p));
  return std::numeric_limits<double>::quiet_NaN();
}

class Parser {
 public:
  Parser(const std::vector<std::uint8_t>& bytes, const std::string& source) : b_(bytes), source_(source) {}

  UlogFile run() {
    UlogFile u;
    u.source = source_;
    if (b_.size() < kHeaderBytes || !std::equal(kMagic.begin(), kMagic.end(), b_.begin())) {
      fail(0, b_.size() < kHeaderBytes ? "not a ULog file: shorter than its 16-byte header"
                                       : "not a ULog file: the magic bytes 'ULog' 01 12 35 are missing");
    }
    u.version = b_[7];
    u.start_us = load<std::uint64_t>(b_.data() + 8);
    std::size_t pos = kHeaderBytes;
    bool first = true;
    std::vector<std::size_t> appended;  // the appended data's offsets, ascending
    while (pos < b_.size()) {
      if (b_.size() - pos < 3) fail(pos, "truncated: a message header needs 3 bytes, " + std::to_string(b_.size() - pos) + " left");
      const std::size_t size = load<std::uint16_t>(b_.data() + pos);
      const char type = static_cast<char>(b_[pos + 2]);
      const std::size_t end = pos + 3 + size;
      // The torn end of the main data before appended data: continue at the offset.
      while (!appended.empty() && appended.front() <= pos) appended.erase(appended.begin());
      if (!appended.empty() && end > appended.front()) {
        pos = appended.front();
        appended.erase(appended.begin());
        continue;
      }
      if (end > b_.size()) {
        fail(pos, std::string("truncated: message '") + printable(type) + "' of " + std::to_string(size) +
                      " bytes runs past the end of the file (" + std::to_string(b_.size()) + " bytes)");
      }
      const std::uint8_t* p = b_.data() + pos + 3;
      switch (type) {
        case 'B': {
          if (!first) fail(pos, "flag bits ('B') after the first message");
          if (size < 40) fail(pos, "flag bits ('B') shorter than 40 bytes");
          const std::uint8_t* incompat = p + 8;
          if ((incompat[0] & ~std::uint8_t{1}) != 0 || std::any_of(incompat + 1, incompat + 8, [](std::uint8_t x) { return x != 0; })) {
            fail(pos, "unknown incompatible flag bits: this ULog needs a newer reader");
          }
          u.data_appended = (incompat[0] & 1) != 0;
          if (u.data_appended) {
            for (int k = 0; k < 3; ++k) {
              const std::uint64_t off = load<std::uint64_t>(p + 16 + 8 * k);
              if (off != 0) {
                if (off < end || off > b_.size()) fail(pos, "appended data offset " + std::to_string(off) + " outside the file");
                appended.push_back(static_cast<std::size_t>(off));
              }
            }
            std::sort(appended.begin(), appended.end());
          }
          break;
        }
        case 'F': format(u, pos, p, size); break;
        case 'I': information(u, pos, p, size, 0); break;
        case 'M': information(u, pos, p, size, 1); break;
        case 'Q': information(u, pos, p, size, 1); break;
        case 'P': information(u, pos, p, size, 0); break;
        case 'A': {
          if (size < 4) fail(pos, "subscription ('A') shorter than 4 bytes");
          UlogTopic t;
          t.multi_id = p[0];
          t.msg_id = load<std::uint16_t>(p + 1);
          t.name.assign(reinterpret_cast<const char*>(p + 3), size - 3);
          if (index_.count(t.msg_id) != 0) fail(pos, "subscription ('A'): msg_id " + std::to_string(t.msg_id) + " subscribed twice");
          index_[t.msg_id] = u.topics.size();
          u.topics.push_back(std::move(t));
          break;
        }
        case 'R': {
          if (size < 2) fail(pos, "unsubscription ('R') shorter than 2 bytes");
          index_.erase(load<std::uint16_t>(p));
          break;
        }
        case 'D': {
          if (size < 2) fail(pos, "data ('D') shorter than its 2-byte msg_id");
          const std::uint16_t id = load<std::uint16_t>(p);
          const auto it = index_.find(id);
          if (it == index_.end()) fail(pos, "data ('D') for msg_id " + std::to_string(id) + ", which no subscription declares");
          u.topics[it->second].rows.emplace_back(p + 2, p + size);
          break;
        }
        case 'L': {
          if (size < 9) fail(pos, "logged string ('L') shorter than 9 bytes");
          u.messages.push_back({p[0], load<std::uint64_t>(p + 1), std::string(reinterpret_cast<const char*>(p + 9), size - 9)});
          break;
        }
        case 'C': {
          if (size < 11) fail(pos, "tagged logged string ('C') shorter than 11 bytes");
          u.messages.push_back({p[0], load<std::uint64_t>(p + 3), std::string(reinterpret_cast<const char*>(p + 11), size - 11)});
          break;
        }
        case 'O': {
          if (size < 2) fail(pos, "dropout ('O') shorter than 2 bytes");
          u.dropouts.push_back({pos, load<std::uint16_t>(p)});
          break;
        }
        default: break;  // 'S' sync and any type this reader does not know: skipped
      }
      first = false;
      pos = end;
    }
    return u;
  }

 private:
  [[noreturn]] void fail(std::size_t offset, const std::string& message) const {
    throw InputError({source_, 0, "byte " + std::to_string(offset)}, message);
  }
  static std::string printable(char c) {
    const auto u = static_cast<unsigned char>(c);
    if (u >= 0x20 && u < 0x7f) return std::string(1, c);
    static constexpr char kHex[] = "0123456789abcdef";
    return std::string("\\x") + kHex[u >> 4] + kHex[u & 15];
  }

  // "name:type field;type field;..." (types may be arrays "float[3]" or other formats).
  void format(UlogFile& u, std::size_t pos, const std::uint8_t* p, std::size_t size) const {
    const std::string text(reinterpret_cast<const char*>(p), size);
    const std::size_t colon = text.find(':');
    if (colon == std::string::npos || colon == 0) fail(pos, "format ('F') without 'name:': '" + escape_text(text) + "'");
    UlogFormat f;
    f.name = text.substr(0, colon);
    std::size_t at = colon + 1;
    while (at < text.size()) {
      std::size_t semi = text.find(';', at);
      if (semi == std::string::npos) semi = text.size();
      const std::string item = text.substr(at, semi - at);
      at = semi + 1;
      if (item.empty()) continue;
      const std::size_t space = item.find(' ');
      if (space == std::string::npos || space == 0 || space + 1 >= item.size()) {
        fail(pos, "format '" + escape_text(f.name) + "': field '" + escape_text(item) + "' is not 'type name'");
      }
      UlogField fd;
      fd.type = item.substr(0, space);
      fd.name = item.substr(space + 1);
      const std::size_t open = fd.type.find('[');
      if (open != std::string::npos) {
        const std::size_t close = fd.type.find(']', open);
        const std::string n = close == std::string::npos ? std::string() : fd.type.substr(open + 1, close - open - 1);
        if (n.empty() || n.size() > 5 || !std::all_of(n.begin(), n.end(), [](char c) { return c >= '0' && c <= '9'; }) ||
            close + 1 != fd.type.size()) {
          fail(pos, "format '" + escape_text(f.name) + "': bad array type '" + escape_text(fd.type) + "'");
        }
        fd.count = static_cast<std::size_t>(std::stoul(n));
        fd.type.resize(open);
      }
      f.fields.push_back(std::move(fd));
    }
    u.formats[f.name] = std::move(f);
  }

  // 'I' / 'P' (offset 0) and 'M' / 'Q' (one leading byte): key_len, "type name", value.
  void information(UlogFile& u, std::size_t pos, const std::uint8_t* p, std::size_t size, std::size_t lead) const {
    if (size < lead + 1) fail(pos, "information message shorter than its key length");
    const std::size_t key_len = p[lead];
    if (lead + 1 + key_len > size) fail(pos, "information key of " + std::to_string(key_len) + " bytes runs past its message");
    const std::string key(reinterpret_cast<const char*>(p + lead + 1), key_len);
    const std::size_t space = key.find(' ');
    if (space == std::string::npos) fail(pos, "information key '" + escape_text(key) + "' is not 'type name'");
    if (key.compare(0, 5, "char[") == 0 && lead == 0) {
      u.info[key.substr(space + 1)] =
          std::string(reinterpret_cast<const char*>(p + lead + 1 + key_len), size - lead - 1 - key_len);
    }
  }

  const std::vector<std::uint8_t>& b_;
  const std::string& source_;
  std::map<std::uint16_t, std::size_t> index_;  // msg_id -> topics index, while subscribed
};

}  // namespace

const UlogTopic* UlogFile::topic(std::string_view name, std::uint8_t multi_id) const noexcept {
  for (const UlogTopic& t : topics) {
    if (t.name == name && t.multi_id == multi_id) return &t;
  }
  return nullptr;
}

std::size_t UlogFile::format_size(const std::string& format, int depth) const {
  if (depth > kMaxNesting) throw InputError({source, 0, format}, "formats nested more than 16 deep (a cycle?)");
  const auto it = formats.find(format);
  if (it == formats.end()) throw InputError({source, 0, format}, "no format ('F') of that name");
  std::size_t total = 0;
  for (const UlogField& f : it->second.fields) {
    const std::size_t s = basic_size(f.type);
    total += f.count * (s != 0 ? s : format_size(f.type, depth + 1));
  }
  return total;
}

std::optional<UlogFile::Located> UlogFile::locate(const std::string& format, std::string_view field, int depth) const {
  if (depth > kMaxNesting) throw InputError({source, 0, format}, "formats nested more than 16 deep (a cycle?)");
  const auto it = formats.find(format);
  if (it == formats.end()) throw InputError({source, 0, format}, "no format ('F') of that name");
  // "name", "name[i]", or "name.sub" / "name[i].sub" into a nested format.
  std::string_view head = field, rest;
  const std::size_t dot = field.find('.');
  if (dot != std::string_view::npos) {
    head = field.substr(0, dot);
    rest = field.substr(dot + 1);
  }
  std::size_t element = 0;
  bool indexed = false;
  const std::size_t open = head.find('[');
  if (open != std::string_view::npos) {
    if (head.back() != ']' || head.size() < open + 3) return std::nullopt;
    const std::string_view n = head.substr(open + 1, head.size() - open - 2);
    if (n.empty() || n.size() > 5 || !std::all_of(n.begin(), n.end(), [](char c) { return c >= '0' && c <= '9'; })) return std::nullopt;
    element = static_cast<std::size_t>(std::stoul(std::string(n)));
    indexed = true;
    head = head.substr(0, open);
  }
  std::size_t offset = 0;
  for (const UlogField& f : it->second.fields) {
    const std::size_t basic = basic_size(f.type);
    const std::size_t each = basic != 0 ? basic : format_size(f.type, depth + 1);
    if (f.name == head) {
      if (element >= f.count || (f.count > 1 && !indexed && f.type != "char")) return std::nullopt;
      const std::size_t at = offset + element * each;
      if (basic != 0) {
        if (!rest.empty()) return std::nullopt;
        return Located{at, f.type};
      }
      if (rest.empty()) return std::nullopt;
      auto inner = locate(f.type, rest, depth + 1);
      if (!inner) return std::nullopt;
      inner->offset += at;
      return inner;
    }
    offset += f.count * each;
  }
  return std::nullopt;
}

bool UlogFile::has_field(const UlogTopic& t, std::string_view field) const {
  return formats.count(t.name) != 0 && locate(t.name, field, 0).has_value();
}

std::vector<double> UlogFile::series(const UlogTopic& t, std::string_view field) const {
  const auto at = locate(t.name, field, 0);
  if (!at) throw InputError({source, 0, t.name}, "the format has no field '" + escape_text(field) + "'");
  const std::size_t n = basic_size(at->type);
  std::vector<double> out;
  out.reserve(t.rows.size());
  for (const auto& row : t.rows) {
    out.push_back(at->offset + n <= row.size() ? decode(at->type, row.data() + at->offset)
                                               : std::numeric_limits<double>::quiet_NaN());
  }
  return out;
}

bool is_ulog(const std::vector<std::uint8_t>& b) noexcept {
  return b.size() >= kMagic.size() && std::equal(kMagic.begin(), kMagic.end(), b.begin());
}

UlogFile parse_ulog(const std::vector<std::uint8_t>& bytes, const std::string& source) {
  return Parser(bytes, source).run();
}

UlogFile read_ulog(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError({file.string(), 0, ""}, "cannot open the ULog file");
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError({file.string(), 0, ""}, "read error");
  return parse_ulog(bytes, file.string());
}

}  // namespace tubewatch
