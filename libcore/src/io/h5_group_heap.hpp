#pragma once
// Private: the bounds check libhdf5 1.10 leaves out when it looks a name up in an old-style group. Such a
// group (the kind h5py and every file of superblock version 0 make) keeps its link names in a local heap,
// which its object header's symbol-table message points to (HDF5 File Format Specification III.D "Local
// Heaps", IV.A.2.r "Symbol Table Message"). libhdf5 loads the heap's whole data segment, of the size its
// header claims, unchecked against the file: a corrupt size of 2^64 − 1 made it copy a negative size
// inside H5Lexists. check_group_heap parses the group's object header (versions 1 and 2, continuation
// blocks included) and requires of a symbol table's heap: the "HEAP" signature, version 0, a data segment
// inside the file, and a free list that starts inside it. New-style groups (link messages, dense
// storage) hold no local heap and pass.
#include <hdf5.h>

#include <string>

namespace creepkit::io::detail {

/// Checks the local heap of the group `group` (any identifier of a group, or a file for its root group)
/// of a file opened read-only; objects that are not groups, and files open for writing (creepkit's own,
/// whose newest metadata may still be in libhdf5's cache), are not checked. Throws std::runtime_error
/// "<file>: group <path>: ..." for a heap or object header that is corrupt.
void check_group_heap(hid_t group, const std::string& path);

}  // namespace creepkit::io::detail
