// SPDX-License-Identifier: Apache-2.0
#include "mcap.hpp"

#include <cstring>

namespace boundloc::mcap {
namespace {

constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
enum Op : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMetadata = 0x0C,
  kDataEnd = 0x0F,
};

struct Out {
  std::vector<std::uint8_t> b;
  void u8(std::uint8_t v) { b.push_back(v); }
  void u16(std::uint16_t v) {
    for (int i = 0; i < 2; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void u64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void str(const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size()));
    b.insert(b.end(), s.begin(), s.end());
  }
  void map(const StringMap& m) {
    Out inner;
    for (const auto& [k, v] : m) {
      inner.str(k);
      inner.str(v);
    }
    u32(static_cast<std::uint32_t>(inner.b.size()));
    b.insert(b.end(), inner.b.begin(), inner.b.end());
  }
};

// Bounds-checked cursor over a record's content.
struct In {
  const std::uint8_t* p;
  std::size_t n, i = 0;
  bool ok = true;
  bool need(std::size_t k) {
    if (!ok || n - i < k) ok = false;
    return ok;
  }
  std::uint64_t uint(int bytes) {
    if (!need(static_cast<std::size_t>(bytes))) return 0;
    std::uint64_t v = 0;
    for (int k = 0; k < bytes; ++k) v |= static_cast<std::uint64_t>(p[i + static_cast<std::size_t>(k)]) << (8 * k);
    i += static_cast<std::size_t>(bytes);
    return v;
  }
  std::string str() {
    const std::uint64_t len = uint(4);
    if (!need(static_cast<std::size_t>(len))) return {};
    std::string s(reinterpret_cast<const char*>(p + i), static_cast<std::size_t>(len));
    i += static_cast<std::size_t>(len);
    return s;
  }
  StringMap map() {
    StringMap m;
    const std::uint64_t len = uint(4);
    if (!need(static_cast<std::size_t>(len))) return m;
    In sub{p + i, static_cast<std::size_t>(len)};
    while (sub.ok && sub.i < sub.n) {
      std::string k = sub.str();
      std::string v = sub.str();
      if (sub.ok) m[k] = v;
    }
    ok = ok && sub.ok;
    i += static_cast<std::size_t>(len);
    return m;
  }
};

}  // namespace

std::uint32_t crc32(const std::uint8_t* data, std::size_t n, std::uint32_t crc) noexcept {
  crc = ~crc;
  for (std::size_t i = 0; i < n; ++i) {
    crc ^= data[i];
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

Writer::~Writer() {
  if (f_ != nullptr) (void)close();
}

bool Writer::open(const std::string& path, const std::string& profile, const std::string& library) {
  f_ = std::fopen(path.c_str(), "wb");
  if (f_ == nullptr) return false;
  ok_ = std::fwrite(kMagic, 1, 8, f_) == 8;
  data_crc_ = crc32(kMagic, 8);
  Out o;
  o.str(profile);
  o.str(library);
  record(kHeader, o.b);
  return ok_;
}

void Writer::record(std::uint8_t op, const std::vector<std::uint8_t>& content, bool in_data) {
  Out h;
  h.u8(op);
  h.u64(content.size());
  ok_ = ok_ && std::fwrite(h.b.data(), 1, h.b.size(), f_) == h.b.size();
  ok_ = ok_ && (content.empty() || std::fwrite(content.data(), 1, content.size(), f_) == content.size());
  if (in_data) {
    data_crc_ = crc32(h.b.data(), h.b.size(), data_crc_);
    data_crc_ = crc32(content.data(), content.size(), data_crc_);
  }
}

std::uint16_t Writer::add_channel(const std::string& topic, const std::string& message_encoding,
                                  const StringMap& metadata) {
  const std::uint16_t id = next_channel_++;
  Out o;
  o.u16(id);
  o.u16(0);  // no schema
  o.str(topic);
  o.str(message_encoding);
  o.map(metadata);
  record(kChannel, o.b);
  return id;
}

void Writer::write_message(std::uint16_t channel, std::uint64_t log_time_ns, const std::uint8_t* data, std::size_t n,
                           std::uint64_t publish_time_ns) {
  Out o;
  o.u16(channel);
  o.u32(seq_[channel]++);
  o.u64(log_time_ns);
  o.u64(publish_time_ns == 0 ? log_time_ns : publish_time_ns);
  o.b.insert(o.b.end(), data, data + n);
  record(kMessage, o.b);
  ++n_messages_;
}

void Writer::write_metadata(const std::string& name, const StringMap& entries) {
  Out o;
  o.str(name);
  o.map(entries);
  record(kMetadata, o.b);
}

bool Writer::close() {
  if (f_ == nullptr) return false;
  Out d;
  d.u32(data_crc_);
  record(kDataEnd, d.b, false);
  Out foot;
  foot.u64(0);  // no summary section
  foot.u64(0);
  foot.u32(0);
  record(kFooter, foot.b, false);
  ok_ = ok_ && std::fwrite(kMagic, 1, 8, f_) == 8;
  ok_ = (std::fclose(f_) == 0) && ok_;
  f_ = nullptr;
  return ok_;
}

bool Reader::open(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) {
    error_ = "cannot open " + path;
    return false;
  }
  std::vector<std::uint8_t> bytes;
  std::uint8_t buf[65536];
  std::size_t k = 0;
  while ((k = std::fread(buf, 1, sizeof buf, f)) > 0) bytes.insert(bytes.end(), buf, buf + k);
  std::fclose(f);
  return parse(bytes);
}

bool Reader::parse(const std::vector<std::uint8_t>& b) {
  channels_.clear();
  messages_.clear();
  metadata_.clear();
  if (b.size() < 16 || std::memcmp(b.data(), kMagic, 8) != 0) {
    error_ = "not an MCAP file (bad leading magic)";
    return false;
  }
  if (std::memcmp(b.data() + b.size() - 8, kMagic, 8) != 0) {
    error_ = "truncated MCAP file (no trailing magic)";
    return false;
  }
  return parse_records(b.data() + 8, b.size() - 16, true, 8);
}

bool Reader::parse_records(const std::uint8_t* p, std::size_t n, bool top_level, std::size_t base) {
  std::size_t i = 0;
  bool footer = false;
  while (i < n) {
    if (n - i < 9) {
      error_ = "record header truncated at offset " + std::to_string(base + i);
      return false;
    }
    const std::uint8_t op = p[i];
    std::uint64_t len = 0;
    for (int k = 0; k < 8; ++k) len |= static_cast<std::uint64_t>(p[i + 1 + static_cast<std::size_t>(k)]) << (8 * k);
    if (len > n - i - 9) {
      error_ = "record length beyond end of file at offset " + std::to_string(base + i);
      return false;
    }
    In in{p + i + 9, static_cast<std::size_t>(len)};
    switch (op) {
      case kHeader:
        profile_ = in.str();
        (void)in.str();
        break;
      case kChannel: {
        Channel c;
        c.id = static_cast<std::uint16_t>(in.uint(2));
        c.schema_id = static_cast<std::uint16_t>(in.uint(2));
        c.topic = in.str();
        c.message_encoding = in.str();
        c.metadata = in.map();
        if (in.ok) channels_[c.id] = c;
        break;
      }
      case kMessage: {
        Message m;
        m.channel_id = static_cast<std::uint16_t>(in.uint(2));
        m.sequence = static_cast<std::uint32_t>(in.uint(4));
        m.log_time_ns = in.uint(8);
        m.publish_time_ns = in.uint(8);
        if (in.ok) {
          m.data.assign(in.p + in.i, in.p + in.n);
          if (channels_.count(m.channel_id) == 0) {
            error_ = "message on undeclared channel " + std::to_string(m.channel_id);
            return false;
          }
          messages_.push_back(std::move(m));
        }
        break;
      }
      case kMetadata: {
        Metadata md;
        md.name = in.str();
        md.entries = in.map();
        if (in.ok) metadata_.push_back(std::move(md));
        break;
      }
      case kChunk: {
        (void)in.uint(8);  // start time
        (void)in.uint(8);  // end time
        (void)in.uint(8);  // uncompressed size
        (void)in.uint(4);  // uncompressed crc
        const std::string compression = in.str();
        const std::uint64_t rl = in.uint(8);
        if (!in.ok || !in.need(static_cast<std::size_t>(rl))) break;
        if (!compression.empty()) {
          ++skipped_;
          break;
        }
        if (!parse_records(in.p + in.i, static_cast<std::size_t>(rl), false, base + i + 9 + in.i)) return false;
        break;
      }
      case kDataEnd: {
        const std::uint32_t want = static_cast<std::uint32_t>(in.uint(4));
        if (in.ok && top_level && want != 0) {
          const std::uint32_t got = crc32(p - 8, i + 8);  // from the leading magic up to this record
          if (got != want) {
            error_ = "data section CRC mismatch";
            return false;
          }
        }
        break;
      }
      case kFooter: footer = true; break;
      default: ++skipped_; break;
    }
    if (!in.ok) {
      error_ = "malformed record (opcode " + std::to_string(op) + ") at offset " + std::to_string(base + i);
      return false;
    }
    i += 9 + static_cast<std::size_t>(len);
    if (footer) break;
  }
  if (top_level && !footer) {
    error_ = "no footer record";
    return false;
  }
  return true;
}

}  // namespace boundloc::mcap
