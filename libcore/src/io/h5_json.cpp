#include "h5_json.hpp"

#include "h5_detail.hpp"
#include "h5_object_header.hpp"
#include "h5_vlen_check.hpp"

#include "creepkit/core/excerpt.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <vector>

namespace creepkit::io::detail {

namespace {

using nlohmann::json;

/// Shape of a rectangular nested array of numbers; false if not rectangular or not all numbers.
bool numeric_shape(const json& a, std::vector<hsize_t>& shape, bool& all_int, std::size_t depth = 0) {
  if (a.is_number()) {
    if (depth != shape.size()) return false;
    if (!a.is_number_integer()) all_int = false;
    return true;
  }
  if (!a.is_array() || a.empty()) return false;
  if (depth == shape.size()) shape.push_back(a.size());
  else if (depth > shape.size() || shape[depth] != a.size()) return false;
  for (const auto& x : a)
    if (!numeric_shape(x, shape, all_int, depth + 1)) return false;
  return true;
}

void flatten(const json& a, std::vector<double>& d, std::vector<std::int64_t>& i) {
  if (a.is_array()) {
    for (const auto& x : a) flatten(x, d, i);
  } else {
    d.push_back(a.get<double>());
    i.push_back(a.is_number_integer() ? a.get<std::int64_t>() : 0);
  }
}

void write_dataset(hid_t loc, const std::string& name, hid_t type, const std::vector<hsize_t>& shape,
                   const void* buf) {
  H5Id space(shape.empty() ? H5Screate(H5S_SCALAR)
                           : H5Screate_simple(static_cast<int>(shape.size()), shape.data(), nullptr));
  H5Id d(H5Dcreate2(loc, name.c_str(), type, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  H5Id x = small_transfer();
  if (!d.valid() || H5Dwrite(d.get(), type, H5S_ALL, H5S_ALL, x.get(), buf) < 0)
    throw std::runtime_error("HDF5 error: cannot write parameter " + name);
}

void tag(hid_t loc, const std::string& name, const std::string& type) {
  H5Id d(H5Dopen2(loc, name.c_str(), H5P_DEFAULT));
  write_attr(d.get(), "creepkit_type", type);
}

json unflatten(const std::vector<hsize_t>& shape, std::size_t depth, const json* flat, std::size_t& pos) {
  if (depth == shape.size()) return flat[pos++];
  json a = json::array();
  for (hsize_t k = 0; k < shape[depth]; ++k) a.push_back(unflatten(shape, depth + 1, flat, pos));
  return a;
}

json read_dataset(hid_t d, const std::string& where) {
  std::string ktype;
  if (has_attr(d, "creepkit_type")) ktype = read_attr_string(d, "creepkit_type");
  const std::vector<hsize_t> shape = dims(d);
  hsize_t n = 1;
  for (hsize_t s : shape) n *= s;  // cannot overflow: checked_values bounds Π max(s, 1) first
  const H5T_class_t cls = type_class(d);
  if (cls == H5T_STRING) {
    if (shape.empty()) {
      std::string s;
      try {
        s = read_string_dataset(d);
      } catch (const std::runtime_error& e) {
        throw std::runtime_error(where + ": " + e.what());
      }
      if (ktype == "json") {
        try {
          return json::parse(s);
        } catch (const json::parse_error& e) {
          throw std::runtime_error(where + ": not JSON text: " + core::excerpt(e.what(), 200));
        }
      }
      return s;
    }
    H5Id ft(H5Dget_type(d));
    const bool vl = H5Tis_variable_str(ft.get()) > 0;
    const std::size_t len = vl ? sizeof(char*) : H5Tget_size(ft.get());
    if (len == 0) throw std::runtime_error(where + ": string type of size 0");
    checked_values(d, shape, len, where);
    json a = json::array();
    if (vl) {
      check_vl_strings(d, n, where);
      H5Id mt = vl_string_type();
      std::vector<char*> p(n, nullptr);
      if (H5Dread(d, mt.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, p.data()) < 0)
        throw std::runtime_error(where + ": cannot read string array");
      for (char* c : p) a.push_back(std::string(c ? c : ""));
      H5Id sp(H5Dget_space(d));
      H5Dvlen_reclaim(mt.get(), sp.get(), H5P_DEFAULT, p.data());
    } else {
      std::vector<char> buf(len * n + 1, '\0');
      if (H5Dread(d, ft.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) < 0)
        throw std::runtime_error(where + ": cannot read string array");
      for (hsize_t k = 0; k < n; ++k) a.push_back(std::string(&buf[k * len], strnlen(&buf[k * len], len)));
    }
    return a;
  }
  if (cls != H5T_INTEGER && cls != H5T_FLOAT) return json();  // compound, enum …: not parameters creepkit understands
  checked_values(d, shape, 8, where);
  if (!all_chunks_fit(d)) throw std::runtime_error(where + ": a chunk claims more bytes than the file holds (corrupt file?)");
  if ((ktype == "bool" || ktype == "null") && n != 1)
    throw std::runtime_error(where + ": a " + ktype + " parameter holds " + std::to_string(n) + " values, expected 1");
  std::vector<json> flat;
  flat.reserve(n);
  if (cls == H5T_INTEGER) {
    std::vector<std::int64_t> v(std::max<hsize_t>(n, 1));
    if (H5Dread(d, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
      throw std::runtime_error(where + ": cannot read integer parameter");
    if (ktype == "bool") return v[0] != 0;
    if (ktype == "null") return nullptr;
    v.resize(n);
    for (auto x : v) flat.emplace_back(x);
  } else {
    std::vector<double> v(std::max<hsize_t>(n, 1));
    if (H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
      throw std::runtime_error(where + ": cannot read float parameter");
    v.resize(n);
    for (auto x : v) flat.emplace_back(x);
  }
  std::size_t pos = 0;
  return unflatten(shape, 0, flat.data(), pos);
}

json read_attribute(hid_t obj, const std::string& name) {
  H5Id a(H5Aopen(obj, name.c_str(), H5P_DEFAULT));
  if (!a.valid()) return json();
  H5Id t(H5Aget_type(a.get()));
  H5Id s(H5Aget_space(a.get()));
  const H5T_class_t cls = H5Tget_class(t.get());
  if (H5Sget_simple_extent_npoints(s.get()) != 1) return json();
  if (cls == H5T_STRING) return read_attr_string(obj, name);
  if (cls == H5T_INTEGER) return read_attr_int(obj, name);
  if (cls == H5T_FLOAT) return read_attr_double(obj, name);
  return json();
}

// Entries of one group, read in HDF5's native (storage) order: libhdf5 1.10 builds a table sized from
// the group's stored link count for any other order and frees every slot of it, filled or not, so a
// corrupt count crashes it (docs/file-format.md). Order does not matter here: a JSON object is sorted.
constexpr std::size_t kMaxEntries = 100000;
constexpr int kMaxDepth = 32;

struct IterData {
  std::vector<std::string> names;
  bool too_many = false;
};

herr_t collect(hid_t, const char* name, const H5L_info_t* info, void* op) {
  auto* d = static_cast<IterData*>(op);
  if (d->names.size() >= kMaxEntries) {
    d->too_many = true;
    return 1;  // stop
  }
  if (info->type == H5L_TYPE_HARD) d->names.emplace_back(name);  // soft and external links are not followed
  return 0;
}

herr_t collect_attr(hid_t, const char* name, const H5A_info_t*, void* op) {
  auto* d = static_cast<IterData*>(op);
  if (d->names.size() >= kMaxEntries) {
    d->too_many = true;
    return 1;
  }
  d->names.emplace_back(name);
  return 0;
}

void check_iteration(herr_t rc, const IterData& d, const std::string& where, const char* what) {
  if (rc < 0) throw std::runtime_error(where + ": cannot list the " + what + " (corrupt group?)");
  if (d.too_many)
    throw std::runtime_error(where + ": more than " + std::to_string(kMaxEntries) + " " + what + " (corrupt group?)");
}

json read_json_tree(hid_t group, const std::string& file, const std::string& where, int depth) {
  if (depth > kMaxDepth)
    throw std::runtime_error(file + ": " + where + ": groups nested deeper than " + std::to_string(kMaxDepth) +
                             " (a link cycle?)");
  check_object_header(group, where);  // its links are listed, and looked up by name, in its local heap
  json out = json::object();
  IterData attrs;
  hsize_t idx = 0;
  check_iteration(H5Aiterate2(group, H5_INDEX_NAME, H5_ITER_NATIVE, &idx, collect_attr, &attrs), attrs,
                  file + ": " + where, "attributes");
  for (const auto& a : attrs.names) {
    json v = read_attribute(group, a);
    if (!v.is_null()) out[a] = v;
  }
  IterData links;
  idx = 0;
  check_iteration(H5Literate(group, H5_INDEX_NAME, H5_ITER_NATIVE, &idx, collect, &links), links,
                  file + ": " + where, "links");
  for (const auto& name : links.names) {
    H5O_info_t info;
    if (H5Oget_info_by_name(group, name.c_str(), &info, H5P_DEFAULT) < 0) continue;
    const std::string path = where + "/" + core::excerpt(name);
    if (info.type == H5O_TYPE_GROUP) {
      H5Id g(H5Gopen2(group, name.c_str(), H5P_DEFAULT));
      if (g.valid()) out[name] = read_json_tree(g.get(), file, path, depth + 1);
    } else if (info.type == H5O_TYPE_DATASET) {
      H5Id d(H5Dopen2(group, name.c_str(), H5P_DEFAULT));
      if (!d.valid()) continue;
      check_object_header(d.get(), path);
      check_storage(d.get(), file + ": " + path);
      out[name] = read_dataset(d.get(), file + ": " + path);
    }
  }
  return out;
}

}  // namespace

void write_json_group(hid_t group, const json& obj) {
  if (!obj.is_object()) throw std::invalid_argument("parameters must be a JSON object, got " + obj.dump());
  for (const auto& [key, v] : obj.items()) {
    if (key.empty() || key.find('/') != std::string::npos || key == ".")
      throw std::invalid_argument("parameter name '" + key + "' is empty or contains '/'");
    if (v.is_object()) {
      H5Id g = require_group(group, key);
      write_json_group(g.get(), v);
    } else if (v.is_string()) {
      write_string_dataset(group, key, v.get<std::string>());
    } else if (v.is_boolean()) {
      const std::uint8_t b = v.get<bool>() ? 1 : 0;
      write_dataset(group, key, H5T_NATIVE_UINT8, {}, &b);
      tag(group, key, "bool");
    } else if (v.is_null()) {
      const std::uint8_t b = 0;
      write_dataset(group, key, H5T_NATIVE_UINT8, {}, &b);
      tag(group, key, "null");
    } else if (v.is_number_integer()) {
      const std::int64_t x = v.get<std::int64_t>();
      write_dataset(group, key, H5T_NATIVE_INT64, {}, &x);
    } else if (v.is_number()) {
      const double x = v.get<double>();
      write_dataset(group, key, H5T_NATIVE_DOUBLE, {}, &x);
    } else {  // array
      std::vector<hsize_t> shape;
      bool all_int = true;
      bool all_str = !v.empty();
      for (const auto& x : v) all_str = all_str && x.is_string();
      if (numeric_shape(v, shape, all_int)) {
        std::vector<double> d;
        std::vector<std::int64_t> i;
        flatten(v, d, i);
        if (all_int) write_dataset(group, key, H5T_NATIVE_INT64, shape, i.data());
        else write_dataset(group, key, H5T_NATIVE_DOUBLE, shape, d.data());
      } else if (all_str) {
        std::vector<const char*> p;
        for (const auto& x : v) p.push_back(x.get_ref<const std::string&>().c_str());
        H5Id t = vl_string_type();
        write_dataset(group, key, t.get(), {v.size()}, p.data());
      } else {
        write_string_dataset(group, key, v.dump());
        tag(group, key, "json");
      }
    }
  }
}

json read_json_group(hid_t group, const std::string& file, const std::string& where) {
  return read_json_tree(group, file, where, 0);
}

}  // namespace creepkit::io::detail
