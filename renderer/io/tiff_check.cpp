#include "tiff_check.h"

#include <zlib.h>

#include <optional>
#include <vector>

namespace kaiten {

namespace {

// The classic TIFF layout (TIFF 6.0, section 2): a header naming the byte order and the first
// IFD's offset; an IFD of 12-byte entries (tag, type, count, value or offset).
class TiffReader {
 public:
  explicit TiffReader(std::span<const std::uint8_t> b) : b_(b), little_(b.size() >= 2 && b[0] == 'I') {}
  std::optional<std::uint32_t> u16(std::uint64_t at) const {
    if (at + 2 > b_.size()) return std::nullopt;
    return little_ ? b_[at] | b_[at + 1] << 8 : b_[at] << 8 | b_[at + 1];
  }
  std::optional<std::uint32_t> u32(std::uint64_t at) const {
    if (at + 4 > b_.size()) return std::nullopt;
    const std::uint32_t a = b_[at], c = b_[at + 1], d = b_[at + 2], e = b_[at + 3];
    return little_ ? a | c << 8 | d << 16 | e << 24 : a << 24 | c << 16 | d << 8 | e;
  }
  // An entry's values of type SHORT (3) or LONG (4), in place or at their offset.
  std::vector<std::uint32_t> values(std::uint64_t entry) const {
    const auto type = u16(entry + 2), count = u32(entry + 4);
    if (!type || !count || (*type != 3 && *type != 4) || *count > (1u << 20)) return {};
    const std::uint64_t size = *type == 3 ? 2 : 4;
    std::uint64_t at = entry + 8;
    if (size * *count > 4) {
      const auto offset = u32(entry + 8);
      if (!offset) return {};
      at = *offset;
    }
    std::vector<std::uint32_t> v;
    for (std::uint32_t i = 0; i < *count; ++i) {
      const auto x = size == 2 ? u16(at + i * size) : u32(at + i * size);
      if (!x) return {};
      v.push_back(*x);
    }
    return v;
  }

 private:
  std::span<const std::uint8_t> b_;
  bool little_;
};

// "" or zlib's word on why the bytes are no whole zlib stream.
std::string inflate_problem(std::span<const std::uint8_t> data) {
  z_stream z{};
  if (inflateInit(&z) != Z_OK) return "";  // no memory for zlib: OpenImageIO's decode says what it says
  z.next_in = const_cast<Bytef*>(data.data());
  z.avail_in = uInt(data.size());
  std::vector<std::uint8_t> out(1 << 16);
  int rc = Z_OK;
  while (rc == Z_OK) {
    z.next_out = out.data(), z.avail_out = uInt(out.size());
    rc = inflate(&z, Z_NO_FLUSH);
    if (rc == Z_BUF_ERROR && z.avail_in == 0) break;  // no more input, and no end of stream
  }
  const std::string msg = z.msg ? z.msg : "";
  inflateEnd(&z);
  if (rc == Z_STREAM_END) return "";
  if (rc == Z_BUF_ERROR || (rc == Z_OK && z.avail_in == 0)) return "it ends before its zip stream does";
  return "its zip data does not inflate (zlib: " + (msg.empty() ? std::string("error ") + std::to_string(rc) : msg) + ")";
}

}  // namespace

std::string tiff_deflate_problem(std::span<const std::uint8_t> b) {
  if (b.size() < 8 || !((b[0] == 'I' && b[1] == 'I') || (b[0] == 'M' && b[1] == 'M'))) return "";
  const TiffReader t(b);
  if (t.u16(2) != 42u) return "";  // BigTIFF (43) is left to libtiff
  const auto ifd = t.u32(4);
  const auto entries = ifd ? t.u16(*ifd) : std::nullopt;
  if (!entries) return "";
  std::vector<std::uint32_t> compression, offsets, counts;
  const char* unit = "strip";
  for (std::uint32_t i = 0; i < *entries; ++i) {
    const std::uint64_t entry = std::uint64_t(*ifd) + 2 + 12 * std::uint64_t(i);
    const auto tag = t.u16(entry);
    if (!tag) return "";
    if (*tag == 259) compression = t.values(entry);
    else if (*tag == 273 || *tag == 324) offsets = t.values(entry), unit = *tag == 273 ? "strip" : "tile";
    else if (*tag == 279 || *tag == 325) counts = t.values(entry);
  }
  if (compression.size() != 1 || (compression[0] != 8 && compression[0] != 32946)) return "";  // Adobe deflate, or the old code
  if (offsets.empty() || offsets.size() != counts.size()) return "";                         // libtiff says what is missing
  for (std::size_t i = 0; i < offsets.size(); ++i) {
    if (std::uint64_t(offsets[i]) + counts[i] > b.size() || counts[i] == 0) continue;  // past the end: libtiff's to say
    if (const std::string why = inflate_problem(b.subspan(offsets[i], counts[i])); !why.empty())
      return std::string(unit) + " " + std::to_string(i + 1) + " of " + std::to_string(offsets.size()) + " (at byte " + std::to_string(offsets[i]) +
             "): " + why;
  }
  return "";
}

}  // namespace kaiten
