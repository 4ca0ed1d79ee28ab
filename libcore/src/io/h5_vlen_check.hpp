#pragma once
// Private: the bounds check libhdf5 1.10 leaves out when it reads variable-length strings. A VL element
// on disk is (length, global-heap collection address, object index); libhdf5's H5HG_read copies the
// object size its heap collection claims, unchecked against the collection or the element's length, so a
// corrupt global heap made it copy out of bounds. check_vl_strings parses the collections the elements
// point to (docs/file-format.md, HDF5 File Format Specification III.E "Global Heap") the way libhdf5
// does and requires: a "GCOL" collection inside the file, every object of it inside the collection, the
// element's object present, and its size equal to the element's length (libhdf5 allocates the length,
// unbounded: a corrupt length of 2^31 made it allocate 2 GB for one string).
#include <hdf5.h>

#include <cstddef>
#include <string>

namespace creepkit::io::detail {

/// Checks the first n_elements VL string elements of a contiguous dataset. Compact and chunked
/// datasets (no file offset for their raw data) are not checked. Throws std::runtime_error
/// "<where>: ..." for a corrupt element or collection.
void check_vl_strings(hid_t dset, std::size_t n_elements, const std::string& where);

}  // namespace creepkit::io::detail
