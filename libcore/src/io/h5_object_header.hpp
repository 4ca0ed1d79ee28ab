#pragma once
// Private: the bounds checks libhdf5 1.10 leaves out when it decodes an object header. Its message
// decoders trust the sizes inside a message, not the message's own size, and it loads an old-style
// group's local heap (the group's link names, HDF5 File Format Specification III.D) at the size the heap
// claims. Fuzzing found both: an attribute message whose dataspace claimed 248 of its 56 bytes made
// H5Aexists read freed memory, and a heap claiming 2^64 − 1 bytes made H5Lexists copy a negative size.
// check_object_header parses the object's header (versions 1 and 2, continuation blocks included) and
// requires: every message inside its block; in every attribute message (IV.A.2.m) the name, datatype and
// dataspace inside the message, the dataspace's dimensions inside the dataspace (IV.A.2.b), as in every
// dataspace message; and of a symbol table's heap (IV.A.2.r) the "HEAP" signature, version 0, a data
// segment inside the file and a free list that starts inside it.
#include <hdf5.h>

#include <string>

namespace creepkit::io::detail {

/// Checks the object header of `obj` (a group, a dataset, or a file for its root group) of a file opened
/// read-only; files open for writing (creepkit's own, whose newest metadata may still be in libhdf5's
/// cache) are not checked. Throws std::runtime_error "<file>: <path>: ..." for a corrupt header or heap.
void check_object_header(hid_t obj, const std::string& path);

}  // namespace creepkit::io::detail
