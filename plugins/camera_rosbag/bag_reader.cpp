#include "bag_reader.h"

#include <bzlib.h>
#include <fcntl.h>
#include <lz4frame.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <memory>

namespace grasp::rosbag_reader {
namespace {

// The record ops of bag format 2.0 (wiki.ros.org/Bags/Format/2.0).
constexpr uint8_t kMessageData = 0x02, kBagHeader = 0x03, kIndexData = 0x04, kChunk = 0x05, kChunkInfo = 0x06,
                  kConnection = 0x07;
// A record header holds a few short fields (op, topic, conn, time, compression, size ...).
constexpr uint32_t kMaxHeaderBytes = 64u << 10;
// A connection's data is its connection header: type, md5sum, the full message definition.
constexpr uint32_t kMaxConnectionBytes = 4u << 20;

using Fields = std::map<std::string, std::string>;

[[noreturn]] void bad(const std::string& message) { throw BagError(message); }

uint32_t le32(const uint8_t* p) { return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24; }
uint64_t le64(const uint8_t* p) { return uint64_t(le32(p)) | uint64_t(le32(p + 4)) << 32; }

// name=value fields, each after its u32 length; every length within the `n` bytes.
Fields parse_fields(const uint8_t* p, size_t n, const std::string& what) {
  Fields fields;
  while (n > 0) {
    if (n < 4) bad(what + ": a field's length is cut off");
    const uint32_t len = le32(p);
    p += 4;
    n -= 4;
    if (len > n) bad(what + ": a field claims " + std::to_string(len) + " bytes; " + std::to_string(n) + " are left");
    const uint8_t* eq = static_cast<const uint8_t*>(std::memchr(p, '=', len));
    if (eq == nullptr || eq == p) bad(what + ": a field has no name=value");
    std::string name(reinterpret_cast<const char*>(p), size_t(eq - p));
    if (!fields.emplace(name, std::string(reinterpret_cast<const char*>(eq + 1), len - size_t(eq - p) - 1)).second)
      bad(what + ": field '" + name + "' appears twice");
    p += len;
    n -= len;
  }
  return fields;
}

const std::string& field(const Fields& f, const char* name, const std::string& what) {
  const auto it = f.find(name);
  if (it == f.end()) bad(what + " has no '" + name + "' field");
  return it->second;
}
uint32_t field32(const Fields& f, const char* name, const std::string& what) {
  const std::string& v = field(f, name, what);
  if (v.size() != 4) bad(what + ": field '" + name + "' is " + std::to_string(v.size()) + " bytes, not 4");
  return le32(reinterpret_cast<const uint8_t*>(v.data()));
}
uint64_t field64(const Fields& f, const char* name, const std::string& what) {
  const std::string& v = field(f, name, what);
  if (v.size() != 8) bad(what + ": field '" + name + "' is " + std::to_string(v.size()) + " bytes, not 8");
  return le64(reinterpret_cast<const uint8_t*>(v.data()));
}
uint8_t op(const Fields& f, const std::string& what) {
  const std::string& v = field(f, "op", what);
  if (v.size() != 1) bad(what + ": field 'op' is not one byte");
  return uint8_t(v[0]);
}
void expect_op(const Fields& f, uint8_t want, const std::string& what) {
  const uint8_t got = op(f, what);
  if (got != want) bad(what + " has op " + std::to_string(got) + ", expected " + std::to_string(want));
}

std::string at(uint64_t pos) { return " at byte " + std::to_string(pos); }

}  // namespace

namespace {

// One record of the file: its header's fields and where its data lies (data_len checked to lie
// within the file).
struct Record {
  Fields fields;
  uint64_t data = 0;
  uint32_t data_len = 0;
  uint64_t end = 0;
};

class File {
 public:
  File(int fd, uint64_t size, const std::string& path) : fd_(fd), size_(size), path_(path) {}

  void read(uint64_t pos, size_t n, void* out) const {
    if (pos > size_ || n > size_ - pos)
      bad("bag '" + path_ + "': " + std::to_string(n) + " bytes" + at(pos) + " lie past its end (" +
          std::to_string(size_) + " bytes; truncated?)");
    auto* dst = static_cast<uint8_t*>(out);
    while (n > 0) {
      const ssize_t got = ::pread(fd_, dst, n, off_t(pos));
      if (got < 0 && errno == EINTR) continue;
      if (got <= 0) bad("bag '" + path_ + "' cannot be read" + at(pos) + ": " + (got < 0 ? std::strerror(errno) : "it ended"));
      dst += got;
      pos += uint64_t(got);
      n -= size_t(got);
    }
  }
  uint32_t u32(uint64_t pos) const {
    uint8_t b[4];
    read(pos, 4, b);
    return le32(b);
  }

  Record record(uint64_t pos, const std::string& what) const {
    const std::string where = "bag '" + path_ + "': " + what + at(pos);
    if (pos > size_ || size_ - pos < 8) bad(where + " is cut off by the end of the file");
    const uint32_t header_len = u32(pos);
    if (header_len > kMaxHeaderBytes || header_len > size_ - pos - 8)
      bad(where + " claims a header of " + std::to_string(header_len) + " bytes (the file has " +
          std::to_string(size_ - pos - 8) + " after it; a record header holds a few short fields)");
    std::vector<uint8_t> header(header_len);
    read(pos + 4, header_len, header.data());
    Record r;
    r.fields = parse_fields(header.data(), header.size(), where);
    r.data_len = u32(pos + 4 + header_len);
    r.data = pos + 8 + header_len;
    if (r.data_len > size_ - r.data)
      bad(where + " claims " + std::to_string(r.data_len) + " bytes of data; the file has " +
          std::to_string(size_ - r.data) + " after its header");
    r.end = r.data + r.data_len;
    return r;
  }
  std::vector<uint8_t> data(const Record& r) const {
    std::vector<uint8_t> out(r.data_len);  // within the file: checked by record()
    read(r.data, r.data_len, out.data());
    return out;
  }

 private:
  int fd_;
  uint64_t size_;
  const std::string& path_;
};

// Makes room after `produced` bytes, doubling up to `cap`; full at `cap` means more than claimed.
void grow(std::vector<uint8_t>& out, size_t produced, size_t cap, const std::string& where) {
  if (produced < out.size()) return;
  if (out.size() == cap) bad(where + " decompresses to more than the " + std::to_string(cap - 1) + " bytes it claims");
  out.resize(std::min(cap, out.size() * 2));
}

void decompress_bz2(const std::vector<uint8_t>& in, uint32_t size, std::vector<uint8_t>& out, const std::string& where) {
  bz_stream s;
  std::memset(&s, 0, sizeof(s));
  if (BZ2_bzDecompressInit(&s, 0, 0) != BZ_OK) bad(where + ": bzip2 cannot start");
  struct End {
    bz_stream* s;
    ~End() { BZ2_bzDecompressEnd(s); }
  } end{&s};
  s.next_in = const_cast<char*>(reinterpret_cast<const char*>(in.data()));
  s.avail_in = unsigned(in.size());
  // The buffer grows as bytes come out: a claim of 128 MiB over 100 bytes allocates what they
  // make. One byte over the claim is room to see that the data holds more.
  const size_t cap = size_t(size) + 1;
  out.resize(std::min(cap, std::max<size_t>(in.size() * 4, 1 << 16)));
  size_t produced = 0;
  for (;;) {
    grow(out, produced, cap, where);
    s.next_out = reinterpret_cast<char*>(out.data() + produced);
    s.avail_out = unsigned(out.size() - produced);
    const unsigned before = s.avail_out;
    const int rc = BZ2_bzDecompress(&s);
    produced += before - s.avail_out;
    if (rc == BZ_STREAM_END) break;
    if (rc != BZ_OK) bad(where + ": its bzip2 data is damaged (code " + std::to_string(rc) + ")");
    if (before == s.avail_out && s.avail_in == 0) bad(where + ": its bzip2 data ends early");
  }
  if (produced != size)
    bad(where + " decompresses to " + std::to_string(produced) + " bytes; it claims " + std::to_string(size));
  out.resize(produced);
}

void decompress_lz4(const std::vector<uint8_t>& in, uint32_t size, std::vector<uint8_t>& out, const std::string& where) {
  LZ4F_dctx* ctx = nullptr;
  if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION))) bad(where + ": lz4 cannot start");
  const std::unique_ptr<LZ4F_dctx, decltype(&LZ4F_freeDecompressionContext)> hold(ctx, LZ4F_freeDecompressionContext);
  const size_t cap = size_t(size) + 1;
  out.resize(std::min(cap, std::max<size_t>(in.size() * 4, 1 << 16)));
  size_t consumed = 0, produced = 0;
  for (;;) {
    grow(out, produced, cap, where);
    size_t dst = out.size() - produced, src = in.size() - consumed;
    const size_t hint = LZ4F_decompress(ctx, out.data() + produced, &dst, in.data() + consumed, &src, nullptr);
    if (LZ4F_isError(hint)) bad(where + ": its lz4 data is damaged (" + LZ4F_getErrorName(hint) + ")");
    produced += dst;
    consumed += src;
    if (hint == 0) break;  // the frame is complete, its checksum verified
    if (consumed == in.size() && dst == 0) bad(where + ": its lz4 data ends early");
  }
  if (produced != size)
    bad(where + " decompresses to " + std::to_string(produced) + " bytes; it claims " + std::to_string(size));
  out.resize(produced);
}

}  // namespace

BagReader::BagReader(const std::string& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);  // a FIFO does not block the open
  if (fd_ < 0) bad("bag '" + path + "' cannot be opened: " + std::strerror(errno));
  struct stat st;
  if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd_);
    bad("bag '" + path + "' is not a regular file");
  }
  file_size_ = uint64_t(st.st_size);
  try {
    const File file(fd_, file_size_, path_);
    const std::string name = "bag '" + path + "'";
    char magic[13];
    if (file_size_ < sizeof(magic)) bad(name + " is not a ROS bag (it is " + std::to_string(file_size_) + " bytes long)");
    file.read(0, sizeof(magic), magic);
    if (std::memcmp(magic, "#ROSBAG V", 9) != 0) bad(name + " is not a ROS bag (it does not start with #ROSBAG)");
    if (std::memcmp(magic, "#ROSBAG V2.0\n", 13) != 0)
      bad(name + " is not in bag format 2.0 (the format of ROS 1 since 2010); play it with `rosbag play` and record it again");

    const Record header = file.record(13, "the bag header");
    const std::string bag_header = name + "'s header";
    expect_op(header.fields, kBagHeader, bag_header);
    const auto encryptor = header.fields.find("encryptor");
    if (encryptor != header.fields.end() && !encryptor->second.empty())
      bad(name + " is encrypted (" + encryptor->second + "): decrypt it with `rosbag decrypt` first");
    const uint64_t index_pos = field64(header.fields, "index_pos", bag_header);
    const uint32_t connection_count = field32(header.fields, "conn_count", bag_header);
    const uint32_t chunk_count = field32(header.fields, "chunk_count", bag_header);
    if (index_pos == 0) bad(name + " has no index (its recording was cut off): run `rosbag reindex` on it");
    if (index_pos < header.end || index_pos >= file_size_)
      bad(name + "'s index position " + std::to_string(index_pos) + " is not within the file (" +
          std::to_string(file_size_) + " bytes)");

    // The index: every connection, then every chunk's info. Each record takes at least 8 bytes
    // of the file, so the counts cannot make these loops outrun it.
    uint64_t pos = index_pos;
    for (uint32_t i = 0; i < connection_count; ++i) {
      const Record r = file.record(pos, "connection record " + std::to_string(i));
      const std::string what = name + ": connection record " + std::to_string(i);
      expect_op(r.fields, kConnection, what);
      Connection c;
      c.id = field32(r.fields, "conn", what);
      c.topic = field(r.fields, "topic", what);
      if (r.data_len > kMaxConnectionBytes)
        bad(what + "'s connection header claims " + std::to_string(r.data_len) + " bytes (at most " +
            std::to_string(kMaxConnectionBytes >> 20) + " MiB)");
      const std::vector<uint8_t> data = file.data(r);
      const Fields connection = parse_fields(data.data(), data.size(), what + "'s connection header");
      c.type = field(connection, "type", what);
      c.md5sum = field(connection, "md5sum", what);
      if (connection_index_.emplace(c.id, connections_.size()).second) connections_.push_back(c);
      pos = r.end;
    }
    std::vector<std::pair<uint64_t, uint32_t>> chunk_infos;  // chunk position, its connections
    for (uint32_t i = 0; i < chunk_count; ++i) {
      const Record r = file.record(pos, "chunk info " + std::to_string(i));
      const std::string what = name + ": chunk info " + std::to_string(i);
      expect_op(r.fields, kChunkInfo, what);
      if (field32(r.fields, "ver", what) != 1) bad(what + " is not of version 1");
      const uint32_t count = field32(r.fields, "count", what);
      if (uint64_t(count) * 8 != r.data_len) bad(what + " lists " + std::to_string(count) + " connections in " +
                                                 std::to_string(r.data_len) + " bytes (8 each)");
      chunk_infos.emplace_back(field64(r.fields, "chunk_pos", what), count);
      pos = r.end;
    }

    // Each chunk's header and the index records after it.
    for (const auto& [chunk_pos, connections] : chunk_infos) {
      const std::string what = name + ": the chunk" + at(chunk_pos);
      if (chunk_pos >= index_pos) bad(what + " lies in or after the index");
      const Record r = file.record(chunk_pos, "a chunk");
      expect_op(r.fields, kChunk, what);
      Chunk c;
      c.data = r.data;
      c.stored = r.data_len;
      c.size = field32(r.fields, "size", what);
      const std::string& compression = field(r.fields, "compression", what);
      if (compression == "none") c.compression = 0;
      else if (compression == "bz2") c.compression = 1;
      else if (compression == "lz4") c.compression = 2;
      else bad(what + " has compression '" + compression + "' (none, bz2 and lz4 are read)");
      if (c.compression == 0 && c.size != c.stored)
        bad(what + " is uncompressed but claims " + std::to_string(c.size) + " bytes over " + std::to_string(c.stored));
      if (c.size > kMaxChunkBytes)
        bad(what + " claims " + std::to_string(c.size) + " bytes decompressed (at most " +
            std::to_string(kMaxChunkBytes >> 20) + " MiB are read)");
      chunks_[chunk_pos] = c;
      uint64_t p = r.end;
      for (uint32_t k = 0; k < connections; ++k) {
        const Record ix = file.record(p, "an index record");
        const std::string iwhat = what + ", index record " + std::to_string(k);
        expect_op(ix.fields, kIndexData, iwhat);
        if (field32(ix.fields, "ver", iwhat) != 1) bad(iwhat + " is not of version 1");
        const uint32_t conn = field32(ix.fields, "conn", iwhat);
        const uint32_t count = field32(ix.fields, "count", iwhat);
        if (connection_index_.count(conn) == 0) bad(iwhat + " names connection " + std::to_string(conn) + ", which the bag does not list");
        if (uint64_t(count) * 12 != ix.data_len)
          bad(iwhat + " lists " + std::to_string(count) + " messages in " + std::to_string(ix.data_len) + " bytes (12 each)");
        const std::vector<uint8_t> entries = file.data(ix);
        for (uint32_t m = 0; m < count; ++m) {
          const uint8_t* e = entries.data() + size_t(m) * 12;
          Entry entry;
          const uint32_t nsec = le32(e + 4);
          if (nsec >= 1000000000u) bad(iwhat + ": message " + std::to_string(m) + " has " + std::to_string(nsec) + " ns");
          entry.time_ns = uint64_t(le32(e)) * 1000000000u + nsec;
          entry.chunk = chunk_pos;
          entry.offset = le32(e + 8);
          entry.connection = conn;
          if (uint64_t(entry.offset) + 8 > c.size)
            bad(iwhat + ": message " + std::to_string(m) + "'s offset " + std::to_string(entry.offset) +
                " lies outside the chunk's " + std::to_string(c.size) + " bytes");
          entries_.push_back(entry);
        }
        p = ix.end;
      }
    }
  } catch (...) {
    ::close(fd_);
    throw;
  }
}

BagReader::~BagReader() { ::close(fd_); }

std::vector<Entry> BagReader::messages(const std::string& topic) const {
  std::vector<Entry> out;
  for (const Entry& e : entries_)
    if (connections_[connection_index_.at(e.connection)].topic == topic) out.push_back(e);
  std::stable_sort(out.begin(), out.end(), [](const Entry& a, const Entry& b) { return a.time_ns < b.time_ns; });
  return out;
}

const Connection& BagReader::connection(const Entry& e) const { return connections_[connection_index_.at(e.connection)]; }

void BagReader::load(uint64_t chunk_pos) {
  if (loaded_ == chunk_pos) return;
  const Chunk& c = chunks_.at(chunk_pos);
  const std::string where = "bag '" + path_ + "': the chunk" + at(chunk_pos);
  const File file(fd_, file_size_, path_);
  loaded_ = ~uint64_t(0);
  if (c.compression == 0) {
    chunk_.resize(c.stored);
    file.read(c.data, c.stored, chunk_.data());
  } else {
    std::vector<uint8_t> stored(c.stored);
    file.read(c.data, c.stored, stored.data());
    if (c.compression == 1) decompress_bz2(stored, c.size, chunk_, where);
    else decompress_lz4(stored, c.size, chunk_, where);
  }
  loaded_ = chunk_pos;
}

const uint8_t* BagReader::read(const Entry& e, size_t& size) {
  load(e.chunk);
  const std::string where = "bag '" + path_ + "': the message at offset " + std::to_string(e.offset) + " of the chunk" + at(e.chunk);
  const size_t n = chunk_.size();
  size_t pos = e.offset;  // + 8 <= n: checked when the index was read
  const uint32_t header_len = le32(chunk_.data() + pos);
  if (header_len > n - pos - 8) bad(where + " claims a header of " + std::to_string(header_len) + " bytes, past the chunk's end");
  const Fields fields = parse_fields(chunk_.data() + pos + 4, header_len, where);
  expect_op(fields, kMessageData, where);
  if (field32(fields, "conn", where) != e.connection) bad(where + " is not on the connection its index names");
  pos += 4 + header_len;
  const uint32_t data_len = le32(chunk_.data() + pos);
  pos += 4;
  if (data_len > n - pos) bad(where + " claims " + std::to_string(data_len) + " bytes, past the chunk's end");
  size = data_len;
  return chunk_.data() + pos;
}

}  // namespace grasp::rosbag_reader
