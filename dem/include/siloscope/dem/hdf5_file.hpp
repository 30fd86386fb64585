// Small RAII layer over the HDF5 C API: files, groups, datasets and attributes, errors as
// exceptions that name the file and the path.
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace siloscope::dem::h5 {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Owns one hid_t and closes it with the matching H5*close.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle() = default;
  Handle(hid_t id, Closer closer, const std::string& what);
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& other) noexcept;
  Handle& operator=(Handle&& other) noexcept;
  ~Handle();
  hid_t get() const { return id_; }

 private:
  hid_t id_ = -1;
  Closer closer_ = nullptr;
};

class File {
 public:
  static File create(const std::string& path);  // truncates: callers write to a temporary name
  static File open_read(const std::string& path);
  const std::string& path() const { return path_; }
  hid_t id() const { return handle_.get(); }

  void make_group(const std::string& group);  // creates missing parents too
  bool exists(const std::string& object) const;

  // Spans, so that arrays of Eigen 3-vectors (three contiguous doubles each) go out uncopied.
  void write(const std::string& dataset, std::span<const double> values,
             const std::vector<hsize_t>& shape, bool compress = false);
  void write(const std::string& dataset, std::span<const std::int64_t> values,
             const std::vector<hsize_t>& shape, bool compress = false);
  void write_string(const std::string& dataset, const std::string& text);

  void attribute(const std::string& object, const std::string& name, const std::string& value);
  void attribute(const std::string& object, const std::string& name, double value);
  void attribute(const std::string& object, const std::string& name,
                 const std::vector<std::int64_t>& value);
  void attribute(const std::string& object, const std::string& name,
                 const std::vector<std::string>& value);

  std::vector<double> read_doubles(const std::string& dataset, std::vector<hsize_t>* shape = nullptr) const;
  std::vector<std::int64_t> read_ints(const std::string& dataset, std::vector<hsize_t>* shape = nullptr) const;
  std::string read_string(const std::string& dataset) const;
  std::string read_string_attribute(const std::string& object, const std::string& name) const;
  double read_double_attribute(const std::string& object, const std::string& name) const;
  bool has_attribute(const std::string& object, const std::string& name) const;
  std::vector<std::int64_t> read_ints_attribute(const std::string& object, const std::string& name) const;
  std::vector<std::string> read_strings_attribute(const std::string& object, const std::string& name) const;

 private:
  File(Handle h, std::string path) : handle_(std::move(h)), path_(std::move(path)) {}
  Handle handle_;
  std::string path_;
};

}  // namespace siloscope::dem::h5
