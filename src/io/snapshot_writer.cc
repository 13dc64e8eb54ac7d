#include <softgrains/io/atomic_file.h>
#include <softgrains/io/binary_stream.h>
#include <softgrains/io/snapshot_writer.h>
#include <softgrains/core/parallel.h>

#include <fcntl.h>
#include <hdf5.h>
#include <mpi.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>

namespace softgrains
{
namespace
{
void push3(std::vector<double> &v, const Vec2 &x) { v.insert(v.end(), {x.x(), x.y(), 0.}); }

/// The drawn piece of wall w: a segment itself; a line between its intersections with the other
/// lines (the corners of a box), or, with none, across the bodies' extent.
void wall_segment(const Scene &scene, unsigned w, Vec2 &a, Vec2 &b)
{
  const Vec2 p = scene.position(scene.wall_body(w)), t = scene.walls[w].tangent();
  if (scene.walls[w].is_segment())
    {
      a = p - scene.walls[w].half_length * t, b = p + scene.walls[w].half_length * t;
      return;
    }
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  for (unsigned v = 0; v < scene.walls.size(); ++v)
    {
      const Vec2   q = scene.position(scene.wall_body(v)), m = scene.walls[v].normal;
      const double tm = t.dot(m);
      if (v == w || scene.walls[v].is_segment() || std::abs(tm) < 1e-12)
        continue;
      const double s = m.dot(q - p) / tm; // p + s t on the line of wall v
      lo = std::min(lo, s), hi = std::max(hi, s);
    }
  if (!(hi > lo))
    {
      lo = HUGE_VAL, hi = -HUGE_VAL;
      for (unsigned i = 0; i < scene.n_grains(); ++i)
        {
          const double s = t.dot(scene.position(i) - p), r = scene.grains[i].radius;
          lo = std::min(lo, s - r), hi = std::max(hi, s + r);
        }
      for (const DeformableGrain &g : scene.deformable)
        for (unsigned k = 0; k < g.mesh().n_nodes(); ++k)
          {
            const double s = t.dot(g.position(k) - p);
            lo = std::min(lo, s), hi = std::max(hi, s);
          }
      if (!(hi > lo))
        lo = -1., hi = 1.;
    }
  a = p + lo * t, b = p + hi * t;
}

// ---- HDF5 -------------------------------------------------------------------------------------

/// Writes datasets into one HDF5 file and remembers the first failure (disk full): the caller
/// then removes the file instead of committing it.
///
/// One process: the file is built in memory (HDF5's core driver, no backing store) and its bytes
/// are written by write_file_atomically: HDF5 never touches the disk. Writing through HDF5 itself,
/// a full disk left a file HDF5 could not close, and the process crashed at exit (SIGSEGV, issue #22).
///
/// Several processes (MPI): the file is written collectively through MPI-IO (HDF5's mpio driver)
/// under a temporary name: every process creates the same groups, datasets and attributes, and
/// writes its block of each dataset's rows (rows [n r / P, n (r + 1) / P) on process r of P) in one
/// collective write; the root renames the file once every process has written and closed it
/// without error. Every process makes every HDF5 call whatever its own failures (they are
/// collective), and the outcome is agreed on at the end.
class H5Out
{
public:
  H5Out(const std::string &name, bool parallel) : parallel_(parallel)
  {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); // our message instead of HDF5's error stack
    const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
    if (parallel_)
      {
        H5Pset_fapl_mpio(fapl, MPI_COMM_WORLD, MPI_INFO_NULL);
        dxpl_ = H5Pcreate(H5P_DATASET_XFER);
        H5Pset_dxpl_mpio(dxpl_, H5FD_MPIO_COLLECTIVE);
      }
    else
      H5Pset_fapl_core(fapl, 1 << 20, 0);
    file_ = H5Fcreate(name.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
    H5Pclose(fapl);
    ok_ = file_ >= 0;
  }
  /// The file's bytes (one process, after everything is written); empty if anything failed.
  std::string image()
  {
    if (!ok_ || H5Fflush(file_, H5F_SCOPE_GLOBAL) < 0)
      return ok_ = false, std::string();
    const ssize_t n = H5Fget_file_image(file_, nullptr, 0);
    std::string   bytes(n > 0 ? std::size_t(n) : 0, '\0');
    ok_ = n > 0 && H5Fget_file_image(file_, &bytes[0], bytes.size()) == n;
    return ok_ ? bytes : std::string();
  }
  bool  ok() const { return ok_; }
  hid_t file() const { return file_; }
  hid_t group(const std::string &name)
  {
    const hid_t g = go() ? H5Gcreate2(file_, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT) : -1;
    ok_ = ok_ && g >= 0;
    return g;
  }
  void close_group(hid_t g)
  {
    if (g >= 0)
      ok_ = H5Gclose(g) >= 0 && ok_;
  }
  template <class T>
  void dataset(hid_t where, const std::string &name, const std::vector<T> &data, hsize_t cols, const std::string &units)
  {
    if (!go() || where < 0)
      return;
    const bool    real    = std::is_same<T, double>::value;
    const hsize_t rows    = cols ? data.size() / cols : 0;
    const hsize_t dims[2] = {rows, cols};
    const int     rank    = cols > 1 ? 2 : 1;
    const hid_t   space   = H5Screate_simple(rank, dims, nullptr);
    const hid_t   set     = H5Dcreate2(where, name.c_str(), real ? H5T_IEEE_F64LE : H5T_STD_I64LE, space, H5P_DEFAULT,
                                       H5P_DEFAULT, H5P_DEFAULT);
    ok_ = ok_ && space >= 0 && set >= 0;
    const hid_t type = real ? H5T_NATIVE_DOUBLE : H5T_NATIVE_LLONG;
    if (set >= 0 && rows > 0)
      {
        if (!parallel_)
          ok_ = H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()) >= 0 && ok_;
        else
          {
            // This process's rows; a process without rows selects none but joins the write.
            const hsize_t P = parallel::size(), r = parallel::rank();
            const hsize_t lo = rows * r / P, hi = rows * (r + 1) / P;
            const hsize_t start[2] = {lo, 0}, count[2] = {hi - lo, cols};
            const hsize_t mdims[2] = {std::max<hsize_t>(hi - lo, 1), cols};
            const hid_t   mem      = H5Screate_simple(rank, mdims, nullptr);
            if (hi > lo)
              H5Sselect_hyperslab(space, H5S_SELECT_SET, start, nullptr, count, nullptr);
            else
              H5Sselect_none(space), H5Sselect_none(mem);
            ok_ = H5Dwrite(set, type, mem, space, dxpl_, data.data() + lo * cols) >= 0 && ok_;
            H5Sclose(mem);
          }
      }
    if (set >= 0)
      attribute(set, "units", units);
    if (set >= 0)
      ok_ = H5Dclose(set) >= 0 && ok_;
    if (space >= 0)
      H5Sclose(space);
  }
  void attribute(hid_t where, const char *name, const std::string &text)
  {
    if (!go() || where < 0)
      return;
    // A variable-length UTF-8 string: h5py reads it as str.
    const hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, H5T_VARIABLE);
    H5Tset_cset(type, H5T_CSET_UTF8);
    const hid_t space = H5Screate(H5S_SCALAR);
    const hid_t a     = H5Acreate2(where, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
    const char *c     = text.c_str();
    ok_               = a >= 0 && H5Awrite(a, type, &c) >= 0 && ok_;
    if (a >= 0)
      H5Aclose(a);
    H5Sclose(space);
    H5Tclose(type);
  }
  void attribute(hid_t where, const char *name, double x)
  {
    if (!go() || where < 0)
      return;
    const hid_t space = H5Screate(H5S_SCALAR);
    const hid_t a     = H5Acreate2(where, name, H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT);
    ok_               = a >= 0 && H5Awrite(a, H5T_NATIVE_DOUBLE, &x) >= 0 && ok_;
    if (a >= 0)
      H5Aclose(a);
    H5Sclose(space);
  }
  /// Closes the file; false if anything failed (the data may not be on disk). Under MPI: false
  /// if anything failed on any process.
  bool close()
  {
    if (file_ >= 0)
      ok_ = H5Fclose(file_) >= 0 && ok_;
    file_ = -1;
    if (dxpl_ >= 0)
      H5Pclose(dxpl_), dxpl_ = -1;
    if (parallel_)
      ok_ = parallel::min(std::uint64_t(ok_)) == 1;
    return ok_;
  }
  ~H5Out()
  {
    if (file_ >= 0)
      H5Fclose(file_);
    if (dxpl_ >= 0)
      H5Pclose(dxpl_);
  }

private:
  /// Whether to make the next call: one process stops at the first failure; under MPI every
  /// process goes on (the calls are collective) while the file is open.
  bool go() const { return parallel_ ? file_ >= 0 : ok_; }

  bool  parallel_;
  hid_t file_ = -1, dxpl_ = -1;
  bool  ok_   = false;
};

/// Under MPI: the root's verdict `why` on file `tmp` (empty: fine) sent to every process, which
/// all throw the same OutputError if it is not empty.
void throw_if_root_failed(const std::string &tmp, std::string why)
{
  parallel::broadcast(why);
  if (!why.empty())
    throw OutputError("cannot write '" + tmp + "': " + why);
}

/// Under MPI, before the collective write: the root reserves the file's size on disk (an upper
/// bound: the data plus 2 kB of metadata per dataset and 16 kB; HDF5 takes about 0.8 kB per
/// dataset), so that a full disk stops the run here, alike on every process. A write through
/// MPI-IO that fails on some processes only
/// leaves HDF5's collective calls out of step: on a full tmpfs the job hung at the close
/// (2026-12-24), where a failure before the file is opened stops cleanly.
void reserve_space(const std::string &tmp, const std::vector<SnapshotBlock> &blocks)
{
  std::string why;
  if (parallel::is_root())
    {
      std::size_t bytes = 16 << 10;
      for (const SnapshotBlock &b : blocks)
        {
          bytes += 8 * (b.points.size() + b.cells.size()) + 2 * 2048;
          for (const SnapshotBlock::Field &f : b.fields)
            bytes += 8 * (f.real.size() + f.integer.size()) + 2048;
        }
      const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd < 0)
        why = std::strerror(errno);
      else
        {
          const int err = ::posix_fallocate(fd, 0, off_t(bytes));
          ::close(fd);
          if (err != 0)
            {
              why = std::string(std::strerror(err)) + " (a snapshot of about " + std::to_string(bytes >> 10) + " kB)";
              std::error_code ec;
              std::filesystem::remove(tmp, ec);
            }
        }
    }
  throw_if_root_failed(tmp, why);
}

void write_hdf5(const std::string &path, const std::vector<SnapshotBlock> &blocks, double time)
{
  const bool        parallel = parallel::size() > 1;
  const std::string written  = parallel ? path + ".tmp" : path;
  if (parallel)
    reserve_space(written, blocks);
  H5Out h5(written, parallel);
  h5.attribute(h5.file(), "time", time);
  h5.attribute(h5.file(), "time_units", "s");
  h5.attribute(h5.file(), "format", "softgrains snapshot 2 (docs/outputs.md)");
  for (const SnapshotBlock &b : blocks)
    {
      const hid_t g = h5.group(b.name);
      h5.dataset(g, b.geometry_name, b.points, 3, "m");
      if (!b.topology_name.empty())
        h5.dataset(g, b.topology_name, b.cells, b.nodes_per_cell, "point index");
      for (const SnapshotBlock::Field &f : b.fields)
        if (!f.is_integer)
          h5.dataset(g, f.name, f.real, f.components, f.units);
        else
          h5.dataset(g, f.name, f.integer, f.components, f.units);
      h5.close_group(g);
    }
  if (parallel)
    {
      // Written collectively under the temporary name: the root commits it (or removes it).
      bool        ok = h5.close();
      std::string why;
      if (parallel::is_root())
        {
          std::error_code ec;
          if (ok)
            std::filesystem::rename(written, path, ec), why = ec ? ec.message() : "";
          else
            why = "parallel HDF5 failed (disk full?)";
          if (!why.empty())
            std::filesystem::remove(written, ec);
        }
      throw_if_root_failed(written, why);
      return;
    }
  const std::string bytes = h5.image();
  if (!h5.close() || bytes.empty())
    throw OutputError("cannot build the snapshot '" + path + "' in memory (HDF5 failed)");
  write_file_atomically(path, bytes); // a full disk: OutputError, the temporary removed
}

// ---- VTK XML (.vtu, base64 binary inline) -------------------------------------------------------

std::string base64(const std::string &in)
{
  static const char *abc = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string        out;
  out.reserve(4 * ((in.size() + 2) / 3));
  std::size_t i = 0;
  for (; i + 2 < in.size(); i += 3)
    {
      const unsigned v = (unsigned char)in[i] << 16 | (unsigned char)in[i + 1] << 8 | (unsigned char)in[i + 2];
      out += abc[v >> 18 & 63], out += abc[v >> 12 & 63], out += abc[v >> 6 & 63], out += abc[v & 63];
    }
  if (i + 1 == in.size())
    {
      const unsigned v = (unsigned char)in[i] << 16;
      out += abc[v >> 18 & 63], out += abc[v >> 12 & 63], out += "==";
    }
  else if (i + 2 == in.size())
    {
      const unsigned v = (unsigned char)in[i] << 16 | (unsigned char)in[i + 1] << 8;
      out += abc[v >> 18 & 63], out += abc[v >> 12 & 63], out += abc[v >> 6 & 63], out += '=';
    }
  return out;
}

/// <DataArray> in VTK's inline binary form: base64 of a UInt64 byte count followed by the data,
/// one stream (what VTK itself writes without compression, and what meshio reads).
template <class T>
void data_array(std::ostringstream &x, const char *type, const std::string &name, unsigned components,
                const std::vector<T> &v)
{
  std::string         bytes(sizeof(std::uint64_t) + v.size() * sizeof(T), '\0');
  const std::uint64_t n = v.size() * sizeof(T);
  std::memcpy(&bytes[0], &n, sizeof n);
  if (!v.empty())
    std::memcpy(&bytes[sizeof n], v.data(), n);
  x << "<DataArray type=\"" << type << "\" Name=\"" << name << "\" NumberOfComponents=\"" << components
    << "\" format=\"binary\">" << base64(bytes) << "</DataArray>\n";
}

std::string vtu(const SnapshotBlock &b)
{
  std::ostringstream x;
  const unsigned     np = b.n_points(), nc = b.n_cells();
  x << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
       "header_type=\"UInt64\">\n<UnstructuredGrid>\n<Piece NumberOfPoints=\""
    << np << "\" NumberOfCells=\"" << nc << "\">\n<Points>\n";
  data_array(x, "Float64", "Points", 3, b.points);
  x << "</Points>\n<Cells>\n";
  std::vector<long long> conn = b.cells, offsets(nc);
  std::vector<unsigned char> types(nc, (unsigned char)b.vtk_type);
  if (b.topology_name.empty())
    for (unsigned i = 0; i < np; ++i)
      conn.push_back(i);
  for (unsigned c = 0; c < nc; ++c)
    offsets[c] = (c + 1) * (long long)b.nodes_per_cell;
  data_array(x, "Int64", "connectivity", 1, conn);
  data_array(x, "Int64", "offsets", 1, offsets);
  data_array(x, "UInt8", "types", 1, types);
  x << "</Cells>\n";
  for (const bool on_cells : {false, true})
    {
      x << (on_cells ? "<CellData>\n" : "<PointData>\n");
      for (const SnapshotBlock::Field &f : b.fields)
        if (f.on_cells == on_cells)
          {
            if (!f.is_integer)
              data_array(x, "Float64", f.name, f.components, f.real);
            else
              data_array(x, "Int64", f.name, f.components, f.integer);
          }
      x << (on_cells ? "</CellData>\n" : "</PointData>\n");
    }
  x << "</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  return x.str();
}
} // namespace

std::vector<SnapshotBlock> snapshot_blocks(const Scene &scene, const std::vector<Contact> &contacts,
                                           const std::vector<NodeContact> &node_contacts, double h)
{
  std::vector<SnapshotBlock> out;
  const unsigned             N = scene.n_grains();
  auto id_of = [&](unsigned body) { // a rigid body's id; wall w is -1 - w
    return scene.is_wall(body) ? -1 - (long long)(body - N) : (long long)scene.grains[body].id;
  };
  if (N > 0)
    {
      SnapshotBlock b;
      b.name = "grains", b.geometry_name = "centres";
      std::vector<double>    vel, radius, rot, omega;
      std::vector<long long> id;
      for (unsigned i = 0; i < N; ++i)
        {
          push3(b.points, scene.position(i));
          push3(vel, scene.v[i].head<2>());
          radius.push_back(scene.grains[i].radius);
          rot.push_back(scene.q[i].z());
          omega.push_back(scene.v[i].z());
          id.push_back(scene.grains[i].id);
        }
      b.add("velocity", "m/s", false, 3, vel);
      b.add("radius", "m", false, 1, radius);
      b.add("rotation", "rad", false, 1, rot);
      b.add("angular_velocity", "rad/s", false, 1, omega);
      b.add("id", "index", false, 1, id);
      out.push_back(std::move(b));
    }
  {
    // Contacts as segments with their force per unit thickness (impulse / h). kind 0: rigid
    // contact (centre to centre, or centre to the point on the wall); kind 1: node contact of a
    // deformable grain (its node to the contact point on the other body).
    SnapshotBlock b;
    b.name = "contacts", b.geometry_name = "points", b.topology_name = "lines", b.nodes_per_cell = 2, b.vtk_type = 3;
    std::vector<double>    fn, ft, force, gap;
    std::vector<long long> pair, kind;
    auto add = [&](const Vec2 &p0, const Vec2 &p1, double rn, double rt, const Vec2 &n, const Vec2 &t, double g, long long a,
                   long long c, long long k) {
      const long long base = b.n_points();
      push3(b.points, p0), push3(b.points, p1);
      b.cells.insert(b.cells.end(), {base, base + 1});
      fn.push_back(rn / h), ft.push_back(rt / h), push3(force, (rn * n + rt * t) / h), gap.push_back(g);
      pair.insert(pair.end(), {a, c}), kind.push_back(k);
    };
    for (const Contact &c : contacts)
      add(scene.position(c.a), scene.is_wall(c.b) ? c.point : scene.position(c.b), c.rn, c.rt, c.n, c.t, c.gap, id_of(c.a),
          id_of(c.b), 0);
    for (const NodeContact &c : node_contacts)
      {
        const DeformableGrain &g = scene.deformable[c.ga];
        const long long other    = c.target == NodeContact::Target::segment ? (long long)scene.deformable[c.b].id() : id_of(c.b);
        add(g.position(c.node), c.point, c.rn, c.rt, c.n, c.t, c.gap, (long long)g.id(), other, 1);
      }
    b.add("normal_force", "N/m", true, 1, fn);
    b.add("tangential_force", "N/m", true, 1, ft);
    b.add("force", "N/m", true, 3, force);
    b.add("gap", "m", true, 1, gap);
    b.add("grain_ids", "index", true, 2, pair);
    b.add("kind", "0 rigid, 1 node", true, 1, kind);
    out.push_back(std::move(b));
  }
  {
    SnapshotBlock b;
    b.name = "walls", b.geometry_name = "points", b.topology_name = "lines", b.nodes_per_cell = 2, b.vtk_type = 3;
    std::vector<double>    force;
    std::vector<long long> id;
    for (unsigned w = 0; w < scene.walls.size(); ++w)
      {
        Vec2 a, c;
        wall_segment(scene, w, a, c);
        push3(b.points, a), push3(b.points, c);
        b.cells.insert(b.cells.end(), {2 * (long long)w, 2 * (long long)w + 1});
        id.push_back(-1 - (long long)w);
        force.push_back(scene.walls[w].force);
      }
    b.add("id", "index", true, 1, id);
    b.add("applied_force", "N/m", true, 1, force);
    out.push_back(std::move(b));
  }
  if (!scene.deformable.empty())
    {
      // Deformable grains: their meshes in the current configuration, with the mean dilatation J
      // of each cell and the volumetric strain -ln J (the colouring of Cantor's Fig. 1).
      SnapshotBlock b;
      // One cell kind per block: quadrilaterals (VTK_QUAD 9) or triangles (VTK_TRIANGLE 5).
      const unsigned nv = scene.deformable.front().mesh().nodes_per_cell();
      for (const DeformableGrain &g : scene.deformable)
        if (g.mesh().nodes_per_cell() != nv)
          throw OutputError("snapshot: deformable grains of one scene mix triangle and quadrilateral meshes");
      b.name = "deformable", b.geometry_name = "points", b.topology_name = "cells", b.nodes_per_cell = nv;
      b.vtk_type = nv == 3 ? 5 : 9;
      std::vector<double>    disp, J, eps;
      std::vector<long long> gid;
      for (const DeformableGrain &g : scene.deformable)
        {
          const long long base = b.n_points();
          for (unsigned a = 0; a < g.mesh().n_nodes(); ++a)
            {
              push3(b.points, g.position(a));
              disp.insert(disp.end(), {g.u(2 * a), g.u(2 * a + 1), 0.});
            }
          const std::vector<double> Jc = g.cell_dilatation();
          for (unsigned c = 0; c < g.mesh().cells.size(); ++c)
            {
              const auto &v = g.mesh().cells[c]; // deal.II order 0,1,2,3 -> counter-clockwise 0,1,3,2
              if (nv == 3)
                b.cells.insert(b.cells.end(), {base + v[0], base + v[1], base + v[2]});
              else
                b.cells.insert(b.cells.end(), {base + v[0], base + v[1], base + v[3], base + v[2]});
              J.push_back(Jc[c]);
              eps.push_back(-std::log(Jc[c]));
              gid.push_back((long long)g.id());
            }
        }
      b.add("displacement", "m", false, 3, disp);
      b.add("J", "1", true, 1, J);
      b.add("volumetric_strain", "1", true, 1, eps);
      b.add("grain_id", "index", true, 1, gid);
      out.push_back(std::move(b));
    }
  return out;
}

SnapshotWriter::SnapshotWriter(const std::string &run_directory) : directory_(run_directory)
{
  if (!parallel::is_root()) // the root writes the files (core/parallel.h)
    return;
  std::error_code ec;
  std::filesystem::create_directories(directory_ + "/snapshots", ec);
  if (ec)
    throw OutputError("cannot create '" + directory_ + "/snapshots': " + ec.message());
}

void SnapshotWriter::write(const Scene &scene, const std::vector<Contact> &contacts,
                           const std::vector<NodeContact> &node_contacts, double h, double time)
{
  char name[64];
  std::snprintf(name, sizeof name, "snapshots/snapshot_%04zu", entries_.size());
  const std::vector<SnapshotBlock> blocks = snapshot_blocks(scene, contacts, node_contacts, h);
  const std::string                base   = directory_ + "/" + name;
  write_hdf5(base + ".h5", blocks, time);
  Entry e{name, time, {}};
  for (const SnapshotBlock &b : blocks)
    {
      write_file_atomically(base + "_" + b.name + ".vtu", vtu(b));
      e.blocks.push_back(b.name);
    }
  entries_.push_back(e);
  write_index();
}

void SnapshotWriter::write_index() const
{
  // ParaView's PVD reader: one DataSet per block and time; the parts of one time step form a
  // multiblock dataset (grains, contacts, walls, deformable).
  std::ostringstream x;
  x << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n<Collection>\n";
  for (const Entry &e : entries_)
    {
      // A run resumed in another folder has its earlier snapshots in the list but not on disk.
      if (!std::filesystem::exists(directory_ + "/" + e.file + ".h5"))
        continue;
      char t[32];
      std::snprintf(t, sizeof t, "%.10g", e.time);
      for (std::size_t k = 0; k < e.blocks.size(); ++k)
        x << "<DataSet timestep=\"" << t << "\" part=\"" << k << "\" name=\"" << e.blocks[k] << "\" file=\"" << e.file
          << "_" << e.blocks[k] << ".vtu\"/>\n";
    }
  x << "</Collection>\n</VTKFile>\n";
  write_file_atomically(directory_ + "/snapshots.pvd", x.str());
}

void SnapshotWriter::save_state(BinaryOut &out) const
{
  out.put(std::uint64_t(entries_.size()));
  for (const Entry &e : entries_)
    {
      out.put(e.file), out.put(e.time);
      out.put(std::uint64_t(e.blocks.size()));
      for (const std::string &b : e.blocks)
        out.put(b);
    }
}

void SnapshotWriter::load_state(BinaryIn &in)
{
  entries_.resize(in.count(8));
  for (Entry &e : entries_)
    {
      in.get(e.file), in.get(e.time);
      e.blocks.resize(in.count(8));
      for (std::string &b : e.blocks)
        in.get(b);
    }
  write_index(); // drops snapshots written after the checkpoint from the index
}
} // namespace softgrains
