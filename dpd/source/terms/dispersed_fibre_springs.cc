#include <mesowall/dpd/terms/dispersed_fibre_springs.h>
#include <mesowall/dpd/terms/fibre_springs.h>
#include <mesowall/dpd/terms/term_geometry.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace mesowall::dpd {

using Eigen::Matrix3d;
using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;

DispersedFibreSprings::DispersedFibreSprings(const WallMesh& mesh, std::vector<FibreLaw> laws,
                                             double kappa)
    : kappa_(kappa) {
  const auto& fam = mesh.topology.fibre_families;
  if (laws.size() != fam.size())
    throw std::runtime_error("DispersedFibreSprings: " + std::to_string(laws.size()) +
                             " laws for " + std::to_string(fam.size()) + " fibre families");
  if (!(kappa >= 0.0) || kappa > 1.0 / 3.0 + 1e-15)
    throw std::runtime_error("DispersedFibreSprings: kappa must lie in [0, 1/3], got " +
                             std::to_string(kappa));
  std::vector<int> bound(static_cast<std::size_t>(mesh.X0.cols()), -1);
  for (const auto& bd : mesh.topology.bindings)
    bound[static_cast<std::size_t>(bd.particle)] = bd.triangle;
  const auto& tris = mesh.topology.triangles;
  for (std::size_t fi = 0; fi < fam.size(); ++fi) {
    const auto& family = fam[fi];
    if (laws[fi].k2 < 0.0 || laws[fi].k1 < 0.0)
      throw std::runtime_error("DispersedFibreSprings: family '" + family.name +
                               "' has negative k1 or k2");
    for (std::size_t b = 0; b < family.bonds.size(); ++b) {
      const auto& bd = family.bonds[b];
      Element e;
      e.n = 2;
      e.p[0] = bd[0];
      e.p[1] = bd[1];
      const double l0 = (mesh.X0.col(bd[0]) - mesh.X0.col(bd[1])).norm();
      if (!(l0 > 0.0) || bd[0] == bd[1])
        throw std::runtime_error("DispersedFibreSprings: family '" + family.name + "' bond " +
                                 std::to_string(b) + " has zero rest length");
      for (int s = 0; s < 2; ++s) {
        const int t = bound[static_cast<std::size_t>(bd[s])];
        if (t < 0)
          throw std::runtime_error("DispersedFibreSprings: fibre particle " +
                                   std::to_string(bd[s]) + " of family '" + family.name +
                                   "' is bound to no matrix triangle");
        const auto& tri = tris[static_cast<std::size_t>(t)];
        Vector3d X[3];
        for (int k = 0; k < 3; ++k) {
          X[k] = mesh.X0.col(tri[static_cast<std::size_t>(k)]);
          int* end = e.p + e.n;
          int* at = std::find(e.p, end, tri[static_cast<std::size_t>(k)]);
          if (at == end)
            e.p[e.n++] = tri[static_cast<std::size_t>(k)];
          e.tri[s][k] = static_cast<int>(std::find(e.p, e.p + e.n, tri[k]) - e.p);
        }
        const double a0 = 0.5 * (X[1] - X[0]).cross(X[2] - X[0]).norm();
        e.a0[s] = a0;
        for (int k = 0; k < 3; ++k) // cot(theta_k) / (2 A0), theta_k the angle at vertex k
          e.c[s][k] = (X[(k + 1) % 3] - X[k]).dot(X[(k + 2) % 3] - X[k]) / (4.0 * a0 * a0);
      }
      const double h0 = 0.5 * (mesh.h0[bd[0]] + mesh.h0[bd[1]]);
      e.inv_l0_sq = 1.0 / (l0 * l0);
      e.v0k1 = family.d_f0[b] * l0 * h0 * laws[fi].k1;
      e.k2 = laws[fi].k2;
      e.family = static_cast<int>(fi);
      bonds_.push_back(e);
    }
  }
}

void DispersedFibreSprings::law(const Element& b, double e, double& psi, double& d1, double& d2) {
  // the tension switch on E, as in the continuum
  hgo_strain_law(e, b.v0k1, b.k2, psi, d1, d2);
}

double DispersedFibreSprings::invariant_and_derivatives(const Element& b, const Positions& x,
                                                        VectorXd& g, MatrixXd* h) const {
  const int m = 3 * b.n;
  g.setZero(m);
  if (h)
    h->setZero(m, m);
  const double wb = 1.0 - 3.0 * kappa_, wt = 0.5 * kappa_;
  // the bond: (1 - 3 kappa) (|d|^2 / l0^2 - 1)
  const Vector3d d = x.col(b.p[1]) - x.col(b.p[0]);
  double e = wb * (d.squaredNorm() * b.inv_l0_sq - 1.0);
  const Vector3d gd = 2.0 * wb * b.inv_l0_sq * d;
  g.segment<3>(0) -= gd;
  g.segment<3>(3) += gd;
  auto add_pair_block = [&](int i, int j, double k) {
    const Matrix3d kI = k * Matrix3d::Identity();
    h->block<3, 3>(3 * i, 3 * i) += kI;
    h->block<3, 3>(3 * j, 3 * j) += kI;
    h->block<3, 3>(3 * i, 3 * j) -= kI;
    h->block<3, 3>(3 * j, 3 * i) -= kI;
  };
  if (h)
    add_pair_block(0, 1, 2.0 * wb * b.inv_l0_sq);
  if (kappa_ == 0.0)
    return e;
  // kappa (mean I1 - 3): each triangle weighs kappa / 2
  e -= 3.0 * kappa_;
  for (int s = 0; s < 2; ++s) {
    const int* v = b.tri[s];
    Vector3d xt[3];
    for (int k = 0; k < 3; ++k)
      xt[k] = x.col(b.p[v[k]]);
    for (int k = 0; k < 3; ++k) { // c_k |x_{k+1} - x_{k+2}|^2
      const int i = v[(k + 1) % 3], j = v[(k + 2) % 3];
      const Vector3d r = xt[(k + 1) % 3] - xt[(k + 2) % 3];
      const double c = wt * b.c[s][k];
      e += c * r.squaredNorm();
      g.segment<3>(3 * i) += 2.0 * c * r;
      g.segment<3>(3 * j) -= 2.0 * c * r;
      if (h)
        add_pair_block(i, j, 2.0 * c);
    }
    // (A0 / A)^2
    Vector3d ga[3];
    const double a = terms::triangle_area_gradient(xt[0], xt[1], xt[2], ga);
    const double r = b.a0[s] / a;
    e += wt * r * r;
    const double c1 = -2.0 * wt * r * r / a; // d/dA of wt A0^2 / A^2
    for (int k = 0; k < 3; ++k)
      g.segment<3>(3 * v[k]) += c1 * ga[k];
    if (h) {
      Eigen::Matrix<double, 9, 9> ha;
      terms::triangle_area_hessian(xt, ha);
      const double c2 = 6.0 * wt * r * r / (a * a); // d2/dA2
      for (int p = 0; p < 3; ++p)
        for (int q = 0; q < 3; ++q)
          h->block<3, 3>(3 * v[p], 3 * v[q]) +=
              c2 * ga[p] * ga[q].transpose() + c1 * ha.block<3, 3>(3 * p, 3 * q);
    }
  }
  return e;
}

double DispersedFibreSprings::invariant(const Positions& x, std::size_t b) const {
  VectorXd g;
  return invariant_and_derivatives(bonds_[b], x, g, nullptr);
}

double DispersedFibreSprings::energy(const Positions& x) const {
  double u = 0.0;
  VectorXd g;
  for (const auto& b : bonds_) {
    double psi, d1, d2;
    law(b, invariant_and_derivatives(b, x, g, nullptr), psi, d1, d2);
    u += psi;
  }
  return u;
}

void DispersedFibreSprings::add_forces(const Positions& x, Positions& f) const {
  VectorXd g;
  for (const auto& b : bonds_) {
    double psi, d1, d2;
    law(b, invariant_and_derivatives(b, x, g, nullptr), psi, d1, d2);
    if (d1 == 0.0)
      continue;
    for (int k = 0; k < b.n; ++k)
      f.col(b.p[k]) -= d1 * g.segment<3>(3 * k);
  }
}

void DispersedFibreSprings::add_hessian(const Positions& x, Triplets& hessian) const {
  VectorXd g;
  MatrixXd h;
  for (const auto& b : bonds_) {
    double psi, d1, d2;
    law(b, invariant_and_derivatives(b, x, g, &h), psi, d1, d2);
    if (d1 == 0.0 && d2 == 0.0)
      continue;
    const MatrixXd k = d2 * g * g.transpose() + d1 * h;
    for (int p = 0; p < b.n; ++p)
      for (int q = 0; q < b.n; ++q)
        terms::push_block(hessian, b.p[p], b.p[q], k.block<3, 3>(3 * p, 3 * q));
  }
}

double DispersedFibreSprings::stiffness_bound(const Positions& x) const {
  // per particle, the sum over its elements of the norms of its rows' blocks (Gershgorin)
  std::vector<double> k(static_cast<std::size_t>(x.cols()), 0.0);
  VectorXd g;
  MatrixXd h;
  for (const auto& b : bonds_) {
    double psi, d1, d2;
    const double e = invariant_and_derivatives(b, x, g, &h);
    // a slack bond reports the stiffness it takes on at E = 0+
    law(b, std::max(e, 1e-12), psi, d1, d2);
    const MatrixXd m = d2 * g * g.transpose() + d1 * h;
    for (int p = 0; p < b.n; ++p)
      for (int q = 0; q < b.n; ++q)
        k[static_cast<std::size_t>(b.p[p])] += m.block<3, 3>(3 * p, 3 * q).norm();
  }
  return k.empty() ? 0.0 : *std::max_element(k.begin(), k.end());
}

void DispersedFibreSprings::for_each_element_virial(const Positions& x,
                                                    const ElementVirialSink& sink) const {
  VectorXd g;
  for (const auto& b : bonds_) {
    double psi, d1, d2;
    law(b, invariant_and_derivatives(b, x, g, nullptr), psi, d1, d2);
    if (d1 == 0.0)
      continue;
    Vector3d c = Vector3d::Zero();
    for (int k = 0; k < b.n; ++k)
      c += x.col(b.p[k]);
    c /= b.n;
    Matrix3d w = Matrix3d::Zero();
    for (int k = 0; k < b.n; ++k)
      w -= (x.col(b.p[k]) - c) * (d1 * g.segment<3>(3 * k)).transpose();
    sink(b.p, b.n, w);
  }
}

void DispersedFibreSprings::add_virial(const Positions& x, const VectorXd& weight,
                                       Matrix3d& virial) const {
  // p[0], p[1]: the element's fibre particles
  for_each_element_virial(x, [&](const int* p, int, const Matrix3d& w) {
    virial += 0.5 * (weight[p[0]] + weight[p[1]]) * w;
  });
}

double DispersedFibreSprings::tension(const Positions& x, std::size_t b) const {
  const Element& e = bonds_[b];
  double psi, d1, d2;
  law(e, invariant(x, b), psi, d1, d2);
  // dU/dl of the bond's own stretch: psi' (1 - 3 kappa) 2 l / l0^2
  const double l = (x.col(e.p[1]) - x.col(e.p[0])).norm();
  return d1 * (1.0 - 3.0 * kappa_) * 2.0 * l * e.inv_l0_sq;
}

std::optional<std::string> DispersedFibreSprings::check(const Positions& x) const {
  std::size_t n_bad = 0, worst = 0;
  double worst_s = -1.0;
  for (std::size_t b = 0; b < bonds_.size(); ++b) {
    const double e = invariant(x, b);
    const double s = e > 0.0 ? bonds_[b].k2 * e * e : 0.0;
    if (!std::isfinite(e) || s > FibreSprings::exponent_cap()) {
      ++n_bad;
      if (!(s <= worst_s)) {
        worst_s = s;
        worst = b;
      }
    }
  }
  if (n_bad == 0)
    return std::nullopt;
  std::ostringstream s;
  s << "fibre_springs: " << n_bad << " bond(s) beyond the exponent cap k2 E^2 > "
    << FibreSprings::exponent_cap() << " (polynomial continuation active); worst bond " << worst
    << " (family " << bonds_[worst].family << ", particles " << bonds_[worst].p[0] << ", "
    << bonds_[worst].p[1] << ") at E = " << invariant(x, worst) << " (kappa " << kappa_
    << "), k2 E^2 = " << worst_s;
  return s.str();
}

} // namespace mesowall::dpd
