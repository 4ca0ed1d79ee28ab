#pragma once
// Private: raw little-endian reads of an open HDF5 file, for the checks libhdf5 1.10 leaves out on
// untrusted files (h5_vlen_check.hpp, h5_group_heap.hpp). Addresses are relative to the HDF5 base address
// (after any user block), as the file format stores them (HDF5 File Format Specification, II.A).
#include <hdf5.h>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace creepkit::io::detail {

/// Little-endian unsigned integer of `n` (<= 8) bytes at p.
std::uint64_t le(const unsigned char* p, std::size_t n);

struct FileView {
  std::ifstream in;
  std::string name;        ///< the file's path, as libhdf5 opened it
  std::uint64_t size = 0;  ///< the file's size in bytes
  std::uint64_t base = 0;  ///< the base address (the user block's size)
  std::size_t addr_bytes = 8, length_bytes = 8;

  /// Reads n bytes at file offset `at` (absolute); false if they are not all inside the file.
  bool read(std::uint64_t at, std::size_t n, std::vector<unsigned char>& out);
  /// Reads n bytes at HDF5 address `addr` (relative to the base address).
  bool read_addr(std::uint64_t addr, std::size_t n, std::vector<unsigned char>& out);
};

/// Reopens the file `obj` belongs to for raw reads, with its address and length sizes and base address.
/// Throws std::runtime_error "<where>: ..." if the file's layout cannot be read.
FileView open_view(hid_t obj, const std::string& where);

}  // namespace creepkit::io::detail
