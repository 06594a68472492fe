// The length fields of a ROS bag checked against the file (bag_structure.hpp).
// Plain C++ (compiled as C++17 with the io half): no ROS header is needed to walk the records.
#include "tubewatch_ros/bag_structure.hpp"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <utility>
#include <string>
#include <vector>

#include <bzlib.h>
#include <roslz4/lz4s.h>

#include "tubewatch/core/bad_input.hpp"
#include "tubewatch/core/error.hpp"

namespace tubewatch::rosbridge {
namespace {

constexpr char kMagic[] = "#ROSBAG V2.0\n";
constexpr std::uint64_t kMagicBytes = sizeof(kMagic) - 1;

// Where the walker reads: the file, or a compressed chunk's decompressed bytes
// (then `at` is an offset in them; an error names the chunk's byte in the file).
struct Bytes {
  std::ifstream* file = nullptr;
  const std::string* memory = nullptr;
  std::uint64_t chunk_at = 0;  // the chunk record's position in the file, for memory
  bool read(std::uint64_t at, char* out, std::uint64_t n) const {
    if (memory) {
      if (at > memory->size() || n > memory->size() - at) return false;
      std::memcpy(out, memory->data() + at, n);
      return true;
    }
    file->clear();
    file->seekg(static_cast<std::streamoff>(at));
    return static_cast<bool>(file->read(out, static_cast<std::streamsize>(n)));
  }
};

class Walker {
 public:
  explicit Walker(const std::string& path) : path_(path), in_(path, std::ios::binary) {
    if (!in_) throw InputError({path, 0, ""}, "cannot open the bag");
    in_.seekg(0, std::ios::end);
    size_ = static_cast<std::uint64_t>(in_.tellg());
    in_.seekg(0);
    src_.file = &in_;
  }

  void run() {
    char magic[kMagicBytes];
    if (size_ < kMagicBytes || !in_.read(magic, kMagicBytes) ||
        std::memcmp(magic, kMagic, kMagicBytes) != 0) {
      fail(0, "not a ROS bag of format 2.0 (the file does not start with '#ROSBAG V2.0')");
    }
    walk(kMagicBytes, size_, /*top=*/true);
    // rosbag seeks to these positions and reads a record there: each must be
    // where a record starts (else it reads a length out of another record's bytes).
    if (index_pos_ != 0 && record_starts_.count(index_pos_) == 0) {
      fail(index_pos_at_, "index_pos " + std::to_string(index_pos_) + " is not where a record starts");
    }
    for (const auto& [at, pos] : chunk_positions_) {
      const auto r = record_starts_.find(pos);
      if (r == record_starts_.end() || r->second != 0x05) {
        fail(at, "chunk_pos " + std::to_string(pos) + " is not where a chunk record starts");
      }
    }
    // rosbag's connections are the conn_count records it reads from index_pos on
    // (Bag::startReadingVersion200). An index data record for any other
    // connection id made it dereference a connection it never read: a null
    // pointer in readConnectionIndexRecord200 (its "invalid time" message, found
    // by the 10^7 fuzz_rosbag run of 2026-12-22), and in the views after it.
    std::set<std::uint64_t> defined;
    if (index_pos_ != 0) {
      std::uint64_t left = conn_count_;
      for (auto r = record_starts_.find(index_pos_); r != record_starts_.end() && left > 0; ++r, --left) {
        const auto c = connection_ids_.find(r->first);
        if (c != connection_ids_.end()) defined.insert(c->second);
      }
    }
    for (const auto& [at, id] : index_connections_) {
      if (defined.count(id) == 0) {
        fail(at, "index data for connection " + std::to_string(id) + ", which the bag's index section does not define");
      }
    }
  }

 private:
  [[noreturn]] void fail(std::uint64_t at, const std::string& what) const {
    if (src_.memory) {
      throw InputError({path_, 0, "byte " + std::to_string(src_.chunk_at)},
                       "compressed chunk, byte " + std::to_string(at) + " decompressed: " + what);
    }
    throw InputError({path_, 0, "byte " + std::to_string(at)}, what);
  }

  std::uint32_t u32_at(std::uint64_t at) {
    unsigned char b[4];
    if (!src_.read(at, reinterpret_cast<char*>(b), 4)) fail(at, "cannot read a length field");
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
      if (top) {
        record_starts_[at] = code;
      } else {
        chunk_.inner_starts.insert(at - begin);
      }
      if (code == 0x03 && top) check_bag_header(at, fields);
      if (code == 0x05) {
        if (!top) fail(at, "a chunk inside a chunk");
        check_chunk(at, fields, data_at, data_len);
      }
      if (code == 0x04 && top) check_index(at, fields, data_at, data_len);
      // A connection record's data is a connection header, fields like a
      // record header's (ros::Header::parse reads them).
      if (code == 0x07) {
        read_header(data_at, data_len);
        const auto conn = fields.find("conn");
        if (top && conn != fields.end() && conn->second.size() == 4) connection_ids_[at] = le(conn->second);
      }
      if (code == 0x06 && top) {
        const auto cp = fields.find("chunk_pos");
        if (cp == fields.end() || cp->second.size() != 8) fail(at, "a chunk info record without an 8-byte chunk_pos");
        chunk_positions_.emplace_back(at, le(cp->second));
      }
      at = data_at + data_len;
    }
  }

  std::map<std::string, std::string> read_header(std::uint64_t at, std::uint64_t len) {
    std::string h(len, '\0');
    if (len > 0 && !src_.read(at, h.data(), len)) fail(at, "cannot read a record header");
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
    index_pos_ = index_pos;
    index_pos_at_ = at;
    const auto cc = f.find("conn_count");
    if (cc != f.end() && cc->second.size() == 4) conn_count_ = le(cc->second);
  }

  // An index data record (version 1: count entries of a time and an offset into
  // the chunk before it): rosbag reads a message record at each offset.
  void check_index(std::uint64_t at, const std::map<std::string, std::string>& f, std::uint64_t data_at,
                   std::uint64_t data_len) {
    const auto ver = f.find("ver");
    const auto count = f.find("count");
    if (ver == f.end() || ver->second.size() != 4 || le(ver->second) != 1 || count == f.end() ||
        count->second.size() != 4) {
      fail(at, "an index data record without version 1 or a 4-byte count");
    }
    const auto conn = f.find("conn");
    if (conn == f.end() || conn->second.size() != 4) fail(at, "an index data record without a 4-byte conn");
    index_connections_.emplace_back(at, le(conn->second));
    const std::uint64_t n = le(count->second);
    if (n * 12 != data_len) fail(at, "index data of " + std::to_string(n) + " entries in " + std::to_string(data_len) + " bytes");
    if (!chunk_.seen) fail(at, "index data before any chunk");
    for (std::uint64_t e = 0; e < n; ++e) {
      const std::uint64_t offset = u32_at(data_at + 12 * e + 8);
      if (chunk_.inner_starts.count(offset) == 0) fail(data_at + 12 * e + 8, "index offset " + std::to_string(offset) + " is not a record of its chunk");
    }
  }

  void check_chunk(std::uint64_t at, const std::map<std::string, std::string>& f, std::uint64_t data_at,
                   std::uint64_t data_len) {
    const auto c = f.find("compression");
    const auto s = f.find("size");
    if (c == f.end() || s == f.end() || s->second.size() != 4) fail(at, "a chunk without compression or a 4-byte size");
    const std::uint64_t size = le(s->second);
    chunk_ = Chunk{};
    chunk_.seen = true;
    chunk_.compressed = c->second != "none";
    chunk_.size = size;
    if (c->second == "none") {
      if (size != data_len) {
        fail(at, "uncompressed chunk of size " + std::to_string(size) + " holds " + std::to_string(data_len) +
                     " bytes");
      }
      walk(data_at, data_at + data_len, /*top=*/false);
      return;
    }
    if (size > kMaxChunkBytes) {
      fail(at, "compressed chunk declares " + std::to_string(size) + " bytes uncompressed (at most " +
                   std::to_string(kMaxChunkBytes) + ")");
    }
    // Decompressed here, with the library rosbag uses, into a buffer of the
    // declared size (what rosbag allocates), and walked like an uncompressed one:
    // rosbag reads a record at each index offset of the decompressed bytes and
    // trusts its header length (ros::Header::parse then read past the buffer: a
    // fuzz finding, ros/tests/fuzz_regressions/rosbag-asan-bz2-chunk-record-header.bag).
    if (data_len > kMaxChunkBytes) fail(at, "compressed chunk of " + std::to_string(data_len) + " bytes");
    std::string packed(data_len, '\0');
    if (data_len > 0 && !src_.read(data_at, packed.data(), data_len)) fail(at, "cannot read a chunk");
    // Streamed into a buffer that grows with the output (never past size + 1, to
    // see a chunk that decompresses to more than it declares): a declared size
    // alone allocates nothing, so a few bytes declaring 64 MiB cost what they hold.
    std::string plain;
    std::size_t produced = 0;
    auto room = [&]() -> bool {  // more output space; false once past size + 1
      if (plain.size() > size) return false;
      const std::size_t grown = std::min<std::uint64_t>(std::max<std::size_t>(2 * plain.size(), 1 << 16), size + 1);
      plain.resize(grown);
      return true;
    };
    if (c->second == "bz2") {
      bz_stream z{};
      if (BZ2_bzDecompressInit(&z, 0, 0) != BZ_OK) fail(at, "bz2: cannot start the decompression");
      z.next_in = packed.data();
      z.avail_in = static_cast<unsigned int>(data_len);
      int rc = BZ_OK;
      while (rc == BZ_OK) {
        if (produced == plain.size() && !room()) break;
        z.next_out = plain.data() + produced;
        z.avail_out = static_cast<unsigned int>(plain.size() - produced);
        const unsigned int before = z.avail_out, in_before = z.avail_in;
        rc = BZ2_bzDecompress(&z);
        produced += before - z.avail_out;
        if (rc == BZ_OK && z.avail_in == 0 && in_before == 0 && before == z.avail_out) break;  // cut short
      }
      BZ2_bzDecompressEnd(&z);
      if (rc != BZ_STREAM_END && rc != BZ_OK) {
        fail(at, "bz2 chunk does not decompress (bzip2 error " + std::to_string(rc) + ")");
      }
      if (rc != BZ_STREAM_END && produced <= size) fail(at, "bz2 chunk is cut short");
    } else if (c->second == "lz4") {
      roslz4_stream z{};
      z.input_next = packed.data();
      z.input_left = static_cast<int>(data_len);
      if (roslz4_decompressStart(&z) != ROSLZ4_OK) fail(at, "lz4: cannot start the decompression");
      int rc = ROSLZ4_OK;
      for (;;) {
        if (produced == plain.size() && !room()) break;
        z.output_next = plain.data() + produced;
        z.output_left = static_cast<int>(plain.size() - produced);
        const int before = z.output_left, in_before = z.input_left;
        rc = roslz4_decompress(&z);
        produced += static_cast<std::size_t>(before - z.output_left);
        if (rc == ROSLZ4_STREAM_END || (rc < 0 && rc != ROSLZ4_OUTPUT_SMALL)) break;
        if (z.input_left == 0 && in_before == 0 && before == z.output_left) break;  // cut short
      }
      roslz4_decompressEnd(&z);
      if (rc < 0 && rc != ROSLZ4_OUTPUT_SMALL) fail(at, "lz4 chunk does not decompress (lz4 error " + std::to_string(rc) + ")");
      if (rc != ROSLZ4_STREAM_END && produced <= size) fail(at, "lz4 chunk is cut short");
    } else {
      fail(at, "chunk compression " + quote_text(c->second) + " (expected none, bz2 or lz4)");
    }
    if (produced != size) {
      fail(at, produced > size ? "compressed chunk decompresses to more than its declared " + std::to_string(size) + " bytes"
                               : "compressed chunk decompresses to " + std::to_string(produced) + " bytes, not its declared " +
                                     std::to_string(size));
    }
    plain.resize(size);
    const Bytes file = src_;
    src_ = Bytes{nullptr, &plain, at};
    walk(0, size, /*top=*/false);
    src_ = file;
  }

  // The last chunk walked: where its records start (uncompressed), for the
  // index data records after it.
  struct Chunk {
    bool seen = false, compressed = false;  // compressed: walked decompressed
    std::uint64_t size = 0;
    std::set<std::uint64_t> inner_starts;
  };

  std::string path_;
  std::ifstream in_;
  Bytes src_;
  std::uint64_t size_ = 0;
  std::map<std::uint64_t, int> record_starts_;  // top-level records: offset -> op
  std::uint64_t index_pos_ = 0, index_pos_at_ = 0, conn_count_ = 0;
  std::map<std::uint64_t, std::uint64_t> connection_ids_;                  // top-level connection record -> its id
  std::vector<std::pair<std::uint64_t, std::uint64_t>> index_connections_;  // (index data record, its conn)
  std::vector<std::pair<std::uint64_t, std::uint64_t>> chunk_positions_;  // (chunk info record, chunk_pos)
  Chunk chunk_;
};

}  // namespace

void check_bag_structure(const std::string& path) { Walker(path).run(); }

}  // namespace tubewatch::rosbridge
