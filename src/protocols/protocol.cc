#include <softgrains/io/parameter_helpers.h>
#include <softgrains/io/parameters.h>
#include <softgrains/protocols/biaxial.h>
#include <softgrains/protocols/calibration.h>
#include <softgrains/protocols/compaction.h>
#include <softgrains/protocols/deposition.h>
#include <softgrains/protocols/dynamics.h>
#include <softgrains/protocols/isotropic_cycle.h>
#include <softgrains/protocols/triaxial.h>
#include <softgrains/protocols/protocol.h>

#include <deal.II/base/parameter_handler.h>

namespace softgrains
{
namespace
{
/// The registry: a protocol's name, what it does (for --print-parameters), its parameters and
/// its factory. Adding a protocol is one line here (an explicit table rather than static
/// registration objects, which a static library may drop at link time).
struct Entry
{
  const char *name;
  const char *doc;
  void (*declare)(dealii::ParameterHandler &);
  void (*parse)(dealii::ParameterHandler &, RunParameters &, bool);
  std::shared_ptr<const Protocol> (*create)();
  bool spheres = false; ///< a 3D sphere protocol: it reads the shared sphere scene (dem/sphere_scene.h)
};

template <class P>
std::shared_ptr<const Protocol> make()
{
  return std::make_shared<const P>();
}

const Entry protocols[] = {
  {"compaction",
   "isotropic compaction in a pressure-controlled box of four force-driven walls, one output row per stable state "
   "(subsection Compaction)",
   &CompactionProtocol::declare_parameters, &CompactionProtocol::parse_parameters, &make<CompactionProtocol>},
  {"calibration",
   "one deformable grain of diameter 'Mean diameter' between four rigid frictionless walls, box side = diameter at "
   "the start (phi_p,0 = pi/4), driven through 'Packing fractions' or 'Pressure levels' (Cantor et al. 2020, Fig. 5; "
   "subsection Calibration)",
   &CalibrationProtocol::declare_parameters, &CalibrationProtocol::parse_parameters, &make<CalibrationProtocol>},
  {"dynamics",
   "free dynamics of the scene (subsection Scene: walls; the grains of subsection Sample, with the velocities of a "
   "positions file) for 'Duration', with a time series of energies, momenta and wall forces (subsection Dynamics)",
   &DynamicsProtocol::declare_parameters, &DynamicsProtocol::parse_parameters, &make<DynamicsProtocol>},
  {"biaxial",
   "biaxial compression: the sample compacted isotropically to 'Confining pressure' (the criteria of subsection "
   "Compaction), then the top wall driven down at 'Axial strain rate' with the lateral walls at the confining "
   "pressure; one row per 'Output interval' of axial strain, the peak and residual friction angles and the "
   "dilatancy in summary.json (subsection Biaxial)",
   &BiaxialProtocol::declare_parameters, &BiaxialProtocol::parse_parameters, &make<BiaxialProtocol>},
  {"isotropic cycle",
   "3D spheres (DEM): a random gas in a periodic box compressed to 'Initial volume fraction', relaxed, then "
   "compressed to 'Maximum volume fraction' and back along a cosine; pressure, Z, Z*, rattlers per row, the jamming "
   "fraction and Göncü & Luding's Eq. 1-3 fits in summary.json (subsections Isotropic cycle, Spheres, DEM, Contact laws)",
   &IsotropicCycleProtocol::declare_parameters, &IsotropicCycleProtocol::parse_parameters,
   &make<IsotropicCycleProtocol>, true},
  {"triaxial",
   "3D spheres (DEM): a random gas compressed in a periodic box to 'Initial volume fraction' and relaxed (mean "
   "stress p0), then shortened along z at 'Axial strain rate' with sigma_xx = sigma_yy = p0; the peak friction "
   "angle, sliding fraction and Z there, and the hypoplastic C1-C4 in summary.json (subsections Triaxial, Spheres, "
   "DEM, Contact laws)",
   &TriaxialProtocol::declare_parameters, &TriaxialProtocol::parse_parameters, &make<TriaxialProtocol>, true},
  {"box compression",
   "3D spheres (DEM) under gravity: a random gas in a box periodic in x and y with a floor settles, x and y shrink "
   "at 'Strain rate' to 'Final side', the packing settles; its bulk packing fraction and Z in summary.json, the "
   "profile in profile.csv (seed 003; subsections Box compression, Spheres, DEM, Contact laws)",
   &BoxCompressionProtocol::declare_parameters, &BoxCompressionProtocol::parse_parameters,
   &make<BoxCompressionProtocol>, true},
  {"pouring",
   "3D spheres (DEM) under gravity: a random gas in a vertical cylinder falls onto its floor and settles; the bulk "
   "packing fraction and Z in summary.json, the profile in profile.csv (seed 003; subsections Pouring, Spheres, DEM, "
   "Contact laws)",
   &PouringProtocol::declare_parameters, &PouringProtocol::parse_parameters, &make<PouringProtocol>, true},
};
} // namespace

std::vector<std::string> protocol_names()
{
  std::vector<std::string> names;
  for (const Entry &e : protocols)
    names.emplace_back(e.name);
  return names;
}

void declare_protocol_parameters(dealii::ParameterHandler &prm)
{
  std::string pattern, doc = "What the run does (its protocol).";
  for (const Entry &e : protocols)
    {
      pattern += (pattern.empty() ? "" : "|") + std::string(e.name);
      doc += std::string(" ") + e.name + ": " + e.doc + ".";
    }
  prm.declare_entry("Driver", protocols[0].name, dealii::Patterns::Selection(pattern), doc);
  for (const Entry &e : protocols)
    e.declare(prm);
  SphereSceneSettings::declare_parameters(prm);
}

std::shared_ptr<const Protocol> parse_protocol(dealii::ParameterHandler &prm, RunParameters &p)
{
  p.driver = prm.get("Driver");
  std::shared_ptr<const Protocol> selected;
  bool                            spheres = false;
  for (const Entry &e : protocols)
    spheres = spheres || (p.driver == e.name && e.spheres);
  // First: a sphere protocol's own checks may read the sphere scene.
  SphereSceneSettings::parse_parameters(prm, p, spheres);
  for (const Entry &e : protocols)
    {
      e.parse(prm, p, p.driver == e.name);
      if (p.driver == e.name)
        selected = e.create();
    }
  if (!selected)
    invalid(p.file, "parameter 'Driver'", "unknown protocol '" + p.driver + "'");
  return selected;
}
} // namespace softgrains
