#include "h5_json.hpp"

#include "h5_detail.hpp"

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
  for (hsize_t s : shape) n *= s;
  const H5T_class_t cls = type_class(d);
  if (cls == H5T_STRING) {
    if (shape.empty()) {
      const std::string s = read_string_dataset(d);
      if (ktype == "json") return json::parse(s);
      return s;
    }
    H5Id ft(H5Dget_type(d));
    json a = json::array();
    if (H5Tis_variable_str(ft.get()) > 0) {
      H5Id mt = vl_string_type();
      std::vector<char*> p(n, nullptr);
      if (H5Dread(d, mt.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, p.data()) < 0)
        throw std::runtime_error(where + ": cannot read string array");
      for (char* c : p) a.push_back(std::string(c ? c : ""));
      H5Id sp(H5Dget_space(d));
      H5Dvlen_reclaim(mt.get(), sp.get(), H5P_DEFAULT, p.data());
    } else {
      const std::size_t len = H5Tget_size(ft.get());
      std::vector<char> buf(len * n + 1, '\0');
      if (H5Dread(d, ft.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) < 0)
        throw std::runtime_error(where + ": cannot read string array");
      for (hsize_t k = 0; k < n; ++k) a.push_back(std::string(&buf[k * len], strnlen(&buf[k * len], len)));
    }
    return a;
  }
  std::vector<json> flat;
  flat.reserve(n);
  if (cls == H5T_INTEGER) {
    std::vector<std::int64_t> v(n);
    if (H5Dread(d, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
      throw std::runtime_error(where + ": cannot read integer parameter");
    if (ktype == "bool") return v.at(0) != 0;
    if (ktype == "null") return nullptr;
    for (auto x : v) flat.emplace_back(x);
  } else if (cls == H5T_FLOAT) {
    std::vector<double> v(n);
    if (H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
      throw std::runtime_error(where + ": cannot read float parameter");
    for (auto x : v) flat.emplace_back(x);
  } else {
    return json();  // other types (compound, enum …) are not parameters creepkit understands
  }
  std::size_t pos = 0;
  return unflatten(shape, 0, flat.data(), pos);
}

json read_attribute(hid_t obj, const std::string& name) {
  H5Id a(H5Aopen(obj, name.c_str(), H5P_DEFAULT));
  H5Id t(H5Aget_type(a.get()));
  H5Id s(H5Aget_space(a.get()));
  const H5T_class_t cls = H5Tget_class(t.get());
  if (H5Sget_simple_extent_npoints(s.get()) != 1) return json();
  if (cls == H5T_STRING) return read_attr_string(obj, name);
  if (cls == H5T_INTEGER) return read_attr_int(obj, name);
  if (cls == H5T_FLOAT) return read_attr_double(obj, name);
  return json();
}

struct IterData {
  std::vector<std::string> names;
};

herr_t collect(hid_t, const char* name, const H5L_info_t*, void* op) {
  static_cast<IterData*>(op)->names.emplace_back(name);
  return 0;
}

herr_t collect_attr(hid_t, const char* name, const H5A_info_t*, void* op) {
  static_cast<IterData*>(op)->names.emplace_back(name);
  return 0;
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
  json out = json::object();
  IterData attrs;
  hsize_t idx = 0;
  H5Aiterate2(group, H5_INDEX_NAME, H5_ITER_INC, &idx, collect_attr, &attrs);
  for (const auto& a : attrs.names) {
    json v = read_attribute(group, a);
    if (!v.is_null()) out[a] = v;
  }
  IterData links;
  idx = 0;
  H5Literate(group, H5_INDEX_NAME, H5_ITER_INC, &idx, collect, &links);
  for (const auto& name : links.names) {
    H5O_info_t info;
    if (H5Oget_info_by_name(group, name.c_str(), &info, H5P_DEFAULT) < 0) continue;
    const std::string path = where + "/" + name;
    if (info.type == H5O_TYPE_GROUP) {
      H5Id g(H5Gopen2(group, name.c_str(), H5P_DEFAULT));
      out[name] = read_json_group(g.get(), file, path);
    } else if (info.type == H5O_TYPE_DATASET) {
      H5Id d(H5Dopen2(group, name.c_str(), H5P_DEFAULT));
      out[name] = read_dataset(d.get(), file + ": " + path);
    }
  }
  return out;
}

}  // namespace creepkit::io::detail
