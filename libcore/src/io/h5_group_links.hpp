#pragma once
// The names of the links in one HDF5 group, for the readers and writers of creepkit::io (private, not
// installed). Non-deprecated API: H5Gget_info for the count, H5Lget_name_by_idx for each name.
#include <hdf5.h>

#include <string>
#include <vector>

namespace creepkit::io::detail {

/// The names of every link in `group`, in increasing name order (H5_INDEX_NAME, H5_ITER_INC): the order
/// does not depend on the order the links were created in. Throws std::runtime_error naming `where` (a
/// file and group path, for the message) if HDF5 cannot list the group.
std::vector<std::string> group_link_names(hid_t group, const std::string& where);

}  // namespace creepkit::io::detail
