#include "kernels/version.hpp"
#include "sim/h5_file_impl.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

namespace vdem::h5 {

namespace fs = std::filesystem;

File::File(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
File::File(File&&) noexcept = default;
File& File::operator=(File&& o) noexcept {
  if (this != &o) {
    if (impl_ && impl_->file.valid()) {
      try {
        interrupt("not finished (replaced by another File)");
      } catch (...) {  // NOLINT(bugprone-empty-catch): a destructor path must not throw
      }
    }
    impl_ = std::move(o.impl_);
  }
  return *this;
}

File::~File() {
  if (impl_ && impl_->file.valid()) {
    try {
      interrupt("not finished (destroyed without finish())");
    } catch (...) {  // NOLINT(bugprone-empty-catch): a destructor must not throw
    }
  }
}

File File::create(const std::string& path, bool overwrite, const std::string& author) {
  silence_hdf5();
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->overwrite = overwrite;
  const std::string part = impl->part();
  if (!overwrite && fs::exists(path))
    throw Error("HDF5 output " + quote(path) +
                " already exists (a finished run): refusing to overwrite it; remove it or ask "
                "for overwrite (vdem run --overwrite, or output.overwrite = true)");
  if (!overwrite && fs::exists(part))
    throw Error("HDF5 output " + quote(part) +
                " already exists (an interrupted run): refusing to overwrite it; remove it or "
                "ask for overwrite (vdem run --overwrite, or output.overwrite = true), or "
                "continue it from its checkpoint with vdem run --resume");
  fs::path folder = fs::path(path).parent_path();
  if (folder.empty()) folder = ".";
  std::error_code ec;
  if (!fs::is_directory(folder, ec))
    throw Error("cannot create HDF5 output " + quote(path) + ": folder " + quote(folder.string()) +
                " does not exist");
  if (::access(folder.c_str(), W_OK) != 0)
    throw Error("cannot create HDF5 output " + quote(path) + ": folder " + quote(folder.string()) +
                " is not writable");
  // The lock comes before anything is truncated: a second writer of the same ".part" (another
  // run of the same case, even with overwrite) is refused while the first one's file is intact.
  const bool existed = fs::exists(part, ec);
  impl->lock_fd = ::open(part.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (impl->lock_fd < 0)
    throw Error("cannot create HDF5 file " + quote(part) + ": " + errno_text(errno));
  if (::flock(impl->lock_fd, LOCK_EX | LOCK_NB) != 0)
    throw Error("HDF5 output " + quote(part) +
                " is being written by another run (it holds the file's lock): refusing to touch "
                "it; wait for that run or stop it");
  // The reserve: an unnamed file (O_TMPFILE, else a file unlinked at once), freed on close.
  impl->reserve_fd = ::open(folder.c_str(), O_TMPFILE | O_RDWR | O_CLOEXEC, 0600);
  if (impl->reserve_fd < 0) {
    std::string name = (folder / ".vdem-reserve-XXXXXX").string();
    impl->reserve_fd = ::mkstemp(name.data());
    if (impl->reserve_fd >= 0) ::unlink(name.c_str());
  }
  if (impl->reserve_fd >= 0) {
    if (const int e = ::posix_fallocate(impl->reserve_fd, 0, off_t(kReserve)); e != 0) {
      impl->release_reserve();
      if (e == ENOSPC) {
        if (!existed) ::unlink(part.c_str());
        throw Error("cannot create HDF5 file " + quote(part) + ": " + errno_text(ENOSPC));
      }
    }
  }
  // This process holds the lock itself (above); HDF5's own lock would conflict with it.
  Hid fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_STRONG);
  H5Pset_file_locking(fapl.get(), false, true);
  impl->file = checked(H5Fcreate(part.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()), H5Fclose,
                       "cannot create HDF5 file " + quote(part));
  File f(std::move(impl));
  const std::int64_t version[2] = {1, 1}, units_version[2] = {1, 0};
  f.attribute("/h5md", "version", std::span<const std::int64_t>(version));
  // H5MD's metadata strings are fixed-length; the unit strings follow the units module's grammar
  // (space-separated symbols with integer exponents, "1" for counts).
  f.impl_->put_fixed_string("/h5md/author", "name", author.empty() ? default_author() : author);
  f.impl_->put_fixed_string("/h5md/creator", "name", "vdem");
  f.impl_->put_fixed_string("/h5md/creator", "version", std::string(vdem::version()));
  f.attribute("/h5md/modules/units", "version", std::span<const std::int64_t>(units_version));
  // The module defines only its "SI" system; vdem's units are those of the scene (inch, pound-force
  // and second for the paper's), so the system is named for them (docs/output_format.md).
  f.impl_->put_string("/h5md/modules/units", "system", "inch-pound-second");
  f.attribute("/", "status", "running");
  return f;
}

std::string default_author() {
  for (const char* var : {"VDEM_AUTHOR", "USER", "LOGNAME"})
    if (const char* v = std::getenv(var); v != nullptr && *v != '\0') return v;
  return "unknown";
}

void File::attribute(const std::string& o, const std::string& n, double v) {
  Hid space(H5Screate(H5S_SCALAR), H5Sclose);
  impl_->put_attribute(o, n, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, space.get(), &v);
}
void File::attribute(const std::string& o, const std::string& n, std::int64_t v) {
  Hid space(H5Screate(H5S_SCALAR), H5Sclose);
  impl_->put_attribute(o, n, H5T_STD_I64LE, H5T_NATIVE_INT64, space.get(), &v);
}
void File::attribute(const std::string& o, const std::string& n, const std::string& v) {
  impl_->require_open("write attribute " + quote(n));
  impl_->put_string(o, n, v);
}
void File::attribute(const std::string& o, const std::string& n, const AttributeValue& v) {
  std::visit([&](const auto& x) { attribute(o, n, x); }, v);
}
void File::attribute(const std::string& o, const std::string& n, std::span<const double> v) {
  const hsize_t dims = v.size();
  Hid space(H5Screate_simple(1, &dims, nullptr), H5Sclose);
  impl_->put_attribute(o, n, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, space.get(), v.data());
}
void File::attribute(const std::string& o, const std::string& n, std::span<const std::int64_t> v) {
  const hsize_t dims = v.size();
  Hid space(H5Screate_simple(1, &dims, nullptr), H5Sclose);
  impl_->put_attribute(o, n, H5T_STD_I64LE, H5T_NATIVE_INT64, space.get(), v.data());
}
void File::attribute(const std::string& o, const std::string& n,
                     const std::vector<std::string>& fixed_length) {
  impl_->require_open("write attribute " + quote(n));
  impl_->put_fixed_strings(o, n, fixed_length);
}
void File::attributes(const std::string& o, const Attributes& values) {
  for (const auto& [name, value] : values) attribute(o, name, value);
}

void File::write(const std::string& p, std::span<const double> data,
                 const std::vector<std::size_t>& shape, const std::string& unit) {
  impl_->write_dataset(p, data.data(), data.size(), shape, unit, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE);
}
void File::write(const std::string& p, std::span<const std::int64_t> data,
                 const std::vector<std::size_t>& shape, const std::string& unit) {
  impl_->write_dataset(p, data.data(), data.size(), shape, unit, H5T_STD_I64LE, H5T_NATIVE_INT64);
}

void File::append(const std::string& g, std::int64_t step, double time,
                  std::span<const double> value, const std::vector<std::size_t>& shape,
                  const std::string& unit) {
  impl_->append(g, step, time, value, shape, unit);
}
void File::append(const std::string& g, std::int64_t step, double time,
                  std::span<const std::int64_t> value, const std::vector<std::size_t>& shape,
                  const std::string& unit) {
  impl_->append(g, step, time, value, shape, unit);
}

void File::geometry(const Geometry& g) {
  attribute("/geometry", "box_width", g.box_width);
  attribute("/geometry", "box_left", g.box_left);
  attribute("/geometry", "box_bottom", g.box_bottom);
  attribute("/geometry", "punch_width", g.punch_width);
  attribute("/geometry", "punch_height", g.punch_height);
  attribute("/geometry", "punch_center_x", g.punch_center_x);
  attribute("/geometry", "punch_bottom_y0", g.punch_bottom_y0);
  impl_->put_unit("/geometry", "in");
}

void File::flush() {
  impl_->flush();
}

std::string File::finish() {
  impl_->require_open("finish");
  attribute("/", "status", "complete");
  impl_->flush();
  impl_->close();
  const std::string part = impl_->part();
  if (!impl_->overwrite && fs::exists(impl_->path))
    throw Error("HDF5 output " + quote(impl_->path) +
                " appeared while this run was writing: refusing to overwrite it; the run is kept "
                "as " +
                quote(part));
  if (std::rename(part.c_str(), impl_->path.c_str()) != 0)
    throw Error("cannot rename finished HDF5 file " + quote(part) + " to " + quote(impl_->path) +
                ": " + errno_text(errno));
  return impl_->path;
}

std::string File::interrupt(const std::string& reason) {
  impl_->require_open("interrupt");
  Impl& m = *impl_;
  if (!m.io_error.empty()) {
    // The disk refused more data: the buffered snapshots and contacts stay out, the reserve makes
    // room for the status, HDF5's metadata and the buffered observations (a few KiB of scalars,
    // buffered since the last flush), so the file holds everything written before the failure
    // and the observation series up to it.
    m.release_reserve();
    m.io_error.clear();
    m.drop_pending(true);
  }
  try {
    attribute("/", "status", "interrupted: " + reason);
    m.flush();
  } catch (const Error&) {
    // Out of space even so: close with what HDF5 holds; close() reports a failure to.
    m.release_reserve();
    m.io_error.clear();
    m.drop_pending();
  }
  m.close();
  return m.part();
}

const std::string& File::path() const {
  return impl_->path;
}
std::string File::part_path() const {
  return impl_->part();
}
bool File::is_open() const {
  return impl_ && impl_->file.valid();
}

}  // namespace vdem::h5
