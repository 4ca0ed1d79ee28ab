#include "h5_group_heap.hpp"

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
constexpr unsigned kContinuation = 0x10, kSymbolTable = 0x11;

struct Block {
  std::uint64_t addr = 0, size = 0;
};

/// What the messages of an object header say: its continuation blocks and a symbol table's heap address.
struct HeaderScan {
  std::vector<Block> pending;
  std::optional<std::uint64_t> heap;
  bool corrupt = false;
};

/// The layout of an object header's messages: version 1 (type 2 bytes, size 2, flags 1, reserved 3) or
/// version 2 (type 1, size 2, flags 1, and a creation order of 2 bytes if the header's flag 0x04 is set).
struct HeaderFormat {
  int version = 1;
  unsigned flags = 0;
  std::size_t message_head() const { return version == 1 ? 8 : ((flags & 0x04) ? 6 : 4); }
};

/// Walks the messages in b[begin, end). Trailing bytes too few for a message header are the gap version 2
/// allows.
void scan_messages(const FileView& f, const std::vector<unsigned char>& b, std::size_t begin, std::size_t end,
                   HeaderFormat format, HeaderScan& scan) {
  const int version = format.version;
  const std::size_t head = format.message_head();
  std::size_t p = begin;
  while (p < end) {
    if (end - p < head) break;
    const unsigned type = version == 1 ? static_cast<unsigned>(le(&b[p], 2)) : b[p];
    const std::size_t size = static_cast<std::size_t>(le(&b[p + (version == 1 ? 2 : 1)], 2));
    const std::size_t data = p + head;
    if (size > end - data) {
      scan.corrupt = true;
      return;
    }
    if (type == kContinuation || type == kSymbolTable) {
      const std::size_t need = type == kContinuation ? f.addr_bytes + f.length_bytes : 2 * f.addr_bytes;
      if (size < need) {
        scan.corrupt = true;
        return;
      }
      if (type == kContinuation)
        scan.pending.push_back({le(&b[data], f.addr_bytes), le(&b[data + f.addr_bytes], f.length_bytes)});
      else
        scan.heap = le(&b[data + f.addr_bytes], f.addr_bytes);
    }
    p = data + size;
  }
}

/// The first block of the object header at `addr`: its version (1 or 2), and where its messages lie.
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
    const unsigned flags = b[5];
    begin = 6 + ((flags & 0x20) ? 16 : 0) + ((flags & 0x10) ? 4 : 0);
    const std::size_t width = std::size_t{1} << (flags & 0x03);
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

/// The local heap address of the symbol table message in the object header at `addr`, if any.
/// nullopt with `corrupt` false: a group without a symbol table (new-style).
std::optional<std::uint64_t> symbol_table_heap(FileView& f, std::uint64_t addr, bool& corrupt) {
  std::vector<unsigned char> b;
  HeaderFormat format;
  std::size_t begin = 0, end = 0;
  HeaderScan scan;
  corrupt = !read_first_block(f, addr, b, format, begin, end);
  if (corrupt) return std::nullopt;
  scan_messages(f, b, begin, end, format, scan);
  const int version = format.version;
  for (std::size_t k = 0; k < scan.pending.size() && !scan.corrupt; ++k) {
    const Block c = scan.pending[k];
    const std::size_t frame = version == 1 ? 0 : 4;  // version 2: "OCHK" signature, checksum at the end
    if (k >= kMaxBlocks || c.size > kMaxBlockBytes || c.size < 2 * frame || !f.read_addr(c.addr, c.size, b) ||
        (version == 2 && (b[0] != 'O' || b[1] != 'C' || b[2] != 'H' || b[3] != 'K')))
      scan.corrupt = true;
    else
      scan_messages(f, b, frame, static_cast<std::size_t>(c.size) - frame, format, scan);
  }
  corrupt = scan.corrupt;
  return scan.heap;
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

void check_group_heap(hid_t group, const std::string& path) {
  H5Id file(H5Iget_file_id(group));
  unsigned intent = 0;
  if (file.valid() && H5Fget_intent(file.get(), &intent) >= 0 && (intent & H5F_ACC_RDWR)) return;
  FileView f = open_view(group, "group " + path);
  const std::string where = f.name + ": group " + path;
  H5O_info_t info;
  if (H5Oget_info2(group, &info, H5O_INFO_BASIC) < 0)
    throw std::runtime_error(where + ": cannot read its object header (corrupt file?)");
  if (info.type != H5O_TYPE_GROUP) return;
  bool corrupt = false;
  const std::optional<std::uint64_t> heap = symbol_table_heap(f, info.addr, corrupt);
  if (corrupt) throw std::runtime_error(where + ": its object header is corrupt");
  if (heap && !heap_fits(f, *heap))
    throw std::runtime_error(where + ": its local heap (the link names) lies outside the file or is corrupt");
}

}  // namespace creepkit::io::detail
