#pragma once
// The length fields of a ROS bag (format 2.0), checked against the file before
// rosbag reads it.
//
// Why: rosbag::Bag::open trusts a record's header length and allocates it before
// checking it against the file (Bag::readHeader -> Buffer::ensureCapacity): a
// 15 KB input made it allocate 1.16 GB (fuzz/fuzz_rosbag.cpp found it). rosbag is
// Debian's build, so the check belongs in front of it.
//
// The format (http://wiki.ros.org/Bags/Format/2.0): the line "#ROSBAG V2.0\n",
// then records, each a little-endian uint32 header length, the header (fields,
// each a uint32 length and "name=value"), a uint32 data length and the data (for
// a connection record, op 0x07, a connection header: fields again). A
// chunk record (op 0x05) holds records itself: uncompressed ("none"), they are
// walked the same way inside its data; compressed (bz2, lz4), its declared
// uncompressed size (the field `size`, what rosbag allocates to decompress into)
// must be at most kMaxChunkBytes, and it is decompressed here (libbz2, roslz4:
// rosbag's own) to exactly that size and walked the same way. rosbag seeks to positions read from the file
// and reads a record there: the bag header's index_pos and each chunk info's
// chunk_pos must be where a record starts (a chunk for chunk_pos), and each index
// data entry's offset where a record of its chunk starts (compressed: of its
// decompressed bytes). rosbag's connections are the bag header's conn_count
// connection records from index_pos on; each index data record's conn must be one
// of them (rosbag dereferenced the connection of any other id: a null pointer).
//
// What it does not prove: that the records mean anything (rosbag still parses
// them, and its exceptions become InputErrors in read_bag_records). A compressed
// chunk's inside was once left to rosbag, on the belief that it reads within the
// buffer it decompresses into: it does not check a record's header length there
// (ros::Header::parse read past the buffer; the fuzzer's long run of 2026-12-22).
#include <cstdint>
#include <string>

namespace tubewatch::rosbridge {

/// The largest uncompressed chunk accepted: rosbag's default chunk threshold is
/// 768 KiB, and one message larger than that makes one chunk of its own; a flight
/// bag's messages are a few hundred bytes.
inline constexpr std::uint64_t kMaxChunkBytes = 64ull << 20;

/// Throws InputError (file, "byte N", what) at the first length field that does
/// not fit: a header or data length past the end of the file (or of the chunk
/// that holds it), a header field past its header, a compressed chunk declaring
/// more than kMaxChunkBytes, an uncompressed chunk whose size is not its data
/// length, a position (index_pos, chunk_pos, an index offset) that is not where a
/// record starts, or a file that is not a bag of version 2.0. Reads the file once, holding one header at a time.
void check_bag_structure(const std::string& path);

}  // namespace tubewatch::rosbridge
