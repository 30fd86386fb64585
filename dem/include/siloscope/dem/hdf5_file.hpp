// Small RAII layer over the HDF5 C API: files, groups, datasets and attributes, errors as
// exceptions that name the file and the path.
#pragma once

#include <hdf5.h>

#include <algorithm>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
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
  // Closes now and says whether that worked (the destructor cannot: a file's last metadata is
  // written at its close, and a failure there must stop a rename into place).
  herr_t close();

 private:
  hid_t id_ = -1;
  Closer closer_ = nullptr;
};

class File {
 public:
  static File create(const std::string& path);  // truncates: callers write to a temporary name
  static File open_read(const std::string& path);
  static File open_write(const std::string& path);  // an existing file, to add to
  const std::string& path() const { return path_; }
  hid_t id() const { return handle_.get(); }

  void make_group(const std::string& group);  // creates missing parents too
  bool exists(const std::string& object) const;
  void remove(const std::string& object);  // unlinks a group or dataset (its space is not reclaimed)
  void flush() const;                      // everything written so far, onto the disk
  void close();  // throws if the file could not be closed cleanly; the object is then empty

  // Spans, so that arrays of Eigen 3-vectors (three contiguous doubles each) go out uncopied.
  void write(const std::string& dataset, std::span<const double> values,
             const std::vector<hsize_t>& shape, bool compress = false);
  void write(const std::string& dataset, std::span<const std::int64_t> values,
             const std::vector<hsize_t>& shape, bool compress = false);
  void write_string(const std::string& dataset, const std::string& text);
  // A dataset written in pieces (see SlabWriter below): create() makes it, chunked and
  // compressed like write(..., true); write_slab() fills the block at `start` of size `count`.
  void create(const std::string& dataset, const std::vector<hsize_t>& shape, bool integers);
  // The same for integers, with a fill value: what an element never written reads as (H5MD marks
  // absent particles in a time-dependent `id` so). int_fill_value: none unless one was set.
  void create_ints(const std::string& dataset, const std::vector<hsize_t>& shape, std::int64_t fill);
  std::optional<std::int64_t> int_fill_value(const std::string& dataset) const;
  void write_slab(const std::string& dataset, const std::vector<hsize_t>& start,
                  const std::vector<hsize_t>& count, std::span<const double> values);
  void write_slab(const std::string& dataset, const std::vector<hsize_t>& start,
                  const std::vector<hsize_t>& count, std::span<const std::int64_t> values);
  // Compressed datasets are stored in chunks of at most this many elements (128 KB of doubles).
  static constexpr hsize_t kChunkElements = 16384;
  // The chunk shape write() and create() use for `shape`: whole trailing axes, then as much of
  // the leading ones as fits kChunkElements.
  static std::vector<hsize_t> chunk_shape(const std::vector<hsize_t>& shape);

  void attribute(const std::string& object, const std::string& name, const std::string& value);
  void attribute(const std::string& object, const std::string& name, double value);
  void attribute(const std::string& object, const std::string& name,
                 const std::vector<std::int64_t>& value);
  // A scalar integer (the vector form above is a rank-1 array, even of one element).
  void integer_attribute(const std::string& object, const std::string& name, std::int64_t value);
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

// Rows of a compressed dataset pushed in order and written a chunk at a time: the end of a run
// is its memory peak, and this holds one chunk, not a copy of the array. Without `frame` it
// creates the dataset, [rows, width] (width 1: [rows]); with it, it fills frame `frame` of a
// [frames, rows, width] dataset made by File::create.
template <class T>
class SlabWriter {
 public:
  SlabWriter(File& file, std::string dataset, hsize_t rows, hsize_t width,
             std::optional<hsize_t> frame = std::nullopt)
      : file_(file), dataset_(std::move(dataset)), rows_(rows), width_(width), frame_(frame),
        rows_per_slab_(std::max<hsize_t>(1, File::kChunkElements / width)) {
    if (!frame_) {
      std::vector<hsize_t> shape{rows_};
      if (width_ > 1) shape.push_back(width_);
      file_.create(dataset_, shape, std::is_integral_v<T>);
    }
    buffer_.reserve(std::min(rows_, rows_per_slab_) * width_);
  }
  void push(std::initializer_list<T> row) {
    if (row.size() != width_) throw Error("HDF5: a row of " + dataset_ + " is not " + std::to_string(width_) + " wide");
    buffer_.insert(buffer_.end(), row.begin(), row.end());
    if (buffer_.size() == rows_per_slab_ * width_) flush();
  }
  // Writes what is left; throws unless exactly `rows` rows came.
  void finish() {
    flush();
    if (written_ != rows_)
      throw Error("HDF5: " + dataset_ + " got " + std::to_string(written_) + " of " + std::to_string(rows_) + " rows");
  }

 private:
  void flush() {
    const hsize_t count = buffer_.size() / width_;
    if (count == 0) return;
    if (written_ + count > rows_) throw Error("HDF5: more than " + std::to_string(rows_) + " rows for " + dataset_);
    std::vector<hsize_t> start{written_}, size{count};
    if (width_ > 1 || frame_) start.push_back(0), size.push_back(width_);
    if (frame_) start.insert(start.begin(), *frame_), size.insert(size.begin(), 1);
    file_.write_slab(dataset_, start, size, std::span<const T>(buffer_));
    written_ += count;
    buffer_.clear();
  }
  File& file_;
  std::string dataset_;
  hsize_t rows_, width_;
  std::optional<hsize_t> frame_;
  hsize_t rows_per_slab_;
  hsize_t written_ = 0;
  std::vector<T> buffer_;
};

}  // namespace siloscope::dem::h5
