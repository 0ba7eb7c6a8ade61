// Thin RAII layer over the HDF5 C API: handles, datasets with a `units`
// attribute, scalar and string attributes. Errors throw dustsph::Error
// naming the file and the object.
#pragma once
#include <hdf5.h>

#include <cstdint>
#include <string>
#include <vector>

namespace dustsph::h5 {

// Owns one HDF5 identifier and closes it with the right call.
class Handle {
 public:
  Handle() = default;
  explicit Handle(hid_t id) : id_(id) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : id_(o.id_) { o.id_ = -1; }
  Handle& operator=(Handle&& o) noexcept;
  ~Handle();
  hid_t get() const { return id_; }
  operator hid_t() const { return id_; }
  bool valid() const { return id_ >= 0; }

 private:
  hid_t id_ = -1;
};

void silence_errors();  // no HDF5 error stack on stderr; we report our own

bool is_hdf5(const std::string& path);
Handle open_read(const std::string& path);
Handle create(const std::string& path);
Handle create_group(hid_t loc, const std::string& name);
Handle open_group(hid_t loc, const std::string& name, const std::string& file);
bool exists(hid_t loc, const std::string& path);

// Dataset shape (empty when absent).
std::vector<hsize_t> shape(hid_t loc, const std::string& name);

template <class T>
void write(hid_t loc, const std::string& name, const T* data, const std::vector<hsize_t>& dims,
           const std::string& units);
template <class T>
void write(hid_t loc, const std::string& name, const std::vector<T>& data, const std::string& units) {
  write(loc, name, data.data(), {hsize_t(data.size())}, units);
}
// Writes k arrays of n doubles as one n x k dataset (row i holds element i
// of each), through a buffer of a few thousand rows instead of a joined copy.
void write_columns(hid_t loc, const std::string& name, const double* const* columns, std::size_t k, std::size_t n,
                   const std::string& units);
// Reads a whole dataset into `out`, checking its element count.
template <class T>
void read(hid_t loc, const std::string& name, std::vector<T>& out, const std::string& file);

void set_attr(hid_t loc, const std::string& name, double v);
void set_attr(hid_t loc, const std::string& name, std::int64_t v);
void set_attr(hid_t loc, const std::string& name, const std::string& v);
bool has_attr(hid_t loc, const std::string& name);
double get_attr_double(hid_t loc, const std::string& name, const std::string& file);
std::int64_t get_attr_int(hid_t loc, const std::string& name, const std::string& file);
std::string get_attr_string(hid_t loc, const std::string& name, const std::string& file);
// Names of the members of a group, in name order.
std::vector<std::string> members(hid_t group);

}  // namespace dustsph::h5
