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

/// Checks the first n_elements VL string elements of a contiguous dataset. A VL dataset without contiguous
/// storage (compact, chunked, or never written: libhdf5 then converts the fill value, itself a heap
/// reference) is refused, since its elements cannot be found. An element of length 0 is checked too
/// unless it refers to no heap object, as libhdf5 writes an empty string. Throws std::runtime_error "<where>: ..." for such a dataset or a corrupt element or collection.
void check_vl_strings(hid_t dset, std::size_t n_elements, const std::string& where);

}  // namespace creepkit::io::detail
