// vdem — HDF5 output in the H5MD 1.1 layout, its reader, the settled-packing file and the XDMF
// sidecar. Only the simulation layer includes this; kernels never see HDF5.
//
// Layout of a case file (docs/output_format.md has the full description):
//   /h5md                      version = [1, 1]; groups author{name}, creator{name, version}
//   /                          status ("running" | "complete" | "interrupted: <why>") and any
//                              run attributes (wall_time_s, steps, steps_per_s, ...)
//   /parameters                attributes: every scene parameter, the scene file text
//   /geometry                  attributes: box and punch geometry the figures need
//   /observables/<name>/{value,step,time}   scalar time series (load, indentation, ledger terms)
//   /particles/disks/<field>/{value,step,time}  snapshots: position [N][2], velocity [N][2],
//                              omega [N], rotation [N], id [N] (int64), indentation (scalar)
//   /particles/disks/radius    [N], time-independent
//   /connectivity/{contacts, boundary_contacts}  the contact network of the snapshots as H5MD
//                              time-dependent connectivity (sim/h5_contacts.hpp has the layout)
// Every dataset carries a `unit` attribute ("1" for dimensionless counts such as step or id).
//
// Durability ("nothing lost"): a file is written as "<path>.part". finish() closes it,
// sets status = "complete" and renames it to <path>. interrupt(reason) flushes everything
// recorded so far, sets status = "interrupted: <reason>" and closes the file, keeping the ".part"
// name so an incomplete file is never mistaken for a finished one. The destructor of an
// unfinished File does the same with reason "not finished (destroyed without finish())". A run
// killed without either (SIGKILL, power loss) leaves a ".part" file with status = "running" whose
// contents are those of the last flush(); appended frames are buffered up to one chunk per series
// in between. Signal handlers must not call into HDF5: set a flag, and let the time loop call
// interrupt().
//
// HDF5 (Debian's serial build) is not thread-safe: use File and Reader from one thread at a time.
// Every failure throws vdem::Error with one sentence naming the file, the object and what was
// expected; HDF5's own error stack is silenced and its innermost message appended.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <variant>
#include <vector>

#include "sim/contact_history.hpp"
#include "sim/error.hpp"

namespace vdem::h5 {

// A scalar attribute value. Strings are stored as variable-length UTF-8 (h5py reads them as str).
using AttributeValue = std::variant<double, std::int64_t, std::string>;
using Attributes = std::map<std::string, AttributeValue>;

// Box and punch geometry read by scripts/figures.py and scripts/report.py (group /geometry).
struct Geometry {
  double box_width = 0;        // [in] inner width of the box, walls at x = box_left, box_left+width
  double box_left = 0;         // [in] x of the left wall
  double box_bottom = 0;       // [in] y of the bottom wall
  double punch_width = 0;      // [in]
  double punch_height = 0;     // [in] drawn height of the rectangle
  double punch_center_x = 0;   // [in]
  double punch_bottom_y0 = 0;  // [in] y of the punch face at indentation 0 (touching the bed)
};

// The contacts of one kind in one snapshot, M of them. `point` and `normal` hold x, y per contact.
struct ContactSet {
  std::vector<std::int64_t> i;      // the disk's id
  std::vector<std::int64_t> other;  // pairs: the other disk's id; boundary: wall index, -1 punch
  std::vector<double> point;        // [in] [2M] the contact point
  std::vector<double> normal;       // [2M] unit normal, from the other body towards disk i
  std::vector<double> normal_force, tangential_force;  // [lbf] [M] the force on disk i along the
                                                       // normal and the tangent (-n.y, n.x)
  [[nodiscard]] std::size_t size() const { return i.size(); }
  void add(std::int64_t disk, std::int64_t with, double px, double py, double nx, double ny,
           double fn, double ft) {
    i.push_back(disk), other.push_back(with);
    point.insert(point.end(), {px, py}), normal.insert(normal.end(), {nx, ny});
    normal_force.push_back(fn), tangential_force.push_back(ft);
  }
};
// The contact network of one snapshot: disk-disk pairs and disk-boundary (wall, punch) contacts.
struct ContactFrame {
  std::int64_t step = 0;
  double time = 0;  // [s]
  ContactSet pairs, boundary;
};

// The author recorded in new files: $VDEM_AUTHOR, else $USER, else $LOGNAME, else "unknown".
[[nodiscard]] std::string default_author();

class File {
 public:
  // Creates "<path>.part" for writing. Throws if <path> (a finished file) or "<path>.part" (an
  // earlier interrupted run) exists and overwrite is false, or if the folder does not exist or is
  // not writable. Writes /h5md (version [1,1], author, creator "vdem" with creator_version) and
  // status = "running".
  // `author` names the person in /h5md/author (empty: default_author()).
  static File create(const std::string& path, bool overwrite = false,
                     const std::string& author = "");

  File(File&&) noexcept;
  File& operator=(File&&) noexcept;
  File(const File&) = delete;
  File& operator=(const File&) = delete;
  ~File();  // unfinished: as interrupt("not finished (destroyed without finish())"), never throws

  // Attribute on a group or dataset; an object that does not exist is created as a group (with
  // its parents). An existing attribute of the same name is replaced.
  void attribute(const std::string& object_path, const std::string& name, double value);
  void attribute(const std::string& object_path, const std::string& name, std::int64_t value);
  void attribute(const std::string& object_path, const std::string& name, int value) {
    attribute(object_path, name, static_cast<std::int64_t>(value));
  }
  void attribute(const std::string& object_path, const std::string& name, const std::string& value);
  void attribute(const std::string& object_path, const std::string& name, const char* value) {
    attribute(object_path, name, std::string(value));
  }
  void attribute(const std::string& object_path, const std::string& name,
                 const AttributeValue& value);
  void attribute(const std::string& object_path, const std::string& name,
                 std::span<const double> values);
  void attribute(const std::string& object_path, const std::string& name,
                 std::span<const std::int64_t> values);
  // An array of fixed-length strings (H5MD asks for them in e.g. box/boundary).
  void attribute(const std::string& object_path, const std::string& name,
                 const std::vector<std::string>& fixed_length);
  void attributes(const std::string& object_path, const Attributes& values);

  // A fixed dataset of prod(shape) values (row-major), with parent groups and a `unit` attribute.
  // Throws if data.size() != prod(shape) or the dataset exists.
  void write(const std::string& dataset_path, std::span<const double> data,
             const std::vector<std::size_t>& shape, const std::string& unit);
  void write(const std::string& dataset_path, std::span<const std::int64_t> data,
             const std::vector<std::size_t>& shape, const std::string& unit);

  // One frame of an H5MD time series: group_path/{value,step,time}. value has shape
  // [frames, frame_shape...] (frame_shape {} for a scalar per frame, {N} or {N, 2} per particle);
  // step is int64 [frames] and time double [frames] [s]. The first append fixes frame_shape and
  // unit; later ones must match them and have a strictly increasing step.
  void append(const std::string& group_path, std::int64_t step, double time,
              std::span<const double> value, const std::vector<std::size_t>& frame_shape,
              const std::string& unit);
  void append(const std::string& group_path, std::int64_t step, double time,
              std::span<const std::int64_t> value, const std::vector<std::size_t>& frame_shape,
              const std::string& unit);
  void append(const std::string& group_path, std::int64_t step, double time, double value,
              const std::string& unit) {
    append(group_path, step, time, std::span<const double>(&value, 1), {}, unit);
  }

  // /geometry attributes (see Geometry).
  void geometry(const Geometry& g);

  // The contact network of one snapshot, appended to /connectivity (buffered like the series).
  // Throws if a set's arrays differ in length or the step does not increase.
  void contacts(const ContactFrame& frame);

  // Writes buffered frames and asks HDF5 to flush the file to disk.
  void flush();
  // status = "complete", close, rename "<path>.part" -> <path>. Returns <path>.
  std::string finish();
  // status = "interrupted: <reason>", flush, close; keeps "<path>.part". Returns that path.
  std::string interrupt(const std::string& reason);

  [[nodiscard]] const std::string& path() const;  // the final path
  [[nodiscard]] std::string part_path() const;    // "<path>.part"
  [[nodiscard]] bool is_open() const;

 private:
  struct Impl;
  explicit File(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// Values read back: data in row-major order, shape, and the `unit` attribute ("" if absent).
template <class T>
struct Array {
  std::vector<T> data;
  std::vector<std::size_t> shape;
  std::string unit;
};

struct Series {
  std::vector<std::int64_t> step;
  std::vector<double> time;  // [s]
  Array<double> value;       // shape [frames, frame_shape...]
};

class Reader {
 public:
  // Opens an HDF5 file read-only. Throws naming the file if it is missing, not HDF5, truncated
  // or otherwise unreadable.
  static Reader open(const std::string& path);

  Reader(Reader&&) noexcept;
  Reader& operator=(Reader&&) noexcept;
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;
  ~Reader();

  [[nodiscard]] bool exists(const std::string& object_path) const;
  [[nodiscard]] bool has_attribute(const std::string& object_path, const std::string& name) const;
  [[nodiscard]] Array<double> read(const std::string& dataset_path) const;  // any numeric type
  [[nodiscard]] Array<std::int64_t> read_int(const std::string& dataset_path) const;  // integers
  [[nodiscard]] Series read_series(const std::string& group_path) const;
  // Frame k of group_path/value, by hyperslab (shape without the frame axis).
  [[nodiscard]] Array<double> read_frame(const std::string& group_path, std::size_t k) const;
  [[nodiscard]] std::size_t frames(const std::string& group_path) const;
  [[nodiscard]] std::vector<std::string> children(const std::string& group_path) const;  // by name
  [[nodiscard]] std::vector<std::size_t> shape(const std::string& dataset_path) const;
  [[nodiscard]] bool is_integer(const std::string& dataset_path) const;

  [[nodiscard]] double attribute_double(const std::string& object_path,
                                        const std::string& name) const;
  [[nodiscard]] std::int64_t attribute_int(const std::string& object_path,
                                           const std::string& name) const;
  [[nodiscard]] std::string attribute_string(const std::string& object_path,
                                             const std::string& name) const;
  [[nodiscard]] std::vector<double> attribute_doubles(const std::string& object_path,
                                                      const std::string& name) const;
  [[nodiscard]] std::vector<std::int64_t> attribute_ints(const std::string& object_path,
                                                         const std::string& name) const;
  // All scalar attributes of an object (array attributes are skipped).
  [[nodiscard]] Attributes attributes(const std::string& object_path) const;
  [[nodiscard]] Geometry geometry() const;

  [[nodiscard]] const std::string& path() const;

 private:
  struct Impl;
  explicit Reader(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// The settled bed, saved once by the deposition and reused by every case. Layout:
// /particles/disks/{position [N][2], radius [N], id [N]} and, when non-empty,
// {velocity [N][2], omega [N], rotation [N]}; attributes on /parameters. Written through File,
// so it is ".part" until complete.
struct Packing {
  std::vector<double> x, y;      // [in] centres
  std::vector<double> radius;    // [in]
  std::vector<std::int64_t> id;  // unique particle ids
  std::vector<double> vx, vy;    // [in/s] optional: empty = not stored
  std::vector<double> omega;     // [rad/s] optional
  std::vector<double> rotation;  // [rad] optional, cumulative angle
  // Contact history of the settled bed (optional): one column per history field of the laws
  // (for the paper's laws the largest overlap D [in], tangential spring f_s [lbf] and rolling
  // spring m_c [lbf]). Without it a loaded bed would restart on the loading branch, out of
  // equilibrium.
  ContactHistory contacts;
  Attributes attributes;  // e.g. seed, settle criterion, final kinetic energy
};

void write_packing(const std::string& path, const Packing& packing, bool overwrite = false);
// The contact frames of a results file with step <= last_step (none if it has no /connectivity).
[[nodiscard]] std::vector<ContactFrame> read_contact_frames(const Reader& r,
                                                            std::int64_t last_step);
// Contact history as datasets of `group`: a, b and one dataset per column named as the column,
// with unit "in" for a length and "lbf" for a force. The reader takes every other dataset of the
// group as a column, checks one length and finite values, and names `where` in its errors.
void write_contact_history(File& f, const std::string& group, const ContactHistory& h);
[[nodiscard]] ContactHistory read_contact_history(const Reader& r, const std::string& group,
                                                  const std::string& where);
// Runs `read` (a read of the file `path`) in a child process with bounded memory and CPU time
// and returns when it read through. HDF5 does not check every structure it reads: a damaged or
// hostile file can crash it, make it loop or allocate gigabytes. That is an Error naming the file
// here, and the reader's own Error (a refused value) is rethrown as it was.
void probe_read(const std::string& path, const std::function<void()>& read);
// `read()` once it read through in a child (probe_read), for input files from outside.
template <class Read>
auto guarded_read(const std::string& path, const Read& read) {
  probe_read(path, [&] { (void)read(); });
  return read();
}
// Validates as it reads: consistent N > 0 across arrays, finite values, radius > 0, unique ids,
// status "complete". Any violation throws vdem::Error naming the file and dataset.
[[nodiscard]] Packing read_packing(const std::string& path);

// An XDMF 3 file beside a case file: a temporal collection, one Polyvertex grid per snapshot frame
// of /particles/disks/position, with node attributes radius, omega, rotation, velocity and id when
// present, each frame named by its byte offset in the HDF5 file (Binary, Seek); the punch, walls.
// The HDF5 file is referenced relative to the XDMF file's folder. Returns the frames written.
std::size_t write_xdmf(const std::string& h5_path, const std::string& xdmf_path);

}  // namespace vdem::h5
