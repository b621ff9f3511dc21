// The designs of spec section 2.1 on top of (6.6): smallest gain, pole
// regions (Chilali-Gahinet), H2, H-infinity, robustness over the parameter
// box, an input bound on the invariant ellipsoid. One scaled SDP each.
#pragma once

#include "convex/lmi.hpp"

#include <Eigen/Dense>

#include <complex>
#include <string>
#include <vector>

namespace tfgen::convex {

enum class Objective { Feasibility, MinGain, H2, Hinf };
Objective objective_of(const std::string& text);  // InputError naming --objective
const char* objective_name(Objective o);

// One region of the complex plane (Chilali-Gahinet, spec 2.1).
struct Region {
  enum Kind { HalfPlane, Disk, Sector } kind = HalfPlane;
  double a = 0;         // half-plane Re s < -a
  double q = 0, r = 0;  // disk of centre -q, radius r
  double theta = 0;     // sector half-angle (radians) about the negative real axis
  std::string text;     // as given
};
// "halfplane:a,disk:q:r,sector:deg"; InputError naming --region.
std::vector<Region> regions_of(const std::string& text);
bool in_region(const Region& g, std::complex<double> s, double tol = 0);

struct DesignOptions {
  Objective objective = Objective::MinGain;
  Rational decay;                // Re s < -decay, also certified exactly
  std::vector<Region> regions;   // besides the decay
  bool robust = false;           // every vertex of the parameter box
  double umax = 0;               // 0: no input bound
  std::vector<double> x0;        // with umax
};

struct Plant {  // A(p), B(p) at one point of the box
  std::vector<Rational> p;
  Linear lin;
};

struct VertexCheck {
  std::vector<double> p;
  Eigen::VectorXcd poles;
  bool in_regions = false;  // every pole in the decay half-plane and every region
  LmiCheck lyap;            // exact, for the common P
};

struct DesignResult {
  LmiResult base;                        // K, P, Q, L, sdp, the check at the centre
  VertexCheck centre;                    // the plant at the centre of the box
  std::vector<VertexCheck> vertices;     // the box's vertices (the centre when none)
  std::vector<VertexCheck> grid;         // a grid of the box (robust, or parameters given)
  bool affine = true;                    // A(p), B(p) affine in p
  double bound = 0;                      // the LMI's bound: sqrt(kappa), sqrt(trace W) or gamma
  bool gain_kqk = false;                 // min-gain solved with K Q K^T <= kappa I (lmi_objectives.cpp)
  double h2 = 0, hinf = 0;               // independent (Gramian, Hamiltonian bisection)
  double u_peak = 0;                     // max |u_i| on {x'Px <= 1}
  double x0_level = 0;                   // x0' P x0
  bool ok = false;                       // every check after the solve holds
  std::string why;
};

// The plant at the centre, and at every vertex of the box.
Plant plant_at(const Problem& pr, const std::vector<Rational>& p);
std::vector<std::vector<Rational>> box_vertices(const Problem& pr);
std::vector<std::vector<Rational>> box_grid(const Problem& pr, int per_axis);
bool affine_in_p(const Problem& pr);

DesignResult design_lmi(const Problem& pr, const DesignOptions& o);

// Checks independent of the solver (spec 2.1).
double h2_norm(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Bw, const Eigen::MatrixXd& C);  // A Hurwitz
double hinf_norm(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Bw, const Eigen::MatrixXd& C);  // A Hurwitz
Rational certified_decay(const DesignOptions& o);  // the decay, or a stronger half-plane of --region
VertexCheck check_vertex(const Plant& pl, const Eigen::MatrixXd& K, const Eigen::MatrixXd& P, const DesignOptions& o);

Eigen::MatrixXd eigen_of(const RatMatrix& M);

}  // namespace tfgen::convex
