#include <softgrains/io/atomic_file.h>
#include <softgrains/io/binary_stream.h>
#include <softgrains/io/snapshot_writer.h>

#include <hdf5.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

namespace softgrains
{
namespace
{
void dataset(hid_t group, const char *name, const std::vector<double> &data, hsize_t rows, hsize_t cols)
{
  const hsize_t dims[2] = {rows, cols};
  const hid_t   space   = H5Screate_simple(cols > 1 ? 2 : 1, dims, nullptr);
  const hid_t   set     = H5Dcreate2(group, name, H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (rows > 0)
    H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data());
  H5Dclose(set);
  H5Sclose(space);
}

void dataset(hid_t group, const char *name, const std::vector<long long> &data, hsize_t rows, hsize_t cols)
{
  const hsize_t dims[2] = {rows, cols};
  const hid_t   space   = H5Screate_simple(cols > 1 ? 2 : 1, dims, nullptr);
  const hid_t   set     = H5Dcreate2(group, name, H5T_STD_I64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (rows > 0)
    H5Dwrite(set, H5T_NATIVE_LLONG, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data());
  H5Dclose(set);
  H5Sclose(space);
}
} // namespace

SnapshotWriter::SnapshotWriter(const std::string &run_directory) : directory_(run_directory)
{
  std::filesystem::create_directories(directory_ + "/snapshots");
}

void SnapshotWriter::write(const Scene &scene, const std::vector<Contact> &contacts, double h, double time)
{
  char name[64];
  std::snprintf(name, sizeof name, "snapshots/snapshot_%04zu.h5", entries_.size());
  const std::string path = directory_ + "/" + name;
  const unsigned    N    = scene.n_grains();

  const hid_t file = H5Fcreate(temporary_name(path).c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file < 0)
    throw std::runtime_error("cannot create HDF5 file '" + temporary_name(path) + "'");
  {
    std::vector<double>    x(3 * N), vel(3 * N), radius(N), rot(N), omega(N);
    std::vector<long long> id(N);
    for (unsigned i = 0; i < N; ++i)
      {
        x[3 * i] = scene.q[i].x(), x[3 * i + 1] = scene.q[i].y(), x[3 * i + 2] = 0.;
        vel[3 * i] = scene.v[i].x(), vel[3 * i + 1] = scene.v[i].y(), vel[3 * i + 2] = 0.;
        radius[i] = scene.grains[i].radius;
        rot[i]    = scene.q[i].z();
        omega[i]  = scene.v[i].z();
        id[i]     = scene.grains[i].id;
      }
    const hid_t g = H5Gcreate2(file, "grains", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    dataset(g, "centres", x, N, 3);
    dataset(g, "velocity", vel, N, 3);
    dataset(g, "radius", radius, N, 1);
    dataset(g, "rotation", rot, N, 1);
    dataset(g, "angular_velocity", omega, N, 1);
    dataset(g, "id", id, N, 1);
    H5Gclose(g);
  }
  {
    const unsigned         M = contacts.size();
    std::vector<double>    pts(6 * M), fn(M), ft(M), force(3 * M), gap(M);
    std::vector<long long> lines(2 * M), pair(2 * M);
    for (unsigned k = 0; k < M; ++k)
      {
        const Contact &c  = contacts[k];
        const Vec2     p0 = scene.position(c.a);
        const Vec2     p1 = scene.is_wall(c.b) ? c.point : scene.position(c.b);
        pts[6 * k] = p0.x(), pts[6 * k + 1] = p0.y(), pts[6 * k + 2] = 0.;
        pts[6 * k + 3] = p1.x(), pts[6 * k + 4] = p1.y(), pts[6 * k + 5] = 0.;
        lines[2 * k] = 2 * k, lines[2 * k + 1] = 2 * k + 1;
        fn[k] = c.rn / h;
        ft[k] = c.rt / h;
        const Vec2 f = (c.rn * c.n + c.rt * c.t) / h;
        force[3 * k] = f.x(), force[3 * k + 1] = f.y(), force[3 * k + 2] = 0.;
        gap[k]      = c.gap;
        pair[2 * k] = scene.grains[c.a].id;
        pair[2 * k + 1] = scene.is_wall(c.b) ? -1 - (long long)(c.b - N) : (long long)scene.grains[c.b].id;
      }
    const hid_t g = H5Gcreate2(file, "contacts", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    dataset(g, "points", pts, 2 * M, 3);
    dataset(g, "lines", lines, M, 2);
    dataset(g, "normal_force", fn, M, 1);
    dataset(g, "tangential_force", ft, M, 1);
    dataset(g, "force", force, M, 3);
    dataset(g, "gap", gap, M, 1);
    dataset(g, "grain_ids", pair, M, 2); // wall w is -1 - w
    H5Gclose(g);
  }
  {
    // Each wall as a segment spanning the grains' extent along it.
    const unsigned W = scene.walls.size();
    Vec2 lo = scene.position(0), hi = lo;
    for (unsigned i = 0; i < scene.n_bodies(); ++i)
      lo = lo.cwiseMin(scene.position(i)), hi = hi.cwiseMax(scene.position(i));
    const double           ext = (hi - lo).norm();
    std::vector<double>    pts(6 * W);
    std::vector<long long> lines(2 * W);
    for (unsigned w = 0; w < W; ++w)
      {
        const Vec2 p = scene.position(scene.wall_body(w)), t(-scene.walls[w].normal.y(), scene.walls[w].normal.x());
        const Vec2 a = p - 0.6 * ext * t, b = p + 0.6 * ext * t;
        pts[6 * w] = a.x(), pts[6 * w + 1] = a.y(), pts[6 * w + 2] = 0.;
        pts[6 * w + 3] = b.x(), pts[6 * w + 4] = b.y(), pts[6 * w + 5] = 0.;
        lines[2 * w] = 2 * w, lines[2 * w + 1] = 2 * w + 1;
      }
    const hid_t g = H5Gcreate2(file, "walls", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    dataset(g, "points", pts, 2 * W, 3);
    dataset(g, "lines", lines, W, 2);
    H5Gclose(g);
  }
  unsigned n_nodes = 0, n_cells = 0;
  if (!scene.deformable.empty())
    {
      // Deformable grains: their meshes in the current configuration, with the mean dilatation
      // J of each cell and the volumetric strain -ln J (the colouring of Cantor's Fig. 1).
      std::vector<double>    pts, disp, J, eps, gid;
      std::vector<long long> quads;
      for (const DeformableGrain &g : scene.deformable)
        {
          const unsigned base = n_nodes;
          for (unsigned a = 0; a < g.mesh().n_nodes(); ++a)
            {
              const Vec2 x = g.position(a);
              pts.insert(pts.end(), {x.x(), x.y(), 0.});
              disp.insert(disp.end(), {g.u(2 * a), g.u(2 * a + 1), 0.});
            }
          const std::vector<double> Jc = g.cell_dilatation();
          for (unsigned c = 0; c < g.mesh().cells.size(); ++c)
            {
              const auto &v = g.mesh().cells[c]; // deal.II order 0,1,2,3 -> counter-clockwise 0,1,3,2
              quads.insert(quads.end(), {base + v[0], base + v[1], base + v[3], base + v[2]});
              J.push_back(Jc[c]);
              eps.push_back(-std::log(Jc[c]));
              gid.push_back(double(g.id()));
            }
          n_nodes += g.mesh().n_nodes();
          n_cells += g.mesh().cells.size();
        }
      const hid_t g = H5Gcreate2(file, "deformable", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
      dataset(g, "points", pts, n_nodes, 3);
      dataset(g, "displacement", disp, n_nodes, 3);
      dataset(g, "cells", quads, n_cells, 4);
      dataset(g, "J", J, n_cells, 1);
      dataset(g, "volumetric_strain", eps, n_cells, 1);
      dataset(g, "grain_id", gid, n_cells, 1);
      H5Gclose(g);
    }
  H5Fclose(file);
  commit_file(path);
  entries_.push_back({name, time, N, unsigned(contacts.size()), unsigned(scene.walls.size()), n_nodes, n_cells});
  write_xdmf();
}

void SnapshotWriter::write_xdmf() const
{
  std::ostringstream x;
  auto item = [&](const std::string &file, const std::string &set, const std::string &dims, const char *type) {
    x << "<DataItem Dimensions=\"" << dims << "\" NumberType=\"" << type << "\" Precision=\"8\" Format=\"HDF\">" << file
      << ":" << set << "</DataItem>";
  };
  // <Attribute> of one dataset: scalar if dims has one number, vector if it is "n 3".
  auto attribute = [&](const std::string &file, const std::string &block, const char *name, const char *center,
                       const std::string &dims, const char *type = "Float") {
    const bool vector = dims.find(' ') != std::string::npos;
    x << "  <Attribute Name=\"" << name << "\" AttributeType=\"" << (vector ? "Vector" : "Scalar") << "\" Center=\""
      << center << "\">";
    item(file, "/" + block + "/" + name, dims, type);
    x << "</Attribute>\n";
  };
  auto collection = [&](const char *block) {
    x << "<Grid Name=\"" << block << "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (const Entry &e : entries_)
      {
        // A run resumed in another folder (a checkpoint carried to another machine) has its
        // earlier snapshots in the list but not on disk: ParaView would stop at the first one.
        if (!std::filesystem::exists(directory_ + "/" + e.file))
          continue;
        x << " <Grid Name=\"" << block << "\" GridType=\"Uniform\"><Time Value=\"" << e.time << "\"/>\n";
        const std::string N = std::to_string(e.n_grains), M = std::to_string(e.n_contacts), W = std::to_string(e.n_walls);
        if (std::string(block) == "deformable")
          {
            const std::string nn = std::to_string(e.n_nodes), nc = std::to_string(e.n_cells);
            x << "  <Topology TopologyType=\"Quadrilateral\" NumberOfElements=\"" << nc << "\">";
            item(e.file, "/deformable/cells", nc + " 4", "Int");
            x << "</Topology>\n  <Geometry GeometryType=\"XYZ\">";
            item(e.file, "/deformable/points", nn + " 3", "Float");
            x << "</Geometry>\n";
            for (const char *a : {"J", "volumetric_strain", "grain_id"})
              attribute(e.file, block, a, "Cell", nc);
            attribute(e.file, block, "displacement", "Node", nn + " 3");
          }
        else if (std::string(block) == "grains")
          {
            x << "  <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << N << "\" NodesPerElement=\"1\"/>\n  <Geometry GeometryType=\"XYZ\">";
            item(e.file, "/grains/centres", N + " 3", "Float");
            x << "</Geometry>\n";
            for (const char *a : {"radius", "rotation", "angular_velocity"})
              attribute(e.file, block, a, "Node", N);
            attribute(e.file, block, "id", "Node", N, "Int");
            attribute(e.file, block, "velocity", "Node", N + " 3");
          }
        else
          {
            const std::string &n = std::string(block) == "contacts" ? M : W;
            x << "  <Topology TopologyType=\"Polyline\" NumberOfElements=\"" << n << "\" NodesPerElement=\"2\">";
            item(e.file, std::string("/") + block + "/lines", n + " 2", "Int");
            x << "</Topology>\n  <Geometry GeometryType=\"XYZ\">";
            item(e.file, std::string("/") + block + "/points", std::to_string(2 * std::stoul(n)) + " 3", "Float");
            x << "</Geometry>\n";
            if (std::string(block) == "contacts")
              {
                for (const char *a : {"normal_force", "tangential_force", "gap"})
                  attribute(e.file, block, a, "Cell", M);
                attribute(e.file, block, "force", "Cell", M + " 3");
              }
          }
        x << " </Grid>\n";
      }
    x << "</Grid>\n";
  };
  x << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<Xdmf Version=\"2.0\">\n<Domain>\n";
  if (!entries_.empty() && entries_.back().n_cells > 0)
    collection("deformable");
  if (!entries_.empty() && entries_.back().n_grains > 0)
    {
      collection("grains");
      collection("contacts");
    }
  collection("walls");
  x << "</Domain>\n</Xdmf>\n";
  write_file_atomically(directory_ + "/snapshots.xdmf", x.str());
}

void SnapshotWriter::save_state(BinaryOut &out) const
{
  out.put(std::uint64_t(entries_.size()));
  for (const Entry &e : entries_)
    out.put(e.file), out.put(e.time), out.put(e.n_grains), out.put(e.n_contacts), out.put(e.n_walls), out.put(e.n_nodes),
      out.put(e.n_cells);
}

void SnapshotWriter::load_state(BinaryIn &in)
{
  entries_.resize(in.count(8));
  for (Entry &e : entries_)
    in.get(e.file), in.get(e.time), in.get(e.n_grains), in.get(e.n_contacts), in.get(e.n_walls), in.get(e.n_nodes),
      in.get(e.n_cells);
  write_xdmf(); // drops snapshots written after the checkpoint from the index
}
} // namespace softgrains
