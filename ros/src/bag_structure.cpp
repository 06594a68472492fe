// The length fields of a ROS bag checked against the file (bag_structure.hpp).
// Plain C++: no ROS header is needed to walk the records.
#include "tubewatch_ros/bag_structure.hpp"

#include <cstring>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "tubewatch/core/error.hpp"

namespace tubewatch::rosbridge {
namespace {

constexpr char kMagic[] = "#ROSBAG V2.0\n";
constexpr std::uint64_t kMagicBytes = sizeof(kMagic) - 1;

class Walker {
 public:
  explicit Walker(const std::string& path) : path_(path), in_(path, std::ios::binary) {
    if (!in_) throw InputError({path, 0, ""}, "cannot open the bag");
    in_.seekg(0, std::ios::end);
    size_ = static_cast<std::uint64_t>(in_.tellg());
    in_.seekg(0);
  }

  void run() {
    char magic[kMagicBytes];
    if (size_ < kMagicBytes || !in_.read(magic, kMagicBytes) ||
        std::memcmp(magic, kMagic, kMagicBytes) != 0) {
      fail(0, "not a ROS bag of format 2.0 (the file does not start with '#ROSBAG V2.0')");
    }
    walk(kMagicBytes, size_, /*top=*/true);
  }

 private:
  [[noreturn]] void fail(std::uint64_t at, const std::string& what) const {
    throw InputError({path_, 0, "byte " + std::to_string(at)}, what);
  }

  std::uint32_t u32_at(std::uint64_t at) {
    unsigned char b[4];
    in_.clear();
    in_.seekg(static_cast<std::streamoff>(at));
    if (!in_.read(reinterpret_cast<char*>(b), 4)) fail(at, "cannot read a length field");
    return static_cast<std::uint32_t>(b[0]) | static_cast<std::uint32_t>(b[1]) << 8 |
           static_cast<std::uint32_t>(b[2]) << 16 | static_cast<std::uint32_t>(b[3]) << 24;
  }

  static std::uint64_t le(const std::string& v) {
    std::uint64_t x = 0;
    for (std::size_t i = v.size(); i-- > 0;) x = x << 8 | static_cast<unsigned char>(v[i]);
    return x;
  }

  // The records in [begin, end): every length within its bounds.
  void walk(std::uint64_t begin, std::uint64_t end, bool top) {
    std::uint64_t at = begin;
    while (at < end) {
      if (end - at < 4) fail(at, "a record is cut short (" + std::to_string(end - at) + " bytes left)");
      const std::uint64_t header_len = u32_at(at);
      const std::uint64_t header_at = at + 4;
      if (header_len > end - header_at || end - header_at - header_len < 4) {
        fail(at, "record header length " + std::to_string(header_len) + " runs past the " +
                     (top ? "file" : "chunk") + " (" + std::to_string(end - header_at) + " bytes left)");
      }
      const std::map<std::string, std::string> fields = read_header(header_at, header_len);
      const std::uint64_t data_len_at = header_at + header_len;
      const std::uint64_t data_len = u32_at(data_len_at);
      const std::uint64_t data_at = data_len_at + 4;
      if (data_len > end - data_at) {
        fail(data_len_at, "record data length " + std::to_string(data_len) + " runs past the " +
                              (top ? "file" : "chunk") + " (" + std::to_string(end - data_at) + " bytes left)");
      }
      const auto op = fields.find("op");
      if (op == fields.end() || op->second.size() != 1) fail(at, "a record without a one-byte 'op' field");
      const int code = static_cast<unsigned char>(op->second[0]);
      if (code == 0x03 && top) check_bag_header(at, fields);
      if (code == 0x05) {
        if (!top) fail(at, "a chunk inside a chunk");
        check_chunk(at, fields, data_at, data_len);
      }
      at = data_at + data_len;
    }
  }

  std::map<std::string, std::string> read_header(std::uint64_t at, std::uint64_t len) {
    std::string h(len, '\0');
    in_.clear();
    in_.seekg(static_cast<std::streamoff>(at));
    if (len > 0 && !in_.read(h.data(), static_cast<std::streamsize>(len))) fail(at, "cannot read a record header");
    std::map<std::string, std::string> fields;
    std::uint64_t p = 0;
    while (p < len) {
      if (len - p < 4) fail(at + p, "a header field is cut short");
      const std::uint64_t flen = static_cast<unsigned char>(h[p]) | static_cast<unsigned char>(h[p + 1]) << 8 |
                                 static_cast<std::uint64_t>(static_cast<unsigned char>(h[p + 2])) << 16 |
                                 static_cast<std::uint64_t>(static_cast<unsigned char>(h[p + 3])) << 24;
      if (flen > len - p - 4) {
        fail(at + p, "header field length " + std::to_string(flen) + " runs past its header (" +
                         std::to_string(len - p - 4) + " bytes left)");
      }
      const std::string field = h.substr(p + 4, flen);
      const std::size_t eq = field.find('=');
      if (eq == std::string::npos) fail(at + p, "a header field without '='");
      fields[field.substr(0, eq)] = field.substr(eq + 1);
      p += 4 + flen;
    }
    return fields;
  }

  void check_bag_header(std::uint64_t at, const std::map<std::string, std::string>& f) {
    const auto ip = f.find("index_pos");
    if (ip == f.end() || ip->second.size() != 8) fail(at, "the bag header has no 8-byte index_pos");
    const std::uint64_t index_pos = le(ip->second);
    if (index_pos != 0 && (index_pos < kMagicBytes || index_pos >= size_)) {
      fail(at, "index_pos " + std::to_string(index_pos) + " is outside the file (" + std::to_string(size_) +
                   " bytes)");
    }
  }

  void check_chunk(std::uint64_t at, const std::map<std::string, std::string>& f, std::uint64_t data_at,
                   std::uint64_t data_len) {
    const auto c = f.find("compression");
    const auto s = f.find("size");
    if (c == f.end() || s == f.end() || s->second.size() != 4) fail(at, "a chunk without compression or a 4-byte size");
    const std::uint64_t size = le(s->second);
    if (c->second == "none") {
      if (size != data_len) {
        fail(at, "uncompressed chunk of size " + std::to_string(size) + " holds " + std::to_string(data_len) +
                     " bytes");
      }
      walk(data_at, data_at + data_len, /*top=*/false);
    } else if (size > kMaxChunkBytes) {
      fail(at, "compressed chunk declares " + std::to_string(size) + " bytes uncompressed (at most " +
                   std::to_string(kMaxChunkBytes) + ")");
    }
  }

  std::string path_;
  std::ifstream in_;
  std::uint64_t size_ = 0;
};

}  // namespace

void check_bag_structure(const std::string& path) { Walker(path).run(); }

}  // namespace tubewatch::rosbridge
