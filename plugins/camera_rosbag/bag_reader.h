// A ROS 1 bag (format 2.0) read with every length it claims checked against the bytes present.
// rosbag_storage trusts them: a record header or chunk length of ~4 GiB makes it reallocate
// that much (and under a memory limit its assert aborts the host), and a message offset is read
// wherever the index points. This reader walks the file's records, the index and the chunks it
// needs, and allocates for a claim only what the file (or a chunk's decompressed bytes) backs.
//
// Memory: the connection and index records (about 24 bytes per message) and one chunk at a time,
// decompressed; a compressed chunk grows as its bytes come out, up to the size it claims and at
// most kMaxChunkBytes.
// Errors: every function throws BagError, whose message names the record and the cause.
// Not thread-safe: one reader per thread.
#pragma once

#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace grasp::rosbag_reader {

struct BagError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Largest decompressed chunk read. rosbag record writes chunks of 768 KiB; a chunk holds one
// message larger than that whole, and a 1920 × 1080 cloud of 32-byte points is 66 MB.
constexpr uint32_t kMaxChunkBytes = 128u << 20;

// One connection (a topic's publisher) as the bag's index lists it.
struct Connection {
  uint32_t id = 0;
  std::string topic, type, md5sum;
};

// Where one message is: its chunk and its record's offset in the decompressed chunk.
struct Entry {
  uint64_t time_ns = 0;  // receipt time, nanoseconds since the epoch
  uint64_t chunk = 0;    // the chunk record's position in the file
  uint32_t offset = 0;
  uint32_t connection = 0;
};

class BagReader {
 public:
  // Opens `path` and reads its index (connections, chunk infos, each chunk's index records).
  explicit BagReader(const std::string& path);
  ~BagReader();
  BagReader(const BagReader&) = delete;
  BagReader& operator=(const BagReader&) = delete;

  const std::vector<Connection>& connections() const { return connections_; }
  // The messages on `topic`, in time order (ties in the order recorded).
  std::vector<Entry> messages(const std::string& topic) const;
  // The connection `e` came through.
  const Connection& connection(const Entry& e) const;
  // The serialized message at `e`: `size` bytes at the returned pointer, valid until the next
  // read. The chunk holding it is decompressed when it is not the last one read.
  const uint8_t* read(const Entry& e, size_t& size);

 private:
  struct Chunk {
    uint64_t data = 0;  // file position of the chunk's data
    uint32_t stored = 0, size = 0;
    int compression = 0;  // 0 none, 1 bz2, 2 lz4
  };
  void load(uint64_t chunk_pos);

  std::string path_;
  int fd_ = -1;
  uint64_t file_size_ = 0;
  std::vector<Connection> connections_;
  std::map<uint32_t, size_t> connection_index_;
  std::map<uint64_t, Chunk> chunks_;
  std::vector<Entry> entries_;
  uint64_t loaded_ = ~uint64_t(0);
  std::vector<uint8_t> chunk_;
};

}  // namespace grasp::rosbag_reader
