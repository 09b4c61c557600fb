// A ROS 1 bag (format 2.0) written byte by byte, so that a test can say exactly what each length
// field claims: one chunk (uncompressed, bz2 or lz4) holding the connections and the messages,
// then the index (connection records, one chunk info), as rosbag record lays a bag out.
// Also serialized sensor_msgs/PointCloud2 messages (organized, FLOAT32 x y z) to put in it.
// Test-only: nothing here is checked; the point is to write what a reader must refuse.
#pragma once

#include <bzlib.h>
#include <lz4frame.h>

#include <cstdint>
#include <cstring>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace grasp_test {

inline void put32(std::string& s, uint32_t v) {
  for (int i = 0; i < 4; ++i) s.push_back(char((v >> (8 * i)) & 0xff));
}
inline void put64(std::string& s, uint64_t v) {
  put32(s, uint32_t(v));
  put32(s, uint32_t(v >> 32));
}
inline std::string u32s(uint32_t v) {
  std::string s;
  put32(s, v);
  return s;
}
inline std::string u64s(uint64_t v) {
  std::string s;
  put64(s, v);
  return s;
}
inline void set32(std::string& s, size_t at, uint32_t v) {
  for (int i = 0; i < 4; ++i) s[at + size_t(i)] = char((v >> (8 * i)) & 0xff);
}

// name=value fields, each after its length.
inline std::string fields(const std::vector<std::pair<std::string, std::string>>& f) {
  std::string out;
  for (const auto& [name, value] : f) {
    put32(out, uint32_t(name.size() + 1 + value.size()));
    out += name + "=" + value;
  }
  return out;
}
inline std::string record(const std::string& header, const std::string& data) {
  std::string out;
  put32(out, uint32_t(header.size()));
  out += header;
  put32(out, uint32_t(data.size()));
  return out + data;
}

constexpr const char* kPointCloud2Md5 = "1158d486dd51d683ce2f1be655c3c181";

// A serialized PointCloud2, `width` × `height`, FLOAT32 x y z (point_step 12), every point at
// (u, v, z) for pixel (u, v); `claimed_data` replaces the data's length field when non-zero.
inline std::string cloud_message(uint32_t width, uint32_t height, float z, uint32_t claimed_data = 0) {
  std::string m;
  put32(m, 0);  // seq
  put32(m, 1);  // stamp
  put32(m, 0);
  put32(m, 6);
  m += "camera";
  put32(m, height);
  put32(m, width);
  put32(m, 3);
  const char* names[] = {"x", "y", "z"};
  for (uint32_t i = 0; i < 3; ++i) {
    put32(m, 1);
    m += names[i];
    put32(m, 4 * i);
    m.push_back(7);  // FLOAT32
    put32(m, 1);
  }
  m.push_back(0);  // little-endian
  put32(m, 12);
  put32(m, 12 * width);
  std::string data;
  for (uint32_t v = 0; v < height; ++v)
    for (uint32_t u = 0; u < width; ++u) {
      const float p[3] = {float(u), float(v), z};
      data.append(reinterpret_cast<const char*>(p), sizeof(p));
    }
  put32(m, claimed_data ? claimed_data : uint32_t(data.size()));
  m += data;
  m.push_back(1);  // is_dense
  return m;
}

struct BagMessage {
  uint32_t connection = 0;
  uint32_t sec = 1;
  std::string bytes;
};

struct BagConnection {
  std::string topic, type, md5sum;
};

// Where build() put the fields a test patches.
struct BagLayout {
  size_t chunk = 0;             // the chunk record
  size_t chunk_data_len = 0;    // its data length field
  size_t chunk_size_value = 0;  // its "size" field's value (decompressed bytes)
  size_t index_offsets = 0;     // the first index entry's offset field
  std::vector<size_t> messages; // each message's data length field, within the decompressed chunk
};

inline std::string compress(const std::string& raw, const std::string& how) {
  if (how == "none") return raw;
  std::vector<char> out(raw.size() * 2 + 1024);
  if (how == "bz2") {
    unsigned n = unsigned(out.size());
    if (BZ2_bzBuffToBuffCompress(out.data(), &n, const_cast<char*>(raw.data()), unsigned(raw.size()), 9, 0, 30) != BZ_OK)
      throw std::runtime_error("bz2");
    return std::string(out.data(), n);
  }
  LZ4F_preferences_t prefs;
  std::memset(&prefs, 0, sizeof(prefs));
  prefs.frameInfo.contentChecksumFlag = LZ4F_contentChecksumEnabled;
  prefs.frameInfo.blockMode = LZ4F_blockIndependent;
  out.resize(LZ4F_compressFrameBound(raw.size(), &prefs));
  const size_t n = LZ4F_compressFrame(out.data(), out.size(), raw.data(), raw.size(), &prefs);
  if (LZ4F_isError(n)) throw std::runtime_error("lz4");
  return std::string(out.data(), n);
}

// The whole bag. `layout` says where its length fields are.
inline std::string build_bag(const std::vector<BagConnection>& connections, const std::vector<BagMessage>& messages,
                             const std::string& compression = "none", BagLayout* layout = nullptr) {
  BagLayout l;
  auto connection_record = [&](uint32_t id) {
    const BagConnection& c = connections[id];
    return record(fields({{"op", std::string(1, '\x07')}, {"conn", u32s(id)}, {"topic", c.topic}}),
                  fields({{"topic", c.topic}, {"type", c.type}, {"md5sum", c.md5sum}, {"message_definition", "-"}}));
  };
  std::string raw;
  for (uint32_t id = 0; id < connections.size(); ++id) raw += connection_record(id);
  std::map<uint32_t, std::vector<std::pair<uint32_t, uint32_t>>> index;  // conn → (sec, offset)
  for (const BagMessage& m : messages) {
    index[m.connection].push_back({m.sec, uint32_t(raw.size())});
    const std::string header = fields({{"op", std::string(1, '\x02')}, {"conn", u32s(m.connection)}, {"time", u64s(m.sec)}});
    l.messages.push_back(raw.size() + 4 + header.size());
    raw += record(header, m.bytes);
  }
  const std::string stored = compress(raw, compression);

  std::string bag = "#ROSBAG V2.0\n";
  const size_t header_at = bag.size();
  auto bag_header = [&](uint64_t index_pos) {
    return record(fields({{"op", std::string(1, '\x03')}, {"index_pos", u64s(index_pos)},
                          {"conn_count", u32s(uint32_t(connections.size()))}, {"chunk_count", u32s(1)}}),
                  std::string(64, ' '));
  };
  bag += bag_header(0);  // rewritten with the index's position once it is known
  l.chunk = bag.size();
  const std::string chunk_header =
      fields({{"op", std::string(1, '\x05')}, {"compression", compression}, {"size", u32s(uint32_t(raw.size()))}});
  l.chunk_size_value = l.chunk + 4 + chunk_header.size() - 4;
  l.chunk_data_len = l.chunk + 4 + chunk_header.size();
  bag += record(chunk_header, stored);
  for (const auto& [conn, entries] : index) {
    std::string data;
    for (const auto& [sec, offset] : entries) {
      put32(data, sec);
      put32(data, 0);
      put32(data, offset);
    }
    const std::string header = fields({{"op", std::string(1, '\x04')}, {"ver", u32s(1)}, {"conn", u32s(conn)},
                                       {"count", u32s(uint32_t(entries.size()))}});
    if (l.index_offsets == 0) l.index_offsets = bag.size() + 4 + header.size() + 4 + 8;
    bag += record(header, data);
  }
  const uint64_t index_pos = bag.size();
  for (uint32_t id = 0; id < connections.size(); ++id) bag += connection_record(id);
  std::string counts;
  for (const auto& [conn, entries] : index) {
    put32(counts, conn);
    put32(counts, uint32_t(entries.size()));
  }
  bag += record(fields({{"op", std::string(1, '\x06')}, {"ver", u32s(1)}, {"chunk_pos", u64s(l.chunk)},
                        {"start_time", u64s(0)}, {"end_time", u64s(0)}, {"count", u32s(uint32_t(index.size()))}}),
                counts);
  const std::string header = bag_header(index_pos);
  bag.replace(header_at, header.size(), header);
  if (layout) *layout = l;
  return bag;
}

}  // namespace grasp_test
