#include "h5_object_header.hpp"

#include "h5_detail.hpp"
#include "h5_file_view.hpp"

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <vector>

namespace creepkit::io::detail {

namespace {

constexpr std::uint64_t kMaxBlockBytes = std::uint64_t{1} << 20;  // object header blocks are a few kB
constexpr std::size_t kMaxBlocks = 64;
constexpr unsigned kDataspace = 0x01, kAttribute = 0x0C, kContinuation = 0x10, kSymbolTable = 0x11;

struct Block {
  std::uint64_t addr = 0, size = 0;
};

/// What the messages of an object header say: its continuation blocks and a symbol table's heap address.
struct HeaderScan {
  std::vector<Block> pending;
  std::optional<std::uint64_t> heap;
  const char* corrupt = nullptr;  ///< what is wrong, if anything
};

/// The layout of an object header's messages: version 1 (type 2 bytes, size 2, flags 1, reserved 3) or
/// version 2 (type 1, size 2, flags 1, and a creation order of 2 bytes if the header's flag 0x04 is set).
struct HeaderFormat {
  int version = 1;
  unsigned flags = 0;
  std::size_t message_head() const { return version == 1 ? 8 : ((flags & 0x04) ? 6 : 4); }
};

/// A dataspace message of `size` bytes at p: version 1 (version, rank, flags, 5 reserved) or 2 (version,
/// rank, flags, type), then rank dimensions and, with flag 1, rank maxima (version 1: with flag 2, rank
/// permutation indices), `length_bytes` each. True if it fits.
bool dataspace_fits(const unsigned char* p, std::size_t size, std::size_t length_bytes) {
  if (size < 4) return false;
  const unsigned version = p[0], rank = p[1], flags = p[2];
  if ((version != 1 && version != 2) || rank > H5S_MAX_RANK) return false;
  const std::size_t head = version == 1 ? 8 : 4;
  const std::size_t arrays = 1 + ((flags & 0x01) ? 1 : 0) + ((version == 1 && (flags & 0x02)) ? 1 : 0);
  return head + arrays * rank * length_bytes <= size;
}

/// An attribute message of `size` bytes at p (versions 1–3): version, flags (reserved in version 1), the
/// name, datatype and dataspace sizes (2 bytes each), the name encoding (version 3), then the three fields
/// (each padded to 8 bytes in version 1) and the data. True if the fields fit.
bool attribute_fits(const unsigned char* p, std::size_t size, std::size_t length_bytes) {
  if (size < 8) return false;
  const unsigned version = p[0];
  if (version < 1 || version > 3) return false;
  const auto padded = [version](std::uint64_t n) { return version == 1 ? (n + 7) / 8 * 8 : n; };
  const std::uint64_t name = le(p + 2, 2), type = le(p + 4, 2), space = le(p + 6, 2);
  const std::uint64_t head = version == 3 ? 9 : 8;
  if (name == 0 || head + padded(name) + padded(type) + padded(space) > size) return false;
  const bool shared_space = version > 1 && (p[1] & 0x02);  // a shared-message reference, not a dataspace
  return shared_space || dataspace_fits(p + head + padded(name) + padded(type), space, length_bytes);
}

/// Checks one message's own fields; records continuation blocks and the symbol table's heap.
void scan_message(const FileView& f, unsigned type, const unsigned char* data, std::size_t size, HeaderScan& scan) {
  if (type == kContinuation || type == kSymbolTable) {
    const std::size_t need = type == kContinuation ? f.addr_bytes + f.length_bytes : 2 * f.addr_bytes;
    if (size < need) scan.corrupt = "a continuation or symbol table message is truncated";
    else if (type == kContinuation) scan.pending.push_back({le(data, f.addr_bytes), le(data + f.addr_bytes, f.length_bytes)});
    else scan.heap = le(data + f.addr_bytes, f.addr_bytes);
  } else if (type == kAttribute && !attribute_fits(data, size, f.length_bytes)) {
    scan.corrupt = "an attribute message's fields do not fit in it";
  } else if (type == kDataspace && !dataspace_fits(data, size, f.length_bytes)) {
    scan.corrupt = "a dataspace message's dimensions do not fit in it";
  }
}

/// Walks the messages in b[begin, end). Trailing bytes too few for a message header are the gap version 2
/// allows.
void scan_messages(const FileView& f, const std::vector<unsigned char>& b, std::size_t begin, std::size_t end,
                   HeaderFormat format, HeaderScan& scan) {
  const std::size_t head = format.message_head();
  for (std::size_t p = begin; p < end && end - p >= head && !scan.corrupt;) {
    const unsigned type = format.version == 1 ? static_cast<unsigned>(le(&b[p], 2)) : b[p];
    const std::size_t size = static_cast<std::size_t>(le(&b[p + (format.version == 1 ? 2 : 1)], 2));
    const std::size_t data = p + head;
    if (size > end - data) {
      scan.corrupt = "a message extends past its block";
      return;
    }
    scan_message(f, type, &b[data], size, scan);
    p = data + size;
  }
}

/// The first block of the object header at `addr`: its format, and where its messages lie.
bool read_first_block(FileView& f, std::uint64_t addr, std::vector<unsigned char>& b, HeaderFormat& format,
                      std::size_t& begin, std::size_t& end) {
  if (!f.read_addr(addr, 16, b)) return false;
  std::uint64_t size = 0;
  if (b[0] == 1) {  // version 1: version, reserved, message count (2), reference count (4), size (4), pad (4)
    format.version = 1;
    begin = 16;
    size = le(&b[8], 4);
  } else if (b[0] == 'O' && b[1] == 'H' && b[2] == 'D' && b[3] == 'R' && b[4] == 2) {
    format.version = 2;
    format.flags = b[5];
    begin = 6 + ((format.flags & 0x20) ? 16 : 0) + ((format.flags & 0x10) ? 4 : 0);
    const std::size_t width = std::size_t{1} << (format.flags & 0x03);
    if (!f.read_addr(addr, begin + width, b)) return false;
    size = le(&b[begin], width);
    begin += width;
  } else {
    return false;
  }
  if (size > kMaxBlockBytes || !f.read_addr(addr, begin + static_cast<std::size_t>(size), b)) return false;
  end = begin + static_cast<std::size_t>(size);
  return true;
}

/// Scans the object header at `addr`, continuation blocks included.
HeaderScan scan_header(FileView& f, std::uint64_t addr) {
  std::vector<unsigned char> b;
  HeaderFormat format;
  std::size_t begin = 0, end = 0;
  HeaderScan scan;
  if (!read_first_block(f, addr, b, format, begin, end)) {
    scan.corrupt = "its first block is unreadable";
    return scan;
  }
  scan_messages(f, b, begin, end, format, scan);
  for (std::size_t k = 0; k < scan.pending.size() && !scan.corrupt; ++k) {
    const Block c = scan.pending[k];
    const std::size_t frame = format.version == 1 ? 0 : 4;  // version 2: "OCHK" signature, checksum at the end
    if (k >= kMaxBlocks || c.size > kMaxBlockBytes || c.size < 2 * frame || !f.read_addr(c.addr, c.size, b) ||
        (format.version == 2 && (b[0] != 'O' || b[1] != 'C' || b[2] != 'H' || b[3] != 'K')))
      scan.corrupt = "a continuation block is unreadable";
    else
      scan_messages(f, b, frame, static_cast<std::size_t>(c.size) - frame, format, scan);
  }
  return scan;
}

/// The local heap at `addr` as libhdf5 loads it: "HEAP", version 0, data segment size (length), free
/// list head (length; 1 = none), data segment address (address).
bool heap_fits(FileView& f, std::uint64_t addr) {
  std::vector<unsigned char> b;
  const std::size_t L = f.length_bytes, A = f.addr_bytes;
  if (!f.read_addr(addr, 8 + 2 * L + A, b) || b[0] != 'H' || b[1] != 'E' || b[2] != 'A' || b[3] != 'P' || b[4] != 0)
    return false;
  const std::uint64_t data_size = le(&b[8], L), free_head = le(&b[8 + L], L), data_addr = le(&b[8 + 2 * L], A);
  const std::uint64_t room = f.size - f.base;
  if (data_addr > room || data_size > room - data_addr) return false;
  return free_head == 1 || (free_head <= data_size && 2 * L <= data_size - free_head);
}

}  // namespace

void check_object_header(hid_t obj, const std::string& path) {
  H5Id file(H5Iget_file_id(obj));
  unsigned intent = 0;
  if (file.valid() && H5Fget_intent(file.get(), &intent) >= 0 && (intent & H5F_ACC_RDWR)) return;
  FileView f = open_view(obj, path);
  const std::string where = f.name + ": " + path;
  H5O_info_t info;
  if (H5Oget_info2(obj, &info, H5O_INFO_BASIC) < 0)
    throw std::runtime_error(where + ": cannot read its object header (corrupt file?)");
  const HeaderScan scan = scan_header(f, info.addr);
  if (scan.corrupt) throw std::runtime_error(where + ": corrupt object header: " + scan.corrupt);
  if (info.type == H5O_TYPE_GROUP && scan.heap && !heap_fits(f, *scan.heap))
    throw std::runtime_error(where + ": its local heap (the link names) lies outside the file or is corrupt");
}

}  // namespace creepkit::io::detail
