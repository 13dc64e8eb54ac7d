#include <softgrains/dem/sphere_snapshots.h>
#include <softgrains/io/atomic_file.h>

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

void SphereSnapshots::write(const Particles &p, const Domain &d, const DemStepper &st)
{
  if (!enabled_)
    return;
  const unsigned        n = p.n_spheres();
  std::vector<unsigned> contacts(n, 0);
  for (const auto &list : st.pairs().by_law)
    for (const PairEntry &e : list)
      if (separation(p, d, e).norm() < p.radius[e.i] + p.radius[e.j])
        ++contacts[e.i], ++contacts[e.j];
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
  times_.push_back(st.time());
  std::ostringstream x;
  x << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n<Collection>\n";
  for (unsigned k = 0; k < count(); ++k)
    {
      std::snprintf(buf, sizeof buf, "<DataSet timestep=\"%.10g\" part=\"0\" file=\"snapshots/spheres_%04u.vtu\"/>\n", times_[k], k);
      x << buf;
    }
  x << "</Collection>\n</VTKFile>\n";
  write_file_atomically(dir_ + "/snapshots.pvd", x.str());
}
} // namespace softgrains
