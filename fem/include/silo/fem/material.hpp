#pragma once
/// The material interface of the FEM (docs/architecture.md "Extension points"): a strain
/// increment and the converged quadrature-point state in; stress, consistent tangent, new state
/// and a status out. Plane strain: vectors are (xx, yy, zz, xy) with engineering shear strain
/// gamma_xy = 2 eps_xy and the out-of-plane stress sigma_zz kept. Tension is positive.
#include <memory>
#include <string>

#include <Eigen/Core>

namespace silo::fem {

using Vec4 = Eigen::Matrix<double, 4, 1>;
using Mat4 = Eigen::Matrix<double, 4, 4>;

/// What happened at a material point in an update.
enum class MaterialStatus {
  kElastic,  ///< trial state admissible
  kPlastic,  ///< returned to a yield plane (or the Drucker-Prager cone)
  kEdge,     ///< returned to an edge of the Mohr-Coulomb pyramid
  kApex,     ///< returned to the apex (no shear strength left: separated or tensile)
};
// Lade's model (fem/lade.hpp) reports kPlastic for one active yield surface and kEdge for both.

/// Converged state at one quadrature point.
struct MaterialState {
  Vec4 stress = Vec4::Zero();       ///< Pa, (xx, yy, zz, xy), tension positive
  double plastic_multiplier = 0.0;  ///< accumulated sum of plastic multipliers (dimensionless)
  /// Plastic work of a work-hardening law, J/m^3 (Pa): Lade's (1977) collapse and expansive
  /// works (fem/lade.hpp). Zero for the perfectly plastic laws.
  double work_collapse = 0.0;
  double work_expansive = 0.0;
  MaterialStatus status = MaterialStatus::kElastic;
};

struct MaterialUpdate {
  MaterialState state;          ///< the updated state (stress and history)
  Mat4 tangent = Mat4::Zero();  ///< consistent tangent d sigma / d (strain increment), Pa
};

/// Elasticity shared by all materials: linear (constant E) or Janbu, E = N p_a (sigma_3/p_a)^n
/// (Janbu 1963; the benchmark's Table 1), with sigma_3 the minor principal compressive stress and
/// a floor that keeps E positive near the free surface. The modulus of an increment is taken
/// from the converged stress at its start (a hypoelastic, explicit-in-modulus update), so the
/// stress path depends weakly on the number of load steps; bench/ measures that.
struct ElasticLaw {
  bool janbu = false;
  double young = 1e7;    ///< Pa, used when !janbu; typical 10 MPa for a loose sand
  double poisson = 0.3;  ///< nu, 0 <= nu < 0.5 (below poisson_transition_stress)
  /// A poured fill's incremental lateral ratio falls once the weight above it exceeds the
  /// stress its deposition locked in (calibration/dem_virtual_lab.hpp, the loaded fill test):
  /// from a major principal compressive stress sigma_1 of poisson_transition_stress on, nu is
  /// poisson_loaded. 0: poisson everywhere. Taken, as the modulus, from the converged stress at
  /// the start of an increment (hypoelastic, like Duncan and Chang's stress-dependent tangent
  /// parameters: Kulhawy and Duncan 1972, J. Soil Mech. Found. Div. 98(SM7):653).
  double poisson_transition_stress = 0.0;  ///< Pa, >= 0
  double poisson_loaded = 0.3;             ///< nu at and above the transition, 0 <= nu < 0.5
  /// Lateral ratio of a fill's deposition, K_d, 0 <= K_d < 1 (0: isotropic elasticity). A fill
  /// poured from above is cross-anisotropic (its contacts' fabric follows the deposition, Oda
  /// 1972, Soils Found. 12(2):1): under vertical compression in uniaxial strain it gains
  /// horizontal stress at K_d, more than an isotropic solid of its shear and constrained moduli
  /// can (nu / (1 - nu)). With K_d > 0 the coupling of the vertical with both horizontal
  /// directions, D_xy = D_zy = lambda in the isotropic matrix, is replaced by K_d (lambda + 2 G):
  /// the constrained modulus lambda + 2 G and the shear modulus G stay those of (E, nu), and
  /// uniaxial vertical strain gives sigma_xx = sigma_zz = K_d sigma_yy. The plane-strain
  /// matrix (xx, yy, xy) is positive definite for K_d < 1.
  double deposition_ratio = 0.0;
  double janbu_number = 960.0;   ///< N (Table 1)
  double janbu_exponent = 0.57;  ///< n (Table 1)
  double p_atm = 1e5;            ///< p_a, Pa
  double sigma3_floor = 1e3;     ///< Pa, smallest sigma_3 used in E (typical 1 kPa)

  /// Young's modulus for a state with this stress (tension positive), Pa.
  double modulus(const Vec4& stress) const;
  /// Poisson's ratio for a state with this stress.
  double poisson_at(const Vec4& stress) const;
  static double shear_modulus(double e, double nu) { return e / (2.0 * (1.0 + nu)); }
  static double bulk_modulus(double e, double nu) { return e / (3.0 * (1.0 - 2.0 * nu)); }
  /// Isotropic plane-strain elasticity matrix for (xx, yy, zz, xy), engineering shear.
  static Mat4 matrix(double e, double nu);
  /// The elasticity matrix of a state with this stress (with the deposition coupling).
  Mat4 matrix_at(const Vec4& stress) const;
  /// The same for (E, nu) already taken from that stress (modulus, poisson_at): a material
  /// update that needs both saves the second principal-stress solve and power.
  Mat4 matrix_with(double e, double nu) const;
};

/// One material law. Implementations are stateless apart from their parameters; all history
/// is in MaterialState, so one object serves every quadrature point and every thread.
class Material {
 public:
  virtual ~Material() = default;
  /// `dstrain` is the total strain increment since the converged `state` (engineering shear).
  virtual MaterialUpdate update(const Vec4& dstrain, const MaterialState& state) const = 0;
  virtual std::string name() const = 0;
  virtual const ElasticLaw& elastic() const = 0;
};

/// Elastic only (linear or Janbu).
std::unique_ptr<Material> make_elastic(const ElasticLaw& law);
/// Mohr-Coulomb elastic-perfectly plastic; phi, psi in radians, c in Pa. psi = phi: associated.
std::unique_ptr<Material> make_mohr_coulomb(const ElasticLaw& law, double phi, double psi, double cohesion);
/// Drucker-Prager matched to Mohr-Coulomb in plane strain (de Souza Neto, Peric & Owen 2008,
/// "Computational Methods for Plasticity", eq. 6.121):
///   eta = 3 tan(phi) / sqrt(9 + 12 tan^2 phi),  xi = 3 / sqrt(9 + 12 tan^2 phi),
/// and the same form with psi for the flow potential.
std::unique_ptr<Material> make_drucker_prager(const ElasticLaw& law, double phi, double psi, double cohesion);

}  // namespace silo::fem
