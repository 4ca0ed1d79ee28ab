#include "h5_file_view.hpp"

#include "h5_detail.hpp"

#include <stdexcept>

namespace creepkit::io::detail {

std::uint64_t le(const unsigned char* p, std::size_t n) {
  std::uint64_t v = 0;
  for (std::size_t k = n; k-- > 0;) v = (v << 8) | p[k];
  return v;
}

bool FileView::read(std::uint64_t at, std::size_t n, std::vector<unsigned char>& out) {
  if (at > size || n > size - at) return false;
  out.resize(n);
  in.clear();
  in.seekg(static_cast<std::streamoff>(at));
  in.read(reinterpret_cast<char*>(out.data()), static_cast<std::streamsize>(n));
  return static_cast<std::size_t>(in.gcount()) == n;
}

bool FileView::read_addr(std::uint64_t addr, std::size_t n, std::vector<unsigned char>& out) {
  return addr <= size - base && read(base + addr, n, out);
}

FileView open_view(hid_t obj, const std::string& where) {
  H5Id file(H5Iget_file_id(obj));
  H5Id fcpl(file.valid() ? H5Fget_create_plist(file.get()) : H5I_INVALID_HID);
  FileView v;
  hsize_t ub = 0, fsize = 0;
  const ssize_t len = file.valid() ? H5Fget_name(file.get(), nullptr, 0) : -1;
  if (!fcpl.valid() || len <= 0 || H5Pget_sizes(fcpl.get(), &v.addr_bytes, &v.length_bytes) < 0 ||
      H5Pget_userblock(fcpl.get(), &ub) < 0 || H5Fget_filesize(file.get(), &fsize) < 0 || v.addr_bytes > 8 ||
      v.length_bytes > 8 || v.addr_bytes == 0 || v.length_bytes == 0 || ub > fsize)
    throw std::runtime_error(where + ": cannot read the file's layout (corrupt file?)");
  std::string name(static_cast<std::size_t>(len), '\0');
  H5Fget_name(file.get(), name.data(), name.size() + 1);
  v.in.open(name, std::ios::binary);
  v.size = fsize;
  v.base = ub;
  v.name = name;
  if (!v.in) throw std::runtime_error(where + ": cannot reopen the file to check it");
  return v;
}

}  // namespace creepkit::io::detail
