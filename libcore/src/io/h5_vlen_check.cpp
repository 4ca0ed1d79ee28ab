#include "h5_vlen_check.hpp"

#include "h5_detail.hpp"
#include "h5_file_view.hpp"

#include <cstdint>
#include <map>
#include <stdexcept>
#include <vector>

namespace creepkit::io::detail {

namespace {

/// Object index → size of one global-heap collection, parsed as libhdf5's H5HG__cache_heap_deserialize
/// does (a later object with the same index replaces an earlier one). Empty on a corrupt collection.
std::map<std::uint64_t, std::uint64_t> collection_objects(FileView& f, std::uint64_t addr) {
  std::vector<unsigned char> b;
  const std::size_t head = 8 + f.length_bytes;
  if (!f.read_addr(addr, head, b) || b[0] != 'G' || b[1] != 'C' || b[2] != 'O' || b[3] != 'L' || b[4] != 1) return {};
  const std::uint64_t size = le(&b[8], f.length_bytes);
  if (size < head || !f.read_addr(addr, size, b)) return {};
  std::map<std::uint64_t, std::uint64_t> objects;
  const std::size_t obj_head = 8 + f.length_bytes;
  std::uint64_t p = head;
  while (p < size) {
    if (size - p < obj_head) break;  // too small for an object header: free space
    const std::uint64_t idx = le(&b[p], 2), osize = le(&b[p + 8], f.length_bytes);
    const std::uint64_t need = idx > 0 ? obj_head + ((osize + 7) / 8) * 8 : osize;
    if (osize > size || need == 0 || need > size - p || (idx > 0 && obj_head + osize > size - p)) return {};
    if (idx > 0) objects[idx] = osize;
    p += need;
  }
  objects[0] = 0;  // marks a parsed collection (index 0 is free space, never an element's object)
  return objects;
}

}  // namespace

void check_vl_strings(hid_t dset, std::size_t n_elements, const std::string& where) {
  if (n_elements == 0) return;
  const haddr_t offset = H5Dget_offset(dset);
  // Without contiguous storage (compact, chunked, or never written, which reads the fill value: a VL
  // element of its own, pointing into a global heap) the elements cannot be found to be checked.
  if (offset == HADDR_UNDEF)
    throw std::runtime_error(where + ": variable-length strings not stored contiguously in the file are not read "
                                     "(their heap references cannot be checked)");
  FileView f = open_view(dset, where);
  const std::size_t element = 4 + f.addr_bytes + 4;
  std::vector<unsigned char> raw;
  if (n_elements > f.size / element || !f.read(offset, n_elements * element, raw))
    throw std::runtime_error(where + ": string elements outside the file (corrupt file?)");
  std::map<std::uint64_t, std::map<std::uint64_t, std::uint64_t>> parsed;
  for (std::size_t k = 0; k < n_elements; ++k) {
    const unsigned char* e = &raw[k * element];
    const std::uint64_t length = le(e, 4), addr = le(e + 4, f.addr_bytes), idx = le(e + 4 + f.addr_bytes, 4);
    // An empty string as libhdf5 writes it refers to no heap object; any other reference is read, whatever
    // the length says (a length of 0 pointing at a 4 GB object made libhdf5 copy 4 GB).
    if (length == 0 && addr == 0 && idx == 0) continue;
    auto it = parsed.find(addr);
    if (it == parsed.end()) it = parsed.emplace(addr, collection_objects(f, addr)).first;
    const auto obj = it->second.find(idx);
    // libhdf5 allocates `length` bytes, then copies the object: both must agree (they do for any string
    // libhdf5 wrote), which also bounds the allocation by the collection, so by the file.
    if (it->second.empty() || idx == 0 || obj == it->second.end() || obj->second != length)
      throw std::runtime_error(where + ": string " + std::to_string(k) + " points to a corrupt global heap object");
  }
}

}  // namespace creepkit::io::detail
