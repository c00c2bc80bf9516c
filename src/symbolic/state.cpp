#include "tableclear/symbolic/state.hpp"

#include <algorithm>
#include <cctype>
#include <set>
#include <tuple>

#include "tableclear/core/error.hpp"

namespace tableclear::symbolic {

namespace {

constexpr const char* kDirectionNames[kNumDirections] = {"dir1", "dir2", "dir3", "dir4"};

template <typename T>
void sortUnique(std::vector<T>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

// Every message names the fact list, the position in it and the offending values, so a caller
// building states by hand can find the bad entry.
[[noreturn]] void fail(const std::string& what) { throw InvalidArgument("State: " + what); }

std::string dirText(DirectionId d) {
  return (d >= 0 && d < kNumDirections) ? kDirectionNames[d] : std::to_string(d);
}

// The singulation fields of one object (state.hpp: ambiguous objects have no push, the others
// no singulation).
void checkSingulation(int i, const ObjectInfo& info) {
  const std::string who = "objects[" + std::to_string(i) + "] (\"" + info.name + "\")";
  if (info.singulate_cost < 1) {
    fail(who + " has singulate_cost = " + std::to_string(info.singulate_cost) + ", expected >= 1");
  }
  if (info.ambiguous) {
    for (DirectionId d = 0; d < kNumDirections; ++d) {
      if (info.push_feasible[static_cast<size_t>(d)]) {
        fail(who + " is ambiguous but push " + kDirectionNames[d] +
             " is feasible (an ambiguous object is only singulated)");
      }
    }
  } else if (info.singulate_feasible || info.singulate_cost != 1) {
    fail(who + " is not ambiguous but has singulate_feasible = " +
         (info.singulate_feasible ? "true" : "false") +
         " and singulate_cost = " + std::to_string(info.singulate_cost) + ", expected false and 1");
  }
}

}  // namespace

const char* directionName(DirectionId d) {
  if (d < 0 || d >= kNumDirections) {
    throw InvalidArgument("directionName: direction " + std::to_string(d) + " is not in 0..3");
  }
  return kDirectionNames[d];
}

DirectionId directionFromName(const std::string& name) {
  std::string lower(name);
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (DirectionId d = 0; d < kNumDirections; ++d) {
    if (lower == kDirectionNames[d]) return d;
  }
  return -1;
}

std::vector<ObjectId> State::goalObjects() const {
  std::vector<ObjectId> result;
  for (ObjectId o = 0; o < numObjects(); ++o) {
    if (objects[static_cast<size_t>(o)].in_goal) result.push_back(o);
  }
  return result;
}

void State::canonicalize() {
  sortUnique(on);
  sortUnique(block_grasp);
  sortUnique(block_push);
  sortUnique(ik_unfeasible_grasp);
  sortUnique(ik_unfeasible_dir);
  sortUnique(ik_unfeasible_singulate);
  sortUnique(removed);
  sortUnique(singulated);
}

void State::validate() const {
  const int n = numObjects();
  std::set<std::string> names;
  for (int i = 0; i < n; ++i) {
    const ObjectInfo& info = objects[static_cast<size_t>(i)];
    if (info.name.empty()) fail("objects[" + std::to_string(i) + "] has an empty name");
    if (!names.insert(info.name).second) {
      fail("objects[" + std::to_string(i) + "] repeats the name \"" + info.name + "\"");
    }
    for (DirectionId d = 0; d < kNumDirections; ++d) {
      if (info.push_cost[static_cast<size_t>(d)] < 1) {
        fail("objects[" + std::to_string(i) + "] (\"" + info.name + "\") has push_cost[" +
             kDirectionNames[d] + "] = " + std::to_string(info.push_cost[static_cast<size_t>(d)]) +
             ", expected >= 1");
      }
    }
    checkSingulation(i, info);
  }

  auto checkObject = [n](ObjectId id, const std::string& fact) {
    if (id < 0 || id >= n) {
      fail(fact + ": object index " + std::to_string(id) + " is not in 0.." +
           std::to_string(n - 1));
    }
  };
  auto checkDir = [](DirectionId d, const std::string& fact) {
    if (d < 0 || d >= kNumDirections) {
      fail(fact + ": direction " + std::to_string(d) + " is not in 0..3");
    }
  };
  auto pair = [](const char* list, size_t i, int a, int b) {
    return std::string(list) + "[" + std::to_string(i) + "] = (" + std::to_string(a) + ", " +
           std::to_string(b) + ")";
  };
  auto triple = [](const char* list, size_t i, int a, int b, DirectionId d) {
    return std::string(list) + "[" + std::to_string(i) + "] = (" + std::to_string(a) + ", " +
           std::to_string(b) + ", " + dirText(d) + ")";
  };
  auto single = [](const char* list, size_t i, int a) {
    return std::string(list) + "[" + std::to_string(i) + "] = " + std::to_string(a);
  };

  for (size_t i = 0; i < on.size(); ++i) {
    const std::string fact = pair("on", i, on[i].top, on[i].bottom);
    checkObject(on[i].top, fact);
    checkObject(on[i].bottom, fact);
    if (on[i].top == on[i].bottom) fail(fact + ": an object cannot be on itself");
  }
  for (size_t i = 0; i < block_grasp.size(); ++i) {
    const std::string fact = pair("block_grasp", i, block_grasp[i].blocker, block_grasp[i].blocked);
    checkObject(block_grasp[i].blocker, fact);
    checkObject(block_grasp[i].blocked, fact);
    if (block_grasp[i].blocker == block_grasp[i].blocked) {
      fail(fact + ": an object cannot block itself");
    }
  }
  for (size_t i = 0; i < block_push.size(); ++i) {
    const BlockPush& f = block_push[i];
    const std::string fact = triple("block_push", i, f.blocker, f.pushed, f.dir);
    checkObject(f.blocker, fact);
    checkObject(f.pushed, fact);
    checkDir(f.dir, fact);
    if (f.blocker == f.pushed) fail(fact + ": an object cannot block itself");
  }
  for (size_t i = 0; i < ik_unfeasible_grasp.size(); ++i) {
    checkObject(ik_unfeasible_grasp[i], single("ik_unfeasible_grasp", i, ik_unfeasible_grasp[i]));
  }
  for (size_t i = 0; i < ik_unfeasible_dir.size(); ++i) {
    const IkUnfeasibleDir& f = ik_unfeasible_dir[i];
    const std::string fact = "ik_unfeasible_dir[" + std::to_string(i) + "] = (" +
                             std::to_string(f.object) + ", " + dirText(f.dir) + ")";
    checkObject(f.object, fact);
    checkDir(f.dir, fact);
  }
  for (size_t i = 0; i < ik_unfeasible_singulate.size(); ++i) {
    checkObject(ik_unfeasible_singulate[i],
                single("ik_unfeasible_singulate", i, ik_unfeasible_singulate[i]));
  }
  for (size_t i = 0; i < removed.size(); ++i) {
    checkObject(removed[i], single("removed", i, removed[i]));
  }
  for (size_t i = 0; i < singulated.size(); ++i) {
    const std::string fact = single("singulated", i, singulated[i]);
    checkObject(singulated[i], fact);
    if (!objects[static_cast<size_t>(singulated[i])].ambiguous) {
      fail(fact + ": only an ambiguous object can be singulated");
    }
  }
}

bool operator==(const State& a, const State& b) {
  State ca = a;
  State cb = b;
  ca.canonicalize();
  cb.canonicalize();
  return ca.objects == cb.objects && ca.on == cb.on && ca.block_grasp == cb.block_grasp &&
         ca.block_push == cb.block_push && ca.ik_unfeasible_grasp == cb.ik_unfeasible_grasp &&
         ca.ik_unfeasible_dir == cb.ik_unfeasible_dir &&
         ca.ik_unfeasible_singulate == cb.ik_unfeasible_singulate && ca.removed == cb.removed &&
         ca.singulated == cb.singulated;
}

bool operator<(const On& a, const On& b) {
  return std::tie(a.top, a.bottom) < std::tie(b.top, b.bottom);
}
bool operator<(const BlockGrasp& a, const BlockGrasp& b) {
  return std::tie(a.blocker, a.blocked) < std::tie(b.blocker, b.blocked);
}
bool operator<(const BlockPush& a, const BlockPush& b) {
  return std::tie(a.blocker, a.pushed, a.dir) < std::tie(b.blocker, b.pushed, b.dir);
}
bool operator<(const IkUnfeasibleDir& a, const IkUnfeasibleDir& b) {
  return std::tie(a.object, a.dir) < std::tie(b.object, b.dir);
}
bool operator==(const On& a, const On& b) { return a.top == b.top && a.bottom == b.bottom; }
bool operator==(const BlockGrasp& a, const BlockGrasp& b) {
  return a.blocker == b.blocker && a.blocked == b.blocked;
}
bool operator==(const BlockPush& a, const BlockPush& b) {
  return a.blocker == b.blocker && a.pushed == b.pushed && a.dir == b.dir;
}
bool operator==(const IkUnfeasibleDir& a, const IkUnfeasibleDir& b) {
  return a.object == b.object && a.dir == b.dir;
}

}  // namespace tableclear::symbolic
