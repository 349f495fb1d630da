#include "gwflow/continuum/foam_case.hpp"

#include <fmt/core.h>
#include <fmt/os.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "gwflow/io/schema.hpp"

namespace gwflow {
namespace fs = std::filesystem;

namespace {
constexpr double kColumnWidth = 1e-3;  // L_x = L_y [m]: one cell each way, any size will do

void write(const fs::path& path, const std::string& cls, const std::string& body) {
  auto f = fmt::output_file(path.string());
  f.print("FoamFile\n{{\n    version 2.0;\n    format ascii;\n    class {};\n    object {};\n}}\n// written by gwflow foam\n\n{}",
          cls, path.filename().string(), body);
}

// The two end patches along x: the column's cyclic pair, or the box's walls.
struct Ends {
  const char* first;
  const char* second;
  bool walls;  // the box's free-slip, adiabatic walls, else the cyclic pair
};
constexpr Ends kCyclicEnds{"inlet", "outlet", false}, kWallEnds{"left", "right", true};

// A field with five patches: bed, lid, the two ends (`first`, `second`: their entries), the empty sides.
std::string field(const std::string& dims, const std::string& internal, const std::string& bottom, const std::string& top,
                  Ends ends, const std::string& first, const std::string& second) {
  return fmt::format("dimensions {};\ninternalField {};\nboundaryField\n{{\n    bottom {}\n    top {}\n    {} {}\n"
                     "    {} {}\n    sides {{ type empty; }}\n}}\n",
                     dims, internal, bottom, top, ends.first, first, ends.second, second);
}

std::string thermo(double rho, double mu) {
  return fmt::format(
      "thermoType\n{{\n    type heRhoThermo; mixture pureMixture; transport const; thermo hConst;\n"
      "    equationOfState rhoConst; specie specie; energy sensibleInternalEnergy;\n}}\n"
      "mixture\n{{\n    specie {{ molWeight 100; }}\n    equationOfState {{ rho {:.9g}; }}\n"
      "    thermodynamics {{ Cp 4000; Hf 0; }}\n    transport {{ mu {:.9g}; Pr 1; }}\n}}\n",
      rho, mu);
}

double gravity_x(const Scene& s) { return s.gravity * std::sin(s.slope); }
}  // namespace

std::vector<double> pressure_jump(const Scene& s, const std::vector<double>& solid_fraction) {
  std::vector<double> J;
  J.reserve(solid_fraction.size());
  for (double a : solid_fraction)
    J.push_back(-(s.grains.density * a + s.fluid_properties.density * (1.0 - a)) * gravity_x(s) * kColumnWidth);
  return J;
}

// A nonuniform scalar list, as OpenFOAM reads one (a field's cells, a jump's faces).
std::string scalar_list(const std::vector<double>& values) {
  std::string list = fmt::format("nonuniform List<scalar> {}\n(\n", values.size());
  for (double v : values) list += fmt::format("{:.12g}\n", v);
  return list + ")";
}

void update_pressure_jump(const std::string& path, const std::vector<double>& jump) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error(fmt::format("{}: cannot open", path));
  std::stringstream ss;
  ss << f.rdbuf();
  std::string text = ss.str();
  const auto inlet = text.find("inlet", text.find("boundaryField"));
  const auto key = inlet == std::string::npos ? inlet : text.find("jump", inlet);
  if (key == std::string::npos) throw std::runtime_error(fmt::format("{}: no jump on the inlet patch", path));
  // A uniform jump ends at the first ';'; a list at the ';' after its closing ')'.
  const auto semicolon = text.find(';', key);
  const auto open = text.find('(', key);
  const auto stop = (open != std::string::npos && open < semicolon) ? text.find(';', text.find(')', open)) : semicolon;
  if (stop == std::string::npos) throw std::runtime_error(fmt::format("{}: unterminated jump entry", path));
  text.replace(key, stop - key, "jump " + scalar_list(jump));
  std::ofstream(path) << text;
}

namespace {

// What the column and the box share: the schemes and solvers, gravity, both phases' properties and
// every closure (the kinetic theory, the frictional stress, the drag).
void write_models(const Scene& s, const fs::path& dir) {
  const double rho_s = s.grains.density, d = s.grains.diameter;
  // Schemes and solvers as in the twoPhaseEulerFoam fluidisedBed tutorial, except p_rgh: GAMG
  // diverges on the one-cell cyclic, PCG does not.
  write(dir / "system/fvSchemes", "dictionary",
        "ddtSchemes { default Euler; }\ngradSchemes { default Gauss linear; }\n"
        "divSchemes\n{\n    default none;\n    \"div\\(phi,alpha.*\\)\" Gauss vanLeer;\n    \"div\\(phir,alpha.*\\)\" Gauss vanLeer;\n"
        "    \"div\\(alphaRhoPhi.*,U.*\\)\" Gauss limitedLinearV 1;\n    \"div\\(phi.*,U.*\\)\" Gauss limitedLinearV 1;\n"
        "    \"div\\(alphaRhoPhi.*,(h|e).*\\)\" Gauss limitedLinear 1;\n    \"div\\(alphaRhoPhi.*,K.*\\)\" Gauss limitedLinear 1;\n"
        "    \"div\\(alphaPhi.*,p\\)\" Gauss limitedLinear 1;\n"
        "    div(alphaRhoPhi.particles,Theta.particles) Gauss limitedLinear 1;\n"
        "    div((((alpha.water*thermo:rho.water)*nuEff.water)*dev2(T(grad(U.water))))) Gauss linear;\n"
        "    div((((thermo:rho.particles*nut.particles)*dev2(T(grad(U.particles))))+(((thermo:rho.particles*lambda.particles)*div(phi.particles))*I))) Gauss linear;\n"
        "}\nlaplacianSchemes { default Gauss linear uncorrected; bounded Gauss linear uncorrected; }\n"
        "interpolationSchemes { default linear; }\nsnGradSchemes { default uncorrected; bounded uncorrected; }\n");
  write(dir / "system/fvSolution", "dictionary",
        "solvers\n{\n    \"alpha.*\" { nAlphaCorr 1; nAlphaSubCycles 2; smoothLimiter 0.1; implicitPhasePressure yes;\n"
        "        solver smoothSolver; smoother symGaussSeidel; tolerance 1e-9; relTol 0; minIter 1; }\n"
        "    p_rgh { solver PCG; preconditioner DIC; tolerance 1e-8; relTol 0; }\n    p_rghFinal { $p_rgh; relTol 0; }\n"
        "    \"U.*\" { solver smoothSolver; smoother symGaussSeidel; tolerance 1e-5; relTol 0; minIter 1; }\n"
        "    \"(h|e).*\" { solver smoothSolver; smoother symGaussSeidel; tolerance 1e-6; relTol 0; minIter 1; }\n"
        "    \"Theta.*\" { solver smoothSolver; smoother symGaussSeidel; tolerance 1e-6; relTol 0; minIter 1; }\n}\n"
        "PIMPLE { nOuterCorrectors 3; nCorrectors 1; nNonOrthogonalCorrectors 0; pRefCell 0; pRefValue 1e5; }\n"
        "relaxationFactors { equations { \".*\" 1; } }\n");

  write(dir / "constant/g", "uniformDimensionedVectorField",
        fmt::format("dimensions [0 1 -2 0 0 0 0];\nvalue ({:.12g} 0 {:.12g});\n", gravity_x(s), -s.gravity * std::cos(s.slope)));
  write(dir / "constant/thermophysicalProperties.particles", "dictionary", thermo(rho_s, 0.0));
  write(dir / "constant/thermophysicalProperties.water", "dictionary",
        thermo(s.fluid_properties.density, s.fluid_properties.viscosity));
  const double fr = s.friction.coefficient * rho_s * s.gravity * d;  // Fr = η ρs g ds (Eq. 19)
  // OpenFOAM's frictional model: JohnsonJacksonSchaeffer where the case selects it, else JohnsonJackson
  // (both with the same coefficients).
  const char* frictional = s.closures.frictional_stress == closures::FrictionalStressModel::johnson_jackson_schaeffer
                               ? "JohnsonJacksonSchaeffer" : "JohnsonJackson";
  write(dir / "constant/turbulenceProperties.particles", "dictionary",
        fmt::format("simulationType RAS;\nRAS\n{{\n    RASModel kineticTheory;\n    turbulence on;\n    printCoeffs on;\n"
                    "    kineticTheoryCoeffs\n    {{\n        equilibrium off;\n        e {:.9g};\n        alphaMax {:.9g};\n"
                    "        alphaMinFriction {:.9g};\n        residualAlpha {:.9g};\n        viscosityModel Gidaspow;\n"
                    "        conductivityModel Gidaspow;\n        granularPressureModel Lun;\n"
                    "        frictionalStressModel {};\n        radialModel CarnahanStarling;\n"
                    "        {}Coeffs {{ Fr {:.9g}; eta {:.9g}; p {:.9g}; phi {:.9g}; alphaDeltaMin {:.9g}; }}\n"
                    "    }}\n}}\n",
                    s.grains.restitution_dry, s.friction.alpha_max, s.friction.alpha_min, openfoam_closures().residual_alpha, frictional, frictional, fr, s.friction.exponent_1,
                    s.friction.exponent_2, s.friction.friction_angle * 180.0 / M_PI, s.friction.alpha_delta_min));
  write(dir / "constant/turbulenceProperties.water", "dictionary", "simulationType laminar;\n");
  write(dir / "constant/phaseProperties", "dictionary",
        fmt::format("phases (particles water);\n"
                    "particles {{ diameterModel constant; constantCoeffs {{ d {:.9g}; }} alphaMax {:.9g}; residualAlpha {:.9g}; }}\n"
                    "water {{ diameterModel constant; constantCoeffs {{ d 1; }} residualAlpha 0; }}\n"
                    "blending {{ default {{ type none; continuousPhase water; }} }}\n"
                    "sigma ( (particles and water) 0 );\naspectRatio ();\n"
                    "drag ( (particles in water) {{ type GidaspowErgunWenYu; residualRe 1e-3; swarmCorrection {{ type none; }} }} );\n"
                    "virtualMass ();\nheatTransfer ( (particles in water) {{ type RanzMarshall; residualAlpha 1e-3; }} );\n"
                    "lift ();\nphaseTransfer ();\nwallLubrication ();\nturbulentDispersion ();\npMin 1000;\n",
                    d, s.friction.alpha_max, closures::kOpenFoamDragResidualAlpha));

}

void write_control(const fs::path& dir, double end, double time_step, double write_interval, int purge) {
  write(dir / "system/controlDict", "dictionary",
        fmt::format("application twoPhaseEulerFoam;\nstartFrom latestTime;\nstartTime 0;\nstopAt endTime;\nendTime {:.9g};\n"
                    "deltaT {:.9g};\nwriteControl runTime;\nwriteInterval {:.9g};\npurgeWrite {};\nwriteFormat ascii;\n"
                    "writePrecision 10;\nwriteCompression off;\ntimeFormat general;\ntimePrecision 8;\n"
                    "runTimeModifiable off;\nadjustTimeStep no;\n",
                    end, time_step, write_interval, purge));
}

// The initial fields: αs (`alpha`: "uniform …" or a nonuniform list), at rest, and each field's
// conditions at the bed (as the case's bed), the lid (slip) and the two ends (`ends`: the column's
// cyclic pair, whose p_rgh carries `p_rgh_ends`, or the box's free-slip, adiabatic walls).
void write_fields(const Scene& s, const fs::path& dir, const std::string& alpha, const std::string& water, Ends ends,
                  const std::pair<std::string, std::string>& p_rgh_ends) {
  const bool walls = ends.walls;
  const std::string zg = "{ type zeroGradient; }", calc = "{ type calculated; value $internalField; }";
  const std::string cyclic = "{ type cyclic; }";
  const std::string end_zg = walls ? zg : cyclic, end_calc = walls ? calc : cyclic, end_slip = walls ? "{ type slip; }" : cyclic;
  auto f = [&](const std::string& dims, const std::string& internal, const std::string& bottom, const std::string& top,
               const std::string& end) { return field(dims, internal, bottom, top, ends, end, end); };
  const bool rigid = s.bed == BedType::rigid;
  const double d = s.grains.diameter;
  const fs::path z = dir / "0";
  write(z / "alpha.particles", "volScalarField", f("[0 0 0 0 0 0 0]", alpha, zg, zg, end_zg));
  write(z / "alpha.water", "volScalarField", f("[0 0 0 0 0 0 0]", water, zg, zg, end_zg));
  for (const char* t : {"T.particles", "T.water"}) write(z / t, "volScalarField", f("[0 0 0 1 0 0 0]", "uniform 300", zg, zg, end_zg));
  const double theta0 = 1e-4 * s.gravity * d;
  write(z / "Theta.particles", "volScalarField",
        f("[0 2 -2 0 0 0 0]", fmt::format("uniform {:.9g}", theta0),
          rigid ? fmt::format("{{ type JohnsonJacksonParticleTheta; specularityCoefficient {:.9g}; restitutionCoefficient {:.9g}; value uniform {:.9g}; }}",
                              s.wall.specularity, s.wall.restitution, theta0)
                : zg,
          zg, end_zg));
  write(z / "U.particles", "volVectorField",
        f("[0 1 -1 0 0 0 0]", "uniform (0 0 0)",
          rigid ? fmt::format("{{ type JohnsonJacksonParticleSlip; specularityCoefficient {:.9g}; value uniform (0 0 0); }}", s.wall.specularity)
                : "{ type noSlip; }",
          "{ type slip; }", end_slip));
  write(z / "U.water", "volVectorField", f("[0 1 -1 0 0 0 0]", "uniform (0 0 0)", "{ type noSlip; }", "{ type slip; }", end_slip));
  write(z / "p", "volScalarField", f("[1 -1 -2 0 0 0 0]", "uniform 1e5", calc, calc, end_calc));
  for (const char* n : {"nut.particles", "nut.water"}) write(z / n, "volScalarField", f("[0 2 -1 0 0 0 0]", "uniform 0", calc, calc, end_calc));
  for (const char* n : {"alphat.particles", "alphat.water"})
    write(z / n, "volScalarField", f("[1 -1 -1 0 0 0 0]", "uniform 0", calc, calc, end_calc));
  write(z / "p_rgh", "volScalarField",
        field("[1 -1 -2 0 0 0 0]", "uniform 1e5", "{ type fixedFluxPressure; value $internalField; }",
              "{ type fixedFluxPressure; value $internalField; }", ends, p_rgh_ends.first, p_rgh_ends.second));
}

}  // namespace

void write_foam_case(const Scene& s, const std::string& dir_name, const FoamOptions& o) {
  if (s.is_plane_shear())
    throw CaseError("gwflow foam: the OpenFOAM twin is a chute's column (gravity along the slope, a bed below); "
                    "'scene.kind' = \"plane_shear\" has no twin yet");
  if (!s.has_fluid())
    throw CaseError("gwflow foam: a dry scene has no OpenFOAM twin yet (twoPhaseEulerFoam needs a second phase)");
  if (o.cells < 4) throw CaseError("gwflow foam: --cells must be ≥ 4");
  const fs::path dir(dir_name);
  for (const char* sub : {"system", "constant", "0"}) fs::create_directories(dir / sub);
  const double L = kColumnWidth, h = s.depth, a0 = s.mean_solid_fraction;
  write(dir / "system/blockMeshDict", "dictionary",
        fmt::format("convertToMeters 1;\nvertices ( (0 0 0) ({0} 0 0) ({0} {0} 0) (0 {0} 0) (0 0 {1}) ({0} 0 {1}) ({0} {0} {1}) (0 {0} {1}) );\n"
                    "blocks ( hex (0 1 2 3 4 5 6 7) (1 1 {2}) simpleGrading (1 1 1) );\n"
                    "boundary\n(\n    bottom {{ type wall; faces ((0 3 2 1)); }}\n    top {{ type wall; faces ((4 5 6 7)); }}\n"
                    "    inlet {{ type cyclic; neighbourPatch outlet; faces ((0 4 7 3)); }}\n"
                    "    outlet {{ type cyclic; neighbourPatch inlet; faces ((1 2 6 5)); }}\n"
                    "    sides {{ type empty; faces ((0 1 5 4) (3 7 6 2)); }}\n);\n",
                    L, h, o.cells));
  write_control(dir, o.chunk, o.time_step, o.chunk, 2);
  write_models(s, dir);
  write_fields(s, dir, fmt::format("uniform {:.9g}", a0), fmt::format("uniform {:.9g}", 1.0 - a0), kCyclicEnds,
               {fmt::format("{{ type fixedJump; patchType cyclic; jump {}; value $internalField; }}",
                            scalar_list(pressure_jump(s, std::vector<double>(o.cells, a0)))),
                "{ type fixedJump; patchType cyclic; value $internalField; }"});
}

void write_foam_box_case(const Scene& s, const std::vector<double>& solid_fraction, const std::string& dir_name,
                         const FoamOptions& o) {
  const DomainSettings& box = s.domain;
  if (!box.plane2d) throw CaseError("gwflow foam: the box's twin needs an (x, z) case ([domain] model = \"plane2d\")");
  if (!box.walls)
    throw CaseError("gwflow foam: the twin of a periodic box is not built (its p_rgh needs the jump the column carries, "
                    "in every column): 'domain.boundary_x' = \"walls\" has one");
  if (box.free_surface) throw CaseError("gwflow foam: the box's twin has the lid; 'domain.top' = \"free_surface\" has no twin yet");
  if (!s.has_fluid()) throw CaseError("gwflow foam: a dry scene has no OpenFOAM twin yet (twoPhaseEulerFoam needs a second phase)");
  if (s.numerics.grid != GridKind::uniform)
    throw CaseError("gwflow foam: the box's twin is meshed uniformly: 'numerics.grid' = \"uniform\"");
  const int nx = box.cells_x, nz = s.numerics.cells;
  if (solid_fraction.size() != static_cast<std::size_t>(nx) * nz)
    throw std::invalid_argument("write_foam_box_case: one αs per cell of the box, x fastest");
  const fs::path dir(dir_name);
  for (const char* sub : {"system", "constant", "0"}) fs::create_directories(dir / sub);
  const double L = box.length, h = s.depth, W = kColumnWidth;
  write(dir / "system/blockMeshDict", "dictionary",
        fmt::format("convertToMeters 1;\nvertices ( (0 0 0) ({0} 0 0) ({0} {1} 0) (0 {1} 0) (0 0 {2}) ({0} 0 {2}) ({0} {1} {2}) (0 {1} {2}) );\n"
                    "blocks ( hex (0 1 2 3 4 5 6 7) ({3} 1 {4}) simpleGrading (1 1 1) );\n"
                    "boundary\n(\n    bottom {{ type wall; faces ((0 3 2 1)); }}\n    top {{ type wall; faces ((4 5 6 7)); }}\n"
                    "    left {{ type wall; faces ((0 4 7 3)); }}\n    right {{ type wall; faces ((1 2 6 5)); }}\n"
                    "    sides {{ type empty; faces ((0 1 5 4) (3 7 6 2)); }}\n);\n",
                    L, W, h, nx, nz));
  write_control(dir, o.until, o.time_step, o.write_interval, 0);
  write_models(s, dir);
  std::vector<double> water(solid_fraction.size());
  for (std::size_t k = 0; k < water.size(); ++k) water[k] = 1.0 - solid_fraction[k];
  const std::string wall = "{ type fixedFluxPressure; value $internalField; }";
  write_fields(s, dir, scalar_list(solid_fraction), scalar_list(water), kWallEnds, {wall, wall});
}

std::vector<std::vector<double>> read_foam_field(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error(fmt::format("{}: cannot open", path));
  std::string line;
  std::vector<std::vector<double>> out;
  while (std::getline(f, line) && line.rfind("internalField", 0) != 0) {
  }
  if (line.find("uniform") != std::string::npos && line.find("nonuniform") == std::string::npos)
    throw std::runtime_error(fmt::format("{}: a uniform internalField (not written by a run)", path));
  std::getline(f, line);  // the count
  const long count = std::stol(line);
  std::getline(f, line);  // "("
  for (long k = 0; k < count && std::getline(f, line); ++k) {
    for (char& c : line)
      if (c == '(' || c == ')') c = ' ';
    std::istringstream ss(line);
    std::vector<double> v;
    double x;
    while (ss >> x) v.push_back(x);
    out.push_back(v);
  }
  if (static_cast<long>(out.size()) != count) throw std::runtime_error(fmt::format("{}: truncated internalField", path));
  return out;
}

Profiles foam_profiles(const Scene& s, const std::string& time_dir, int cells) {
  const fs::path t(time_dir);
  const auto alpha = read_foam_field((t / "alpha.particles").string());
  const auto us = read_foam_field((t / "U.particles").string());
  const auto uf = read_foam_field((t / "U.water").string());
  const auto theta = read_foam_field((t / "Theta.particles").string());
  Profiles p;
  std::vector<double> a, u, w, th;
  for (int i = 0; i < cells; ++i) {
    p.z.push_back((i + 0.5) * s.depth / cells);
    a.push_back(alpha.at(i).at(0));
    u.push_back(us.at(i).at(0));
    w.push_back(uf.at(i).at(0));
    th.push_back(theta.at(i).at(0));
  }
  p.add("alpha_s", a);
  p.add("u_s", u);
  p.add("u_f", w);
  p.add("theta", th);
  return p;
}

FoamBoxFrame read_foam_box(const Scene& s, const std::string& time_dir) {
  const fs::path t(time_dir);
  const auto alpha = read_foam_field((t / "alpha.particles").string());
  const auto p = read_foam_field((t / "p").string());
  const int nx = s.domain.cells_x, nz = s.numerics.cells;
  if (alpha.size() != static_cast<std::size_t>(nx) * nz || p.size() != alpha.size())
    throw std::runtime_error(fmt::format("{}: not the fields of this case's {} × {} box", time_dir, nx, nz));
  const double dz = s.depth / nz, dx = s.domain.length / nx;
  const double gx = s.gravity * std::sin(s.slope), gz = -s.gravity * std::cos(s.slope), rho_f = s.fluid_properties.density;
  FoamBoxFrame f;
  f.inventory.assign(nx, 0.0);
  for (int k = 0; k < nz; ++k)
    for (int i = 0; i < nx; ++i) f.inventory[i] += alpha[static_cast<std::size_t>(k) * nx + i].at(0) * dz;
  // The bed cells' p less the water's hydrostatic ρf g·r (OpenFOAM's p is absolute: its constant
  // goes with the far wall's value).
  for (int i = 0; i < nx; ++i) f.bed_excess_pressure.push_back(p[i].at(0) - rho_f * (gx * (i + 0.5) * dx + gz * 0.5 * dz));
  const double far = f.bed_excess_pressure.back();
  for (double& v : f.bed_excess_pressure) v -= far;
  return f;
}

}  // namespace gwflow
