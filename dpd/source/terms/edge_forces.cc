#include <mesowall/dpd/terms/edge_forces.h>

#include <stdexcept>

namespace mesowall::dpd {

EdgeForces::EdgeForces(std::vector<std::vector<int>> groups)
    : groups_(std::move(groups)) {
  for (std::size_t g = 0; g < groups_.size(); ++g)
    if (groups_[g].empty())
      throw std::runtime_error("EdgeForces: group " + std::to_string(g) + " is empty");
  total_.assign(groups_.size(), Eigen::Vector3d::Zero());
  share_.assign(groups_.size(), Eigen::Vector3d::Zero());
}

namespace {
std::vector<std::vector<int>> lookup(const WallMesh& mesh, const std::vector<std::string>& names) {
  std::vector<std::vector<int>> g;
  for (const auto& n : names) {
    auto it = mesh.topology.groups.find(n);
    if (it == mesh.topology.groups.end())
      throw std::runtime_error("EdgeForces: the mesh has no particle group '" + n + "'");
    g.push_back(it->second);
  }
  return g;
}
} // namespace

EdgeForces::EdgeForces(const WallMesh& mesh, const std::vector<std::string>& group_names)
    : EdgeForces(lookup(mesh, group_names)) {}

void EdgeForces::set_total_force(std::size_t i, const Eigen::Vector3d& total_force) {
  if (i >= groups_.size())
    throw std::runtime_error("EdgeForces::set_total_force: group " + std::to_string(i) +
                             " does not exist (" + std::to_string(groups_.size()) + " groups)");
  total_[i] = total_force;
  share_[i] = total_force / static_cast<double>(groups_[i].size());
}

double EdgeForces::energy(const Positions& x) const {
  double e = 0.0;
  for (std::size_t g = 0; g < groups_.size(); ++g)
    for (int i : groups_[g])
      e -= share_[g].dot(x.col(i));
  return e;
}

void EdgeForces::add_forces(const Positions&, Positions& f) const {
  for (std::size_t g = 0; g < groups_.size(); ++g)
    for (int i : groups_[g])
      f.col(i) += share_[g];
}

} // namespace mesowall::dpd
