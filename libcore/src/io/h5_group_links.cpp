#include "h5_group_links.hpp"

#include <stdexcept>

namespace creepkit::io::detail {

std::vector<std::string> group_link_names(hid_t group, const std::string& where) {
  H5G_info_t info{};
  if (H5Gget_info(group, &info) < 0) throw std::runtime_error(where + ": cannot list the group");
  std::vector<std::string> names;
  names.reserve(static_cast<std::size_t>(info.nlinks));
  for (hsize_t k = 0; k < info.nlinks; ++k) {
    const ssize_t len = H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, k, nullptr, 0, H5P_DEFAULT);
    if (len < 0) throw std::runtime_error(where + ": cannot read the name of link " + std::to_string(k));
    std::string name(static_cast<std::size_t>(len), '\0');
    if (H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, k, name.data(), name.size() + 1, H5P_DEFAULT) != len)
      throw std::runtime_error(where + ": cannot read the name of link " + std::to_string(k));
    names.push_back(std::move(name));
  }
  return names;
}

}  // namespace creepkit::io::detail
