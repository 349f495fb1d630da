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

// A field with the column's five patches: bed, lid, the cyclic pair, the empty sides.
std::string field(const std::string& dims, const std::string& internal, const std::string& bottom, const std::string& top,
                  const std::string& inlet = "{ type cyclic; }", const std::string& outlet = "{ type cyclic; }") {
  return fmt::format("dimensions {};\ninternalField {};\nboundaryField\n{{\n    bottom {}\n    top {}\n    inlet {}\n"
                     "    outlet {}\n    sides {{ type empty; }}\n}}\n",
                     dims, internal, bottom, top, inlet, outlet);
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

std::string jump_list(const std::vector<double>& jump) {
  std::string list = fmt::format("nonuniform List<scalar> {}\n(\n", jump.size());
  for (double j : jump) list += fmt::format("{:.12g}\n", j);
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
  text.replace(key, stop - key, "jump " + jump_list(jump));
  std::ofstream(path) << text;
}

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
  const double rho_s = s.grains.density, d = s.grains.diameter;

  write(dir / "system/blockMeshDict", "dictionary",
        fmt::format("convertToMeters 1;\nvertices ( (0 0 0) ({0} 0 0) ({0} {0} 0) (0 {0} 0) (0 0 {1}) ({0} 0 {1}) ({0} {0} {1}) (0 {0} {1}) );\n"
                    "blocks ( hex (0 1 2 3 4 5 6 7) (1 1 {2}) simpleGrading (1 1 1) );\n"
                    "boundary\n(\n    bottom {{ type wall; faces ((0 3 2 1)); }}\n    top {{ type wall; faces ((4 5 6 7)); }}\n"
                    "    inlet {{ type cyclic; neighbourPatch outlet; faces ((0 4 7 3)); }}\n"
                    "    outlet {{ type cyclic; neighbourPatch inlet; faces ((1 2 6 5)); }}\n"
                    "    sides {{ type empty; faces ((0 1 5 4) (3 7 6 2)); }}\n);\n",
                    L, h, o.cells));
  write(dir / "system/controlDict", "dictionary",
        fmt::format("application twoPhaseEulerFoam;\nstartFrom latestTime;\nstartTime 0;\nstopAt endTime;\nendTime {:.9g};\n"
                    "deltaT {:.9g};\nwriteControl runTime;\nwriteInterval {:.9g};\npurgeWrite 2;\nwriteFormat ascii;\n"
                    "writePrecision 10;\nwriteCompression off;\ntimeFormat general;\ntimePrecision 8;\n"
                    "runTimeModifiable off;\nadjustTimeStep no;\n",
                    o.chunk, o.time_step, o.chunk));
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

  const std::string zg = "{ type zeroGradient; }", calc = "{ type calculated; value $internalField; }";
  const bool rigid = s.bed == BedType::rigid;
  const fs::path z = dir / "0";
  write(z / "alpha.particles", "volScalarField", field("[0 0 0 0 0 0 0]", fmt::format("uniform {:.9g}", a0), zg, zg));
  write(z / "alpha.water", "volScalarField", field("[0 0 0 0 0 0 0]", fmt::format("uniform {:.9g}", 1.0 - a0), zg, zg));
  for (const char* t : {"T.particles", "T.water"}) write(z / t, "volScalarField", field("[0 0 0 1 0 0 0]", "uniform 300", zg, zg));
  const double theta0 = 1e-4 * s.gravity * d;
  write(z / "Theta.particles", "volScalarField",
        field("[0 2 -2 0 0 0 0]", fmt::format("uniform {:.9g}", theta0),
              rigid ? fmt::format("{{ type JohnsonJacksonParticleTheta; specularityCoefficient {:.9g}; restitutionCoefficient {:.9g}; value uniform {:.9g}; }}",
                                  s.wall.specularity, s.wall.restitution, theta0)
                    : zg,
              zg));
  write(z / "U.particles", "volVectorField",
        field("[0 1 -1 0 0 0 0]", "uniform (0 0 0)",
              rigid ? fmt::format("{{ type JohnsonJacksonParticleSlip; specularityCoefficient {:.9g}; value uniform (0 0 0); }}", s.wall.specularity)
                    : "{ type noSlip; }",
              "{ type slip; }"));
  write(z / "U.water", "volVectorField", field("[0 1 -1 0 0 0 0]", "uniform (0 0 0)", "{ type noSlip; }", "{ type slip; }"));
  write(z / "p", "volScalarField", field("[1 -1 -2 0 0 0 0]", "uniform 1e5", calc, calc));
  for (const char* n : {"nut.particles", "nut.water"}) write(z / n, "volScalarField", field("[0 2 -1 0 0 0 0]", "uniform 0", calc, calc));
  for (const char* n : {"alphat.particles", "alphat.water"})
    write(z / n, "volScalarField", field("[1 -1 -1 0 0 0 0]", "uniform 0", calc, calc));
  write(z / "p_rgh", "volScalarField",
        field("[1 -1 -2 0 0 0 0]", "uniform 1e5", "{ type fixedFluxPressure; value $internalField; }",
              "{ type fixedFluxPressure; value $internalField; }",
              fmt::format("{{ type fixedJump; patchType cyclic; jump {}; value $internalField; }}",
                          jump_list(pressure_jump(s, std::vector<double>(o.cells, a0)))),
              "{ type fixedJump; patchType cyclic; value $internalField; }"));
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

}  // namespace gwflow
