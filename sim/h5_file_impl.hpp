// vdem — the state of an open results file (File::Impl): the HDF5 file, its lock and disk-space
// reserve, and the buffered time series. Internal to the simulation layer.
#pragma once

#include <sys/statvfs.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <filesystem>
#include <map>
#include <span>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "sim/h5_contacts.hpp"
#include "sim/h5_detail.hpp"
#include "sim/h5io.hpp"

namespace vdem::h5 {

struct SeriesWriter {
  Hid value, step, time;
  std::vector<std::size_t> frame_shape;
  std::size_t frame_elems = 0;
  std::string unit;
  bool is_int = false;
  hsize_t written = 0;           // frames on disk
  std::size_t chunk_frames = 1;  // frames per chunk, also the buffer size
  std::vector<double> pending_real;
  std::vector<std::int64_t> pending_int;
  std::vector<std::int64_t> pending_step;
  std::vector<double> pending_time;
  bool has_last = false;
  std::int64_t last_step = 0;
};

struct File::Impl {
  std::string path;
  bool overwrite = false;
  Hid file;
  std::map<std::string, SeriesWriter> series;
  std::int64_t contact_frames = 0, last_contact_step = 0;
  std::vector<ContactElement> contact_elements;  // /connectivity: pairs, boundary (at the first)
  int lock_fd = -1;      // the ".part" file, locked (flock) by this writer until closed
  int reserve_fd = -1;   // an unnamed file of kReserve bytes in the same folder
  std::string io_error;  // set when the disk refused a write: nothing more is written

  ~Impl() {
    release_reserve();
    if (lock_fd >= 0) ::close(lock_fd);
  }
  void release_reserve() {
    if (reserve_fd >= 0) ::close(reserve_fd);
    reserve_fd = -1;
  }
  [[nodiscard]] std::string folder() const {
    const std::filesystem::path f = std::filesystem::path(path).parent_path();
    return f.empty() ? std::string(".") : f.string();
  }
  // Throws (and stops all further writing) unless `bytes` more, plus the margin, fit on the
  // disk: HDF5 itself must never meet a full disk, whose failures it cannot recover from.
  void ensure_space(std::size_t bytes, const std::string& object) {
    if (!io_error.empty()) throw Error(io_error);
    struct statvfs st {};
    if (::statvfs(folder().c_str(), &st) != 0) {
      io_error = "cannot write " + where(object) + ": the folder " + quote(folder()) +
                 " is gone (" + errno_text(errno) + ")";
      throw Error(io_error);
    }
    const double free_bytes = double(st.f_bavail) * double(st.f_frsize);
    if (free_bytes < double(bytes + kMargin)) {
      std::ostringstream os;
      os << "cannot write " << where(object) << ": " << errno_text(ENOSPC) << " ("
         << std::uint64_t(free_bytes) << " bytes free, " << bytes + kMargin << " needed)";
      io_error = os.str();
      throw Error(io_error);
    }
  }

  [[nodiscard]] std::string part() const { return path + ".part"; }
  [[nodiscard]] std::string where(const std::string& object) const {
    return "HDF5 file " + quote(part()) + ", object " + quote(object);
  }
  void require_open(const std::string& op) const {
    if (!file.valid())
      throw Error("HDF5 file " + quote(part()) + ": cannot " + op + " after the file was closed");
  }

  // Opens an existing object or creates it as a group, with parents.
  Hid object(const std::string& object_path) {
    if (link_exists(file.get(), object_path))
      return checked(H5Oopen(file.get(), object_path.c_str(), H5P_DEFAULT), H5Oclose,
                     "cannot open " + where(object_path));
    Hid lcpl = link_create_plist();
    return checked(
        H5Gcreate2(file.get(), object_path.c_str(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
        "cannot create group " + where(object_path));
  }

  void put_attribute(const std::string& object_path, const std::string& name, hid_t file_type,
                     hid_t mem_type, hid_t space, const void* data) {
    require_open("write attribute " + quote(name));
    Hid obj = object(object_path);
    if (H5Aexists(obj.get(), name.c_str()) > 0) H5Adelete(obj.get(), name.c_str());
    Hid attr =
        checked(H5Acreate2(obj.get(), name.c_str(), file_type, space, H5P_DEFAULT, H5P_DEFAULT),
                H5Aclose, "cannot create attribute " + quote(name) + " on " + where(object_path));
    if (H5Awrite(attr.get(), mem_type, data) < 0)
      fail("cannot write attribute " + quote(name) + " on " + where(object_path));
  }

  void put_fixed_string(const std::string& object_path, const std::string& name,
                        const std::string& value) {
    Hid type(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(type.get(), std::max<std::size_t>(1, value.size()));
    H5Tset_strpad(type.get(), H5T_STR_NULLPAD);
    H5Tset_cset(type.get(), H5T_CSET_UTF8);
    Hid space(H5Screate(H5S_SCALAR), H5Sclose);
    std::string padded = value;
    padded.resize(std::max<std::size_t>(1, value.size()), '\0');
    put_attribute(object_path, name, type.get(), type.get(), space.get(), padded.data());
  }
  // Fixed-length strings, one per element (H5MD's box/boundary).
  void put_fixed_strings(const std::string& object_path, const std::string& name,
                         const std::vector<std::string>& values) {
    std::size_t width = 1;
    for (const auto& v : values) width = std::max(width, v.size());
    Hid type(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(type.get(), width);
    H5Tset_strpad(type.get(), H5T_STR_NULLPAD);
    const hsize_t dims = values.size();
    Hid space(H5Screate_simple(1, &dims, nullptr), H5Sclose);
    std::string buf;
    for (const auto& v : values) {
      std::string p = v;
      p.resize(width, '\0');
      buf += p;
    }
    put_attribute(object_path, name, type.get(), type.get(), space.get(), buf.data());
  }

  void put_string(const std::string& object_path, const std::string& name,
                  const std::string& value) {
    Hid type = string_type();
    Hid space(H5Screate(H5S_SCALAR), H5Sclose);
    const char* text = value.c_str();
    put_attribute(object_path, name, type.get(), type.get(), space.get(), &text);
  }

  void put_unit(const std::string& object_path, const std::string& unit) {
    require_open("write attribute 'unit'");
    Hid obj = object(object_path);
    put_unit_attribute(obj.get(), unit, where(object_path));
  }

  void write_contacts() {
    for (ContactElement& e : contact_elements)
      e.write(
          file.get(), [this](std::size_t bytes, const std::string& o) { ensure_space(bytes, o); },
          "HDF5 file " + quote(part()));
  }
  // Drops the buffered frames (all, or all but the /observables series).
  void drop_pending(bool keep_observables = false) {
    for (auto& [name, s] : series) {
      if (keep_observables && name.rfind("/observables/", 0) == 0) continue;
      s.pending_real.clear(), s.pending_int.clear();
      s.pending_step.clear(), s.pending_time.clear();
    }
    for (ContactElement& e : contact_elements) e.drop_pending();
  }

  void write_dataset(const std::string& dataset_path, const void* data, std::size_t size,
                     const std::vector<std::size_t>& shape, const std::string& unit,
                     hid_t file_type, hid_t mem_type) {
    require_open("write dataset");
    if (size != product(shape))
      throw Error(where(dataset_path) + ": " + std::to_string(size) +
                  " values given for a dataset of shape " + shape_text(shape) + " (expected " +
                  std::to_string(product(shape)) + ")");
    if (link_exists(file.get(), dataset_path))
      throw Error(where(dataset_path) + " already exists: a fixed dataset is written once");
    ensure_space(size * 8, dataset_path);
    std::vector<hsize_t> dims(shape.begin(), shape.end());
    Hid space =
        shape.empty()
            ? Hid(H5Screate(H5S_SCALAR), H5Sclose)
            : Hid(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose);
    Hid lcpl = link_create_plist();
    Hid ds = checked(H5Dcreate2(file.get(), dataset_path.c_str(), file_type, space.get(),
                                lcpl.get(), H5P_DEFAULT, H5P_DEFAULT),
                     H5Dclose, "cannot create dataset " + where(dataset_path));
    if (size > 0 && H5Dwrite(ds.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
      fail("cannot write dataset " + where(dataset_path));
    put_unit(dataset_path, unit);
  }

  SeriesWriter& series_for(const std::string& group_path, const std::vector<std::size_t>& shape,
                           const std::string& unit, bool is_int) {
    auto it = series.find(group_path);
    if (it != series.end()) {
      SeriesWriter& s = it->second;
      if (s.frame_shape != shape || s.unit != unit || s.is_int != is_int)
        throw Error(where(group_path) + ": frame of shape " + shape_text(shape) + ", unit " +
                    quote(unit) + " appended to a series of shape " + shape_text(s.frame_shape) +
                    ", unit " + quote(s.unit) + (s.is_int != is_int ? " and another type" : ""));
      return s;
    }
    if (link_exists(file.get(), group_path))
      throw Error(where(group_path) +
                  " already exists and is not a time series opened by this writer");
    const std::size_t elems = product(shape);
    if (elems == 0)
      throw Error(where(group_path) + ": a frame of shape " + shape_text(shape) +
                  " is empty (expected at least one value per frame)");
    SeriesWriter s;
    s.frame_shape = shape;
    s.frame_elems = elems;
    s.unit = unit;
    s.is_int = is_int;
    // About 256 KiB per chunk, at most 1024 frames: snapshots get few frames, scalars many.
    s.chunk_frames = std::clamp<std::size_t>(32768 / elems, 1, 1024);

    Hid lcpl = link_create_plist();
    checked(H5Gcreate2(file.get(), group_path.c_str(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT),
            H5Gclose, "cannot create group " + where(group_path));
    auto extendible = [&](const std::string& name, hid_t type, std::vector<hsize_t> frame,
                          hsize_t chunk) {
      std::vector<hsize_t> dims{0}, maxdims{H5S_UNLIMITED}, chunks{chunk};
      for (auto d : frame) {
        dims.push_back(d);
        maxdims.push_back(d);
        chunks.push_back(d);
      }
      Hid space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), maxdims.data()),
                H5Sclose);
      Hid dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
      H5Pset_chunk(dcpl.get(), static_cast<int>(chunks.size()), chunks.data());
      const std::string p = join(group_path, name);
      return checked(H5Dcreate2(file.get(), p.c_str(), type, space.get(), H5P_DEFAULT, dcpl.get(),
                                H5P_DEFAULT),
                     H5Dclose, "cannot create dataset " + where(p));
    };
    std::vector<hsize_t> frame(shape.begin(), shape.end());
    s.value = extendible("value", is_int ? H5T_STD_I64LE : H5T_IEEE_F64LE, frame, s.chunk_frames);
    s.step = extendible("step", H5T_STD_I64LE, {}, 1024);
    s.time = extendible("time", H5T_IEEE_F64LE, {}, 1024);
    put_unit(join(group_path, "value"), unit);
    put_unit(join(group_path, "step"), "1");
    put_unit(join(group_path, "time"), "s");
    return series.emplace(group_path, std::move(s)).first->second;
  }

  void write_pending(const std::string& group_path, SeriesWriter& s) {
    const std::size_t p = s.pending_step.size();
    if (p == 0) return;
    // At most the new frames' chunks of value, and of step and time (1024 frames a chunk).
    ensure_space((p + s.chunk_frames) * s.frame_elems * 8 + 2 * 8 * (p + 1024), group_path);
    const hsize_t n = s.written + p;
    auto extend_write = [&](const Hid& ds, const std::string& name, hid_t mem_type,
                            const void* data, std::size_t frame_elems,
                            const std::vector<std::size_t>& frame_shape) {
      std::vector<hsize_t> dims{n}, start{s.written}, count{p};
      for (auto d : frame_shape) {
        dims.push_back(d);
        start.push_back(0);
        count.push_back(d);
      }
      const std::string dp = join(group_path, name);
      if (H5Dset_extent(ds.get(), dims.data()) < 0) fail("cannot extend " + where(dp));
      Hid fspace = checked(H5Dget_space(ds.get()), H5Sclose, "cannot get space of " + where(dp));
      H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(),
                          nullptr);
      const hsize_t total = p * frame_elems;
      Hid mspace(H5Screate_simple(1, &total, nullptr), H5Sclose);
      if (H5Dwrite(ds.get(), mem_type, mspace.get(), fspace.get(), H5P_DEFAULT, data) < 0)
        fail("cannot write frames to " + where(dp));
    };
    if (s.is_int)
      extend_write(s.value, "value", H5T_NATIVE_INT64, s.pending_int.data(), s.frame_elems,
                   s.frame_shape);
    else
      extend_write(s.value, "value", H5T_NATIVE_DOUBLE, s.pending_real.data(), s.frame_elems,
                   s.frame_shape);
    extend_write(s.step, "step", H5T_NATIVE_INT64, s.pending_step.data(), 1, {});
    extend_write(s.time, "time", H5T_NATIVE_DOUBLE, s.pending_time.data(), 1, {});
    s.written = n;
    s.pending_real.clear();
    s.pending_int.clear();
    s.pending_step.clear();
    s.pending_time.clear();
  }

  template <class T>
  void append(const std::string& group_path, std::int64_t step, double time,
              std::span<const T> value, const std::vector<std::size_t>& shape,
              const std::string& unit) {
    require_open("append to " + quote(group_path));
    constexpr bool is_int = std::is_same_v<T, std::int64_t>;
    SeriesWriter& s = series_for(group_path, shape, unit, is_int);
    if (value.size() != s.frame_elems)
      throw Error(where(group_path) + ": " + std::to_string(value.size()) +
                  " values appended for a frame of shape " + shape_text(shape) + " (expected " +
                  std::to_string(s.frame_elems) + ")");
    if (s.has_last && step <= s.last_step)
      throw Error(where(group_path) + ": step " + std::to_string(step) + " appended after step " +
                  std::to_string(s.last_step) + " (expected strictly increasing steps)");
    s.has_last = true;
    s.last_step = step;
    if constexpr (is_int)
      s.pending_int.insert(s.pending_int.end(), value.begin(), value.end());
    else
      s.pending_real.insert(s.pending_real.end(), value.begin(), value.end());
    s.pending_step.push_back(step);
    s.pending_time.push_back(time);
    if (s.pending_step.size() < s.chunk_frames) return;
    // A full chunk: written with every series of the same group (a snapshot's fields), so the
    // fields on disk always hold the same frames, whatever stops the run next.
    const std::string parent = group_path.substr(0, group_path.rfind('/') + 1);
    if (parent != "/particles/disks/") return write_pending(group_path, s);
    for (auto& [name, t] : series)
      if (name.rfind(parent, 0) == 0) write_pending(name, t);
  }

  void flush() {
    require_open("flush");
    for (auto& [name, s] : series) write_pending(name, s);
    write_contacts();
    ensure_space(0, "/");
    if (H5Fflush(file.get(), H5F_SCOPE_GLOBAL) < 0) fail("cannot flush HDF5 file " + quote(part()));
  }

  // Closes every dataset, then the file; a failure to close (an I/O error) is reported.
  void close() {
    series.clear();
    for (ContactElement& e : contact_elements) e.close();
    release_reserve();
    const bool failed = file.valid() && H5Fclose(file.release()) < 0;
    if (lock_fd >= 0) ::close(lock_fd);
    lock_fd = -1;
    if (failed) {
      hdf5_damaged.store(true);
      fail("cannot close HDF5 file " + quote(part()) + " (an I/O error)");
    }
  }
};

}  // namespace vdem::h5
