// World's snapshots (world.hpp): saveState and restoreState, the physics state copied out of
// MuJoCo's data and back, so that rollouts can try several pushes from one start.
#include <algorithm>
#include <string>
#include <vector>

#include "tableclear/core/error.hpp"
#include "world_impl.hpp"

namespace tableclear::sim {

namespace {
template <typename T>
std::vector<double> copyOf(const T* p, int n) {
  return std::vector<double>(p, p + n);
}
void copyInto(const std::vector<double>& v, double* p, int n, const char* what) {
  if (static_cast<int>(v.size()) != n)
    throw InvalidArgument(std::string("World::restoreState: ") + what +
                          " has another size: a state of another world");
  std::copy(v.begin(), v.end(), p);
}
}  // namespace

WorldState World::saveState() const {
  const mjModel* m = impl_->model;
  const mjData* d = impl_->data;
  WorldState s;
  s.qpos = copyOf(d->qpos, m->nq);
  s.qvel = copyOf(d->qvel, m->nv);
  s.act = copyOf(d->act, m->na);
  s.ctrl = copyOf(d->ctrl, m->nu);
  s.mocap_pos = copyOf(d->mocap_pos, 3 * m->nmocap);
  s.mocap_quat = copyOf(d->mocap_quat, 4 * m->nmocap);
  s.qacc_warmstart = copyOf(d->qacc_warmstart, m->nv);
  s.time = d->time;
  s.commanded = impl_->commanded;
  return s;
}

void World::restoreState(const WorldState& s) {
  const mjModel* m = impl_->model;
  mjData* d = impl_->data;
  copyInto(s.qpos, d->qpos, m->nq, "qpos");
  copyInto(s.qvel, d->qvel, m->nv, "qvel");
  copyInto(s.act, d->act, m->na, "act");
  copyInto(s.ctrl, d->ctrl, m->nu, "ctrl");
  copyInto(s.mocap_pos, d->mocap_pos, 3 * m->nmocap, "mocap_pos");
  copyInto(s.mocap_quat, d->mocap_quat, 4 * m->nmocap, "mocap_quat");
  copyInto(s.qacc_warmstart, d->qacc_warmstart, m->nv, "qacc_warmstart");
  d->time = s.time;
  impl_->commanded = s.commanded;
  impl_->unstable = false;
  mj_forward(impl_->model, d);
}

}  // namespace tableclear::sim
