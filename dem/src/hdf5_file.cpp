// RAII wrappers over the HDF5 C API (see hdf5_file.hpp).
#include "siloscope/dem/hdf5_file.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <utility>

namespace siloscope::dem::h5 {
namespace {

// HDF5 prints its own error stack by default; we report through exceptions instead.
// H5dont_atexit comes first (before the library initialises): HDF5 1.10 keeps a file whose close
// failed (a full disk) half-released among its open files, and its shutdown at exit closes it a
// second time and crashes. Every file here is closed by its File, so the shutdown has no work.
struct SilenceHdf5 {
  SilenceHdf5() {
    H5dont_atexit();
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
};
const SilenceHdf5 silence_hdf5;

void check(herr_t status, const std::string& what) {
  if (status < 0) throw Error("HDF5: " + what + " failed");
}

// Closes a file and hands HDF5's free lists back to malloc: the library otherwise keeps the
// blocks of every file it has read (~0.45 MB after the initial packing) for the rest of the run.
herr_t close_file(hid_t id) {
  const herr_t status = H5Fclose(id);
  H5garbage_collect();
  return status;
}

}  // namespace

Handle::Handle(hid_t id, Closer closer, const std::string& what) : id_(id), closer_(closer) {
  if (id < 0) throw Error("HDF5: " + what + " failed");
}
Handle::Handle(Handle&& other) noexcept
    : id_(std::exchange(other.id_, -1)), closer_(other.closer_) {}
Handle& Handle::operator=(Handle&& other) noexcept {
  if (this != &other) {
    if (id_ >= 0 && closer_) closer_(id_);
    id_ = std::exchange(other.id_, -1);
    closer_ = other.closer_;
  }
  return *this;
}
Handle::~Handle() {
  if (id_ >= 0 && closer_) closer_(id_);
}
herr_t Handle::close() {
  const herr_t status = id_ >= 0 && closer_ ? closer_(id_) : 0;
  id_ = -1;
  return status;
}

File File::create(const std::string& path) {
  return File(Handle(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), close_file,
                     "creating '" + path + "'"),
              path);
}

File File::open_read(const std::string& path) {
  return File(Handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), close_file,
                     "opening '" + path + "' (missing, or not an HDF5 file)"),
              path);
}

File File::open_write(const std::string& path) {
  return File(Handle(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), close_file,
                     "opening '" + path + "' for writing (missing, or not an HDF5 file)"),
              path);
}

void File::remove(const std::string& object) {
  check(H5Ldelete(id(), object.c_str(), H5P_DEFAULT), "removing " + object);
}

void File::flush() const { check(H5Fflush(id(), H5F_SCOPE_LOCAL), "flushing " + path_); }

void File::close() { check(handle_.close(), "closing " + path_); }

bool File::exists(const std::string& object) const {
  // Walk the path so a missing parent is "no", not an error.
  std::size_t pos = 0;
  while (true) {
    pos = object.find('/', pos + 1);
    const std::string prefix = object.substr(0, pos);
    if (H5Lexists(id(), prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    if (pos == std::string::npos) return true;
  }
}

void File::make_group(const std::string& group) {
  std::size_t pos = 0;
  while (pos != std::string::npos) {
    pos = group.find('/', pos + 1);
    const std::string prefix = group.substr(0, pos);
    if (!exists(prefix)) {
      Handle g(H5Gcreate2(id(), prefix.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
               "creating group " + prefix + " in " + path_);
    }
  }
}

namespace {

void ensure_parent(File& f, const std::string& path) {
  const auto slash = path.rfind('/');
  if (slash != std::string::npos && slash > 0) f.make_group(path.substr(0, slash));
}

hsize_t element_count(const std::vector<hsize_t>& shape) {
  hsize_t total = 1;
  for (hsize_t s : shape) total *= s;
  return total;
}

// No chunk cache: chunks are written whole, so caching them would only hold memory (1 MB per
// dataset by default, at the end of a run, its memory peak).
Handle uncached_access(const std::string& name) {
  Handle access(H5Pcreate(H5P_DATASET_ACCESS), H5Pclose, "access property list for " + name);
  check(H5Pset_chunk_cache(access.get(), 0, 0, 1.0), "chunk cache of " + name);
  return access;
}

Handle create_dataset(File& f, const std::string& name, const std::vector<hsize_t>& shape,
                      hid_t type, bool compress, const std::int64_t* fill = nullptr) {
  ensure_parent(f, name);
  Handle space(H5Screate_simple(static_cast<int>(shape.size()), shape.data(), nullptr), H5Sclose,
               "dataspace for " + name);
  Handle plist(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "property list for " + name);
  if (compress && element_count(shape) > 0) {
    const std::vector<hsize_t> chunk = File::chunk_shape(shape);
    check(H5Pset_chunk(plist.get(), static_cast<int>(chunk.size()), chunk.data()), "chunking " + name);
    check(H5Pset_shuffle(plist.get()), "shuffle filter for " + name);
    check(H5Pset_deflate(plist.get(), 4), "deflate filter for " + name);
  }
  if (fill) check(H5Pset_fill_value(plist.get(), H5T_NATIVE_INT64, fill), "fill value of " + name);
  const Handle access = uncached_access(name);
  return Handle(H5Dcreate2(f.id(), name.c_str(), type, space.get(), H5P_DEFAULT, plist.get(), access.get()),
                H5Dclose, "creating dataset " + name + " in " + f.path());
}

template <class T>
void write_dataset(File& f, const std::string& name, std::span<const T> values,
                   const std::vector<hsize_t>& shape, hid_t type, bool compress) {
  if (element_count(shape) != values.size()) throw Error("HDF5: shape of " + name + " does not match its data");
  const Handle set = create_dataset(f, name, shape, type, compress);
  if (!values.empty())
    check(H5Dwrite(set.get(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), "writing " + name);
}

template <class T>
void write_block(File& f, const std::string& name, const std::vector<hsize_t>& start,
                 const std::vector<hsize_t>& count, std::span<const T> values, hid_t type) {
  if (element_count(count) != values.size()) throw Error("HDF5: slab of " + name + " does not match its data");
  if (values.empty()) return;
  const Handle access = uncached_access(name);
  Handle set(H5Dopen2(f.id(), name.c_str(), access.get()), H5Dclose, "opening " + name + " in " + f.path());
  Handle file_space(H5Dget_space(set.get()), H5Sclose, "dataspace of " + name);
  check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr),
        "selecting a slab of " + name);
  Handle memory_space(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr), H5Sclose,
                      "memory dataspace for " + name);
  check(H5Dwrite(set.get(), type, memory_space.get(), file_space.get(), H5P_DEFAULT, values.data()),
        "writing a slab of " + name);
}

template <class T>
std::vector<T> read_dataset(const File& f, const std::string& name, hid_t type,
                            std::vector<hsize_t>* shape) {
  if (!f.exists(name)) throw Error("HDF5: " + f.path() + " has no dataset " + name);
  Handle set(H5Dopen2(f.id(), name.c_str(), H5P_DEFAULT), H5Dclose, "opening " + name);
  Handle space(H5Dget_space(set.get()), H5Sclose, "dataspace of " + name);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  std::vector<hsize_t> dims(static_cast<std::size_t>(std::max(rank, 0)));
  H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  // A corrupt file can claim any shape: the product must not wrap (H5Dread would then write past
  // the buffer) and must fit in this machine's memory (else the allocation, not the file, fails).
  hsize_t total = 1;
  const auto memory = static_cast<hsize_t>(::sysconf(_SC_PHYS_PAGES)) * static_cast<hsize_t>(::sysconf(_SC_PAGESIZE));
  for (hsize_t d : dims)
    if (__builtin_mul_overflow(total, d, &total) || total > memory / sizeof(T))
      throw Error("HDF5: " + f.path() + ": dataset " + name +
                  " claims more elements than this machine's memory holds (corrupt file?)");
  std::vector<T> out(total);
  if (total > 0)
    check(H5Dread(set.get(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()),
          "reading " + name + " from " + f.path());
  if (shape) *shape = dims;
  return out;
}

Handle open_object(const File& f, const std::string& object) {
  return Handle(H5Oopen(f.id(), object.c_str(), H5P_DEFAULT), H5Oclose,
                "opening " + object + " in " + f.path());
}

// The attribute stays valid after its object's handle closes (HDF5 keeps the object open).
Handle open_attribute(const File& f, const std::string& object, const std::string& name) {
  Handle obj = open_object(f, object);
  return Handle(H5Aopen(obj.get(), name.c_str(), H5P_DEFAULT), H5Aclose,
                "attribute " + object + "@" + name + " in " + f.path());
}

void write_attribute(const File& f, const std::string& object, const std::string& name, hid_t type,
                     const Handle& space, const void* data) {
  Handle obj = open_object(f, object);
  if (H5Aexists(obj.get(), name.c_str()) > 0) H5Adelete(obj.get(), name.c_str());
  Handle attr(H5Acreate2(obj.get(), name.c_str(), type, space.get(), H5P_DEFAULT, H5P_DEFAULT),
              H5Aclose, "attribute " + object + "@" + name);
  check(H5Awrite(attr.get(), type, data), "writing attribute " + name);
}

Handle string_type(std::size_t length) {
  Handle t(H5Tcopy(H5T_C_S1), H5Tclose, "string type");
  check(H5Tset_size(t.get(), std::max<std::size_t>(1, length)), "string size");
  check(H5Tset_strpad(t.get(), H5T_STR_NULLTERM), "string padding");
  return t;
}

}  // namespace

std::vector<hsize_t> File::chunk_shape(const std::vector<hsize_t>& shape) {
  std::vector<hsize_t> chunk(shape.size(), 1);
  hsize_t inner = 1;  // elements of a chunk in the axes after a
  for (std::size_t a = shape.size(); a-- > 0;) {
    chunk[a] = std::clamp<hsize_t>(kChunkElements / inner, 1, std::max<hsize_t>(1, shape[a]));
    inner *= chunk[a];
  }
  return chunk;
}

void File::create(const std::string& dataset, const std::vector<hsize_t>& shape, bool integers) {
  create_dataset(*this, dataset, shape, integers ? H5T_NATIVE_INT64 : H5T_NATIVE_DOUBLE, true);
}
void File::create_ints(const std::string& dataset, const std::vector<hsize_t>& shape, std::int64_t fill) {
  create_dataset(*this, dataset, shape, H5T_NATIVE_INT64, true, &fill);
}

std::optional<std::int64_t> File::int_fill_value(const std::string& dataset) const {
  if (!exists(dataset)) throw Error("HDF5: " + path_ + " has no dataset " + dataset);
  Handle set(H5Dopen2(id(), dataset.c_str(), H5P_DEFAULT), H5Dclose, "opening " + dataset);
  Handle plist(H5Dget_create_plist(set.get()), H5Pclose, "creation properties of " + dataset);
  H5D_fill_value_t status{};
  check(H5Pfill_value_defined(plist.get(), &status), "fill value of " + dataset);
  if (status != H5D_FILL_VALUE_USER_DEFINED) return std::nullopt;
  std::int64_t fill = 0;
  check(H5Pget_fill_value(plist.get(), H5T_NATIVE_INT64, &fill), "fill value of " + dataset);
  return fill;
}

void File::write_slab(const std::string& dataset, const std::vector<hsize_t>& start,
                      const std::vector<hsize_t>& count, std::span<const double> values) {
  write_block(*this, dataset, start, count, values, H5T_NATIVE_DOUBLE);
}
void File::write_slab(const std::string& dataset, const std::vector<hsize_t>& start,
                      const std::vector<hsize_t>& count, std::span<const std::int64_t> values) {
  write_block(*this, dataset, start, count, values, H5T_NATIVE_INT64);
}

void File::write(const std::string& dataset, std::span<const double> values,
                 const std::vector<hsize_t>& shape, bool compress) {
  write_dataset(*this, dataset, values, shape, H5T_NATIVE_DOUBLE, compress);
}
void File::write(const std::string& dataset, std::span<const std::int64_t> values,
                 const std::vector<hsize_t>& shape, bool compress) {
  write_dataset(*this, dataset, values, shape, H5T_NATIVE_INT64, compress);
}

void File::write_string(const std::string& dataset, const std::string& text) {
  ensure_parent(*this, dataset);
  Handle type = string_type(text.size() + 1);
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "scalar space");
  Handle set(H5Dcreate2(id(), dataset.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT,
                        H5P_DEFAULT),
             H5Dclose, "creating " + dataset);
  check(H5Dwrite(set.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, text.c_str()),
        "writing " + dataset);
}

void File::attribute(const std::string& object, const std::string& name, const std::string& value) {
  Handle type = string_type(value.size() + 1);
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "scalar space");
  write_attribute(*this, object, name, type.get(), space, value.c_str());
}
void File::attribute(const std::string& object, const std::string& name, double value) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "scalar space");
  write_attribute(*this, object, name, H5T_NATIVE_DOUBLE, space, &value);
}
void File::integer_attribute(const std::string& object, const std::string& name, std::int64_t value) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "scalar space");
  write_attribute(*this, object, name, H5T_NATIVE_INT64, space, &value);
}
void File::attribute(const std::string& object, const std::string& name,
                     const std::vector<std::int64_t>& value) {
  const hsize_t n = value.size();
  Handle space(H5Screate_simple(1, &n, nullptr), H5Sclose, "attribute space");
  write_attribute(*this, object, name, H5T_NATIVE_INT64, space, value.data());
}
void File::attribute(const std::string& object, const std::string& name,
                     const std::vector<std::string>& value) {
  std::size_t width = 1;
  for (const auto& s : value) width = std::max(width, s.size() + 1);
  std::vector<char> packed(width * value.size(), '\0');
  for (std::size_t k = 0; k < value.size(); ++k) value[k].copy(&packed[k * width], value[k].size());
  Handle type = string_type(width);
  const hsize_t n = value.size();
  Handle space(H5Screate_simple(1, &n, nullptr), H5Sclose, "attribute space");
  write_attribute(*this, object, name, type.get(), space, packed.data());
}

std::vector<double> File::read_doubles(const std::string& dataset, std::vector<hsize_t>* shape) const {
  return read_dataset<double>(*this, dataset, H5T_NATIVE_DOUBLE, shape);
}
std::vector<std::int64_t> File::read_ints(const std::string& dataset, std::vector<hsize_t>* shape) const {
  return read_dataset<std::int64_t>(*this, dataset, H5T_NATIVE_INT64, shape);
}

std::string File::read_string(const std::string& dataset) const {
  if (!exists(dataset)) throw Error("HDF5: " + path_ + " has no dataset " + dataset);
  Handle set(H5Dopen2(id(), dataset.c_str(), H5P_DEFAULT), H5Dclose, "opening " + dataset);
  Handle type(H5Dget_type(set.get()), H5Tclose, "type of " + dataset);
  const std::size_t size = H5Tget_size(type.get());
  std::string out(size, '\0');
  check(H5Dread(set.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), "reading " + dataset);
  out.resize(out.find('\0') == std::string::npos ? out.size() : out.find('\0'));
  return out;
}

std::string File::read_string_attribute(const std::string& object, const std::string& name) const {
  Handle attr = open_attribute(*this, object, name);
  Handle type(H5Aget_type(attr.get()), H5Tclose, "attribute type");
  std::string out(H5Tget_size(type.get()), '\0');
  check(H5Aread(attr.get(), type.get(), out.data()), "reading attribute " + name);
  out.resize(out.find('\0') == std::string::npos ? out.size() : out.find('\0'));
  return out;
}

double File::read_double_attribute(const std::string& object, const std::string& name) const {
  Handle attr = open_attribute(*this, object, name);
  double v = 0;
  check(H5Aread(attr.get(), H5T_NATIVE_DOUBLE, &v), "reading attribute " + name);
  return v;
}

bool File::has_attribute(const std::string& object, const std::string& name) const {
  Handle obj = open_object(*this, object);
  return H5Aexists(obj.get(), name.c_str()) > 0;
}

std::vector<std::int64_t> File::read_ints_attribute(const std::string& object,
                                                    const std::string& name) const {
  Handle attr = open_attribute(*this, object, name);
  Handle space(H5Aget_space(attr.get()), H5Sclose, "attribute space");
  std::vector<std::int64_t> out(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space.get())));
  if (!out.empty()) check(H5Aread(attr.get(), H5T_NATIVE_INT64, out.data()), "reading attribute " + name);
  return out;
}

std::vector<std::string> File::read_strings_attribute(const std::string& object,
                                                      const std::string& name) const {
  Handle attr = open_attribute(*this, object, name);
  Handle space(H5Aget_space(attr.get()), H5Sclose, "attribute space");
  Handle type(H5Aget_type(attr.get()), H5Tclose, "attribute type");
  const std::size_t n = static_cast<std::size_t>(H5Sget_simple_extent_npoints(space.get()));
  const std::size_t width = H5Tget_size(type.get());
  std::vector<char> buffer(width * n + 1, '\0');
  if (n > 0) check(H5Aread(attr.get(), type.get(), buffer.data()), "reading attribute " + name);
  std::vector<std::string> out;
  for (std::size_t k = 0; k < n; ++k) {
    const char* start = buffer.data() + k * width;
    out.emplace_back(start, strnlen(start, width));
  }
  return out;
}

}  // namespace siloscope::dem::h5
