#include <softgrains/dem/sphere_observables.h>
#include <softgrains/dem/sphere_snapshots.h>
#include <softgrains/io/atomic_file.h>
#include <softgrains/io/binary_stream.h>

#include <cstdio>
#include <filesystem>
#include <sstream>

namespace softgrains
{
SphereSnapshots::SphereSnapshots(const std::string &run_directory, bool enabled) : dir_(run_directory), enabled_(enabled)
{
  if (!enabled_)
    return;
  std::error_code ec;
  std::filesystem::create_directories(dir_ + "/snapshots", ec);
  if (ec)
    throw OutputError("cannot create '" + dir_ + "/snapshots': " + ec.message());
}

void SphereSnapshots::save_state(BinaryOut &out) const { out.put(times_); }
void SphereSnapshots::load_state(BinaryIn &in) { in.get(times_); }

void SphereSnapshots::write(const Particles &p, const Domain &d, const DemStepper &st)
{
  if (!enabled_)
    return;
  const unsigned                      n      = p.n_spheres();
  const std::vector<PairContactForce> forces = pair_contact_forces(p, d, st);
  std::vector<unsigned>               contacts(n, 0);
  for (const PairContactForce &f : forces)
    ++contacts[f.i], ++contacts[f.j];
  std::ostringstream o;
  char               buf[160];
  o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
       "<UnstructuredGrid>\n<Piece NumberOfPoints=\""
    << n << "\" NumberOfCells=\"" << n << "\">\n<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (unsigned s = 0; s < n; ++s)
    {
      const Vec3 x = d.wrap(p.sphere_x[s]);
      std::snprintf(buf, sizeof buf, "%.9g %.9g %.9g\n", x.x(), x.y(), x.z());
      o << buf;
    }
  o << "</DataArray>\n</Points>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (unsigned s = 0; s < n; ++s)
    o << s << "\n";
  o << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (unsigned s = 0; s < n; ++s)
    o << s + 1 << "\n";
  o << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (unsigned s = 0; s < n; ++s)
    o << "1\n"; // VTK_VERTEX
  o << "</DataArray>\n</Cells>\n<PointData Scalars=\"radius\">\n";
  o << "<DataArray type=\"Float64\" Name=\"radius\" format=\"ascii\">\n";
  for (unsigned s = 0; s < n; ++s)
    {
      std::snprintf(buf, sizeof buf, "%.9g\n", p.radius[s]);
      o << buf;
    }
  o << "</DataArray>\n";
  auto vec = [&](const char *name, const std::vector<Vec3> &v) {
    o << "<DataArray type=\"Float64\" Name=\"" << name << "\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    for (unsigned s = 0; s < n; ++s)
      {
        const Vec3 &x = v[p.body[s]];
        std::snprintf(buf, sizeof buf, "%.6g %.6g %.6g\n", x.x(), x.y(), x.z());
        o << buf;
      }
    o << "</DataArray>\n";
  };
  vec("velocity", p.v);
  vec("angular_velocity", p.omega);
  auto ints = [&](const char *name, auto value) {
    o << "<DataArray type=\"Int32\" Name=\"" << name << "\" format=\"ascii\">\n";
    for (unsigned s = 0; s < n; ++s)
      o << value(s) << "\n";
    o << "</DataArray>\n";
  };
  ints("material", [&](unsigned s) { return unsigned(p.material[s]); });
  ints("body", [&](unsigned s) { return p.body[s]; });
  ints("contacts", [&](unsigned s) { return contacts[s]; });
  o << "</PointData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  std::snprintf(buf, sizeof buf, "snapshots/spheres_%04u.vtu", count());
  write_file_atomically(dir_ + "/" + buf, o.str());
  write_contacts(p, d, forces);
  times_.push_back(st.time());
  std::ostringstream x;
  x << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n<Collection>\n";
  for (unsigned k = 0; k < count(); ++k)
    {
      std::snprintf(buf, sizeof buf, "<DataSet timestep=\"%.10g\" part=\"0\" file=\"snapshots/spheres_%04u.vtu\"/>\n", times_[k], k);
      x << buf;
      std::snprintf(buf, sizeof buf, "<DataSet timestep=\"%.10g\" part=\"1\" file=\"snapshots/contacts_%04u.vtu\"/>\n", times_[k], k);
      x << buf;
    }
  x << "</Collection>\n</VTKFile>\n";
  write_file_atomically(dir_ + "/snapshots.pvd", x.str());
}
void SphereSnapshots::write_contacts(const Particles &p, const Domain &d, const std::vector<PairContactForce> &forces)
{
  // One line per touching sphere pair, from the centre of i (in the box) to that of the image of
  // j it touches; the force on j at this state.
  const std::size_t  m = forces.size();
  std::ostringstream o;
  char               buf[200];
  o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
       "<UnstructuredGrid>\n<Piece NumberOfPoints=\""
    << 2 * m << "\" NumberOfCells=\"" << m << "\">\n<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const PairContactForce &f : forces)
    {
      const Vec3 a = d.wrap(p.sphere_x[f.i]), b = a + f.d;
      std::snprintf(buf, sizeof buf, "%.9g %.9g %.9g\n%.9g %.9g %.9g\n", a.x(), a.y(), a.z(), b.x(), b.y(), b.z());
      o << buf;
    }
  o << "</DataArray>\n</Points>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < m; ++k)
    o << 2 * k << " " << 2 * k + 1 << "\n";
  o << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < m; ++k)
    o << 2 * (k + 1) << "\n";
  o << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < m; ++k)
    o << "3\n"; // VTK_LINE
  o << "</DataArray>\n</Cells>\n<CellData Scalars=\"normal_force\">\n";
  auto scalars = [&](const char *name, auto value) {
    o << "<DataArray type=\"Float64\" Name=\"" << name << "\" format=\"ascii\">\n";
    for (const PairContactForce &f : forces)
      {
        std::snprintf(buf, sizeof buf, "%.9g\n", value(f));
        o << buf;
      }
    o << "</DataArray>\n";
  };
  scalars("normal_force", [](const PairContactForce &f) { return f.fn; });
  scalars("tangential_force", [](const PairContactForce &f) { return f.ft.norm(); });
  o << "<DataArray type=\"Float64\" Name=\"force\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const PairContactForce &f : forces)
    {
      const Vec3 F = f.fn * f.d.normalized() + f.ft;
      std::snprintf(buf, sizeof buf, "%.9g %.9g %.9g\n", F.x(), F.y(), F.z());
      o << buf;
    }
  o << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"sliding\" format=\"ascii\">\n";
  for (const PairContactForce &f : forces)
    o << (f.sliding ? 1 : 0) << "\n";
  o << "</DataArray>\n</CellData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  std::snprintf(buf, sizeof buf, "snapshots/contacts_%04u.vtu", count());
  write_file_atomically(dir_ + "/" + buf, o.str());
}
} // namespace softgrains
