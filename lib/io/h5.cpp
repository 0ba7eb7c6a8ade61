#include "h5.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "error.hpp"

namespace dustsph::h5 {

Handle& Handle::operator=(Handle&& o) noexcept {
  if (this != &o) {
    this->~Handle();
    id_ = o.id_;
    o.id_ = -1;
  }
  return *this;
}

Handle::~Handle() {
  if (id_ < 0) return;
  switch (H5Iget_type(id_)) {
    case H5I_FILE: H5Fclose(id_); break;
    case H5I_GROUP: H5Gclose(id_); break;
    case H5I_DATASET: H5Dclose(id_); break;
    case H5I_DATASPACE: H5Sclose(id_); break;
    case H5I_DATATYPE: H5Tclose(id_); break;
    case H5I_ATTR: H5Aclose(id_); break;
    case H5I_GENPROP_LST: H5Pclose(id_); break;
    default: break;
  }
  id_ = -1;
}

void silence_errors() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

bool is_hdf5(const std::string& path) { return H5Fis_hdf5(path.c_str()) > 0; }

Handle open_read(const std::string& path) {
  silence_errors();
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw Error("is a directory, not a particle file", path);
  // No such file, or one that cannot be read (permission denied, ...).
  if (std::filesystem::status(path, ec).type() == std::filesystem::file_type::not_found)
    throw Error("no such file", path);
  if (!std::ifstream(path)) {
    // The reason the system gives: permission denied, an I/O error, ...
    const int err = errno;
    throw Error(std::string("cannot read file: ") + (err ? std::strerror(err) : "unknown reason"), path);
  }
  if (!is_hdf5(path)) throw Error("not an HDF5 file", path);
  Handle f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (!f.valid()) throw Error("cannot open HDF5 file", path);
  return f;
}

Handle create(const std::string& path) {
  silence_errors();
  Handle f(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
  if (!f.valid()) throw Error("cannot create file", path);
  return f;
}

Handle create_group(hid_t loc, const std::string& name) {
  Handle g(H5Gcreate2(loc, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  if (!g.valid()) throw Error("cannot create group " + name);
  return g;
}

Handle open_group(hid_t loc, const std::string& name, const std::string& file) {
  if (!exists(loc, name)) throw Error("missing group " + name, file);
  Handle g(H5Gopen2(loc, name.c_str(), H5P_DEFAULT));
  if (!g.valid()) throw Error("cannot open group " + name, file);
  return g;
}

bool exists(hid_t loc, const std::string& path) {
  // Check each component so that a missing parent is not an error.
  std::string partial;
  std::size_t start = path[0] == '/' ? 1 : 0;
  if (start) partial = "/";
  while (start <= path.size()) {
    std::size_t end = path.find('/', start);
    if (end == std::string::npos) end = path.size();
    partial += (partial.empty() || partial == "/" ? "" : "/") + path.substr(start, end - start);
    if (H5Lexists(loc, partial.c_str(), H5P_DEFAULT) <= 0) return false;
    start = end + 1;
  }
  return true;
}

std::vector<hsize_t> shape(hid_t loc, const std::string& name) {
  if (!exists(loc, name)) return {};
  Handle d(H5Dopen2(loc, name.c_str(), H5P_DEFAULT));
  if (!d.valid()) return {};
  Handle s(H5Dget_space(d));
  int rank = H5Sget_simple_extent_ndims(s);
  if (rank < 0) return {};
  std::vector<hsize_t> dims(rank);
  H5Sget_simple_extent_dims(s, dims.data(), nullptr);
  return dims;
}

namespace {
template <class T> hid_t mem_type();
template <> hid_t mem_type<double>() { return H5T_NATIVE_DOUBLE; }
template <> hid_t mem_type<std::int64_t>() { return H5T_NATIVE_INT64; }
template <> hid_t mem_type<std::uint64_t>() { return H5T_NATIVE_UINT64; }
template <> hid_t mem_type<std::int32_t>() { return H5T_NATIVE_INT32; }
template <> hid_t mem_type<std::uint8_t>() { return H5T_NATIVE_UINT8; }

Handle string_type() {
  Handle t(H5Tcopy(H5T_C_S1));
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  return t;
}

void write_attr(hid_t loc, const std::string& name, hid_t type, const void* v) {
  if (H5Aexists(loc, name.c_str()) > 0) H5Adelete(loc, name.c_str());
  Handle space(H5Screate(H5S_SCALAR));
  Handle a(H5Acreate2(loc, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT));
  if (!a.valid() || H5Awrite(a, type, v) < 0) throw Error("cannot write attribute " + name);
}
}  // namespace

template <class T>
void write(hid_t loc, const std::string& name, const T* data, const std::vector<hsize_t>& dims,
           const std::string& units) {
  Handle space(H5Screate_simple(int(dims.size()), dims.data(), nullptr));
  Handle d(H5Dcreate2(loc, name.c_str(), mem_type<T>(), space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  if (!d.valid()) throw Error("cannot create dataset " + name);
  hsize_t n = 1;
  for (auto k : dims) n *= k;
  if (n > 0 && H5Dwrite(d, mem_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    throw Error("cannot write dataset " + name);
  set_attr(d, "units", units);
}

void write_columns(hid_t loc, const std::string& name, const double* const* columns, std::size_t k, std::size_t n,
                   const std::string& units) {
  const hsize_t dims[2] = {hsize_t(n), hsize_t(k)};
  Handle space(H5Screate_simple(2, dims, nullptr));
  Handle d(H5Dcreate2(loc, name.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  if (!d.valid()) throw Error("cannot create dataset " + name);
  constexpr std::size_t kRows = 8192;  // rows a block: 384 kB for six columns
  std::vector<double> block(std::min(n, kRows) * k);
  for (std::size_t i0 = 0; i0 < n; i0 += kRows) {
    const std::size_t m = std::min(kRows, n - i0);
    for (std::size_t i = 0; i < m; ++i)
      for (std::size_t c = 0; c < k; ++c) block[i * k + c] = columns[c][i0 + i];
    const hsize_t start[2] = {hsize_t(i0), 0}, count[2] = {hsize_t(m), hsize_t(k)};
    Handle mem(H5Screate_simple(2, count, nullptr));
    if (H5Sselect_hyperslab(space, H5S_SELECT_SET, start, nullptr, count, nullptr) < 0 ||
        H5Dwrite(d, H5T_NATIVE_DOUBLE, mem, space, H5P_DEFAULT, block.data()) < 0)
      throw Error("cannot write dataset " + name);
  }
  set_attr(d, "units", units);
}

template <class T>
void read(hid_t loc, const std::string& name, std::vector<T>& out, const std::string& file) {
  if (!exists(loc, name)) throw Error("missing dataset " + name, file);
  Handle d(H5Dopen2(loc, name.c_str(), H5P_DEFAULT));
  if (!d.valid()) throw Error("cannot open dataset " + name, file);
  Handle type(H5Dget_type(d));
  H5T_class_t cls = H5Tget_class(type);
  bool want_float = std::is_floating_point<T>::value;
  if ((cls == H5T_FLOAT) != want_float || (cls != H5T_FLOAT && cls != H5T_INTEGER))
    throw Error("dataset " + name + " has the wrong type (expected " +
                    (want_float ? "floating point" : "integer") + ")",
                file);
  Handle s(H5Dget_space(d));
  hssize_t n = H5Sget_simple_extent_npoints(s);
  out.resize(std::size_t(n));
  if (n > 0 && H5Dread(d, mem_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    throw Error("cannot read dataset " + name, file);
}

#define DUSTSPH_H5_INSTANTIATE(T)                                                                  \
  template void write<T>(hid_t, const std::string&, const T*, const std::vector<hsize_t>&,        \
                         const std::string&);                                                     \
  template void read<T>(hid_t, const std::string&, std::vector<T>&, const std::string&);
DUSTSPH_H5_INSTANTIATE(double)
DUSTSPH_H5_INSTANTIATE(std::int64_t)
DUSTSPH_H5_INSTANTIATE(std::uint64_t)
DUSTSPH_H5_INSTANTIATE(std::int32_t)
DUSTSPH_H5_INSTANTIATE(std::uint8_t)
#undef DUSTSPH_H5_INSTANTIATE

void set_attr(hid_t loc, const std::string& name, double v) { write_attr(loc, name, H5T_NATIVE_DOUBLE, &v); }
void set_attr(hid_t loc, const std::string& name, std::int64_t v) {
  write_attr(loc, name, H5T_NATIVE_INT64, &v);
}
void set_attr(hid_t loc, const std::string& name, const std::string& v) {
  Handle t = string_type();
  const char* p = v.c_str();
  write_attr(loc, name, t, &p);
}

bool has_attr(hid_t loc, const std::string& name) { return H5Aexists(loc, name.c_str()) > 0; }

namespace {
Handle open_attr(hid_t loc, const std::string& name, const std::string& file) {
  if (!has_attr(loc, name)) throw Error("missing attribute " + name, file);
  Handle a(H5Aopen(loc, name.c_str(), H5P_DEFAULT));
  if (!a.valid()) throw Error("cannot open attribute " + name, file);
  return a;
}
}  // namespace

double get_attr_double(hid_t loc, const std::string& name, const std::string& file) {
  Handle a = open_attr(loc, name, file);
  double v;
  if (H5Aread(a, H5T_NATIVE_DOUBLE, &v) < 0) throw Error("attribute " + name + " is not a number", file);
  return v;
}

std::int64_t get_attr_int(hid_t loc, const std::string& name, const std::string& file) {
  Handle a = open_attr(loc, name, file);
  Handle t(H5Aget_type(a));
  if (H5Tget_class(t) != H5T_INTEGER) throw Error("attribute " + name + " is not an integer", file);
  std::int64_t v;
  if (H5Aread(a, H5T_NATIVE_INT64, &v) < 0) throw Error("attribute " + name + " is not an integer", file);
  return v;
}

std::string get_attr_string(hid_t loc, const std::string& name, const std::string& file) {
  Handle a = open_attr(loc, name, file);
  Handle t(H5Aget_type(a));
  if (H5Tget_class(t) != H5T_STRING) throw Error("attribute " + name + " is not a string", file);
  if (H5Tis_variable_str(t) > 0) {
    Handle mt = string_type();
    char* p = nullptr;
    if (H5Aread(a, mt, &p) < 0) throw Error("cannot read attribute " + name, file);
    std::string s = p ? p : "";
    H5free_memory(p);
    return s;
  }
  std::size_t n = H5Tget_size(t);
  std::string s(n, '\0');
  if (H5Aread(a, t, s.data()) < 0) throw Error("cannot read attribute " + name, file);
  return s.substr(0, s.find('\0'));
}

std::vector<std::string> members(hid_t group) {
  std::vector<std::string> names;
  H5Literate(
      group, H5_INDEX_NAME, H5_ITER_INC, nullptr,
      [](hid_t, const char* name, const H5L_info_t*, void* data) -> herr_t {
        static_cast<std::vector<std::string>*>(data)->push_back(name);
        return 0;
      },
      &names);
  return names;
}

}  // namespace dustsph::h5
