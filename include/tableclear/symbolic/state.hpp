#pragma once
/// \file state.hpp
/// The symbolic state of thesis §3.4.2 as plain data: objects, facts and action costs, with no
/// geometry. Objects are referred to by index into State::objects; directions by index 0..3
/// (dir1 = +axis1, dir2 = −axis1, dir3 = +axis2, dir4 = −axis2).

#include <array>
#include <string>
#include <vector>

namespace tableclear::symbolic {

constexpr int kNumDirections = 4;
using ObjectId = int;
using DirectionId = int;

/// "dir1" … "dir4" for 0 … 3.
const char* directionName(DirectionId d);
/// 0 … 3 for "dir1" … "dir4" (case-insensitive); −1 otherwise.
DirectionId directionFromName(const std::string& name);

/// Per-object static data: which actions exist at all and what pushes cost.
struct ObjectInfo {
  std::string name;
  /// The gripper fits across the object (width in [closing, opening]); false = no grasp action.
  /// For an ambiguous object: its parts fit once it is singulated (state generation sets it).
  bool grasp_feasible = true;
  /// false = the push is impossible: never graspable within the length limit, or it leaves the
  /// table. Static: not changed by any action.
  std::array<bool, kNumDirections> push_feasible{true, true, true, true};
  /// Cost of push(o, d), ≥ 1: ceil(exp(k·(n − d_min))).
  std::array<int, kNumDirections> push_cost{1, 1, 1, 1};
  /// The object must be removed for the goal to hold; sub-goals clear it.
  bool in_goal = true;
  /// The object may be several objects seen as one (wider than any single object the gripper
  /// could take): grasp(o) needs singulate(o) first, and o has no push (validate()). Static.
  bool ambiguous = false;
  /// singulate(o) exists (only for an ambiguous object; false = every singulation push is
  /// blocked or leaves the table, the workspace or the view). Static.
  bool singulate_feasible = false;
  /// Cost of singulate(o), ≥ 1 (the push cost rule); 1 for an object that is not ambiguous.
  int singulate_cost = 1;

  bool operator==(const ObjectInfo& o) const {
    return name == o.name && grasp_feasible == o.grasp_feasible &&
           push_feasible == o.push_feasible && push_cost == o.push_cost && in_goal == o.in_goal &&
           ambiguous == o.ambiguous && singulate_feasible == o.singulate_feasible &&
           singulate_cost == o.singulate_cost;
  }
};

struct On {  ///< on(top, bottom)
  ObjectId top, bottom;
};
struct BlockGrasp {  ///< block_grasp(blocker, blocked)
  ObjectId blocker, blocked;
};
struct BlockPush {  ///< block_push(blocker, pushed, dir)
  ObjectId blocker, pushed;
  DirectionId dir;
};
struct IkUnfeasibleDir {  ///< ik_unfeasible_dir(object, dir)
  ObjectId object;
  DirectionId dir;
};

/// A symbolic state. Facts are sets: canonicalize() sorts them and drops duplicates, and
/// operator== compares canonical forms.
struct State {
  std::vector<ObjectInfo> objects;
  std::vector<On> on;
  std::vector<BlockGrasp> block_grasp;
  std::vector<BlockPush> block_push;
  std::vector<ObjectId> ik_unfeasible_grasp;
  std::vector<IkUnfeasibleDir> ik_unfeasible_dir;
  std::vector<ObjectId> ik_unfeasible_singulate;  ///< the arm cannot do singulate(o)
  std::vector<ObjectId> removed;
  /// singulated(o): singulate(o) was applied (an ambiguous object's parts are graspable).
  std::vector<ObjectId> singulated;
  // The goal is ObjectInfo::in_goal per object, so "remove nothing" (all false) is a goal too.

  int numObjects() const { return static_cast<int>(objects.size()); }
  /// The goal as an explicit, sorted list: the objects with ObjectInfo::in_goal set (possibly
  /// none).
  std::vector<ObjectId> goalObjects() const;
  /// Sorts every fact list and drops duplicates.
  void canonicalize();
  /// Throws InvalidArgument (message starting "State: ") for the first problem found:
  /// - an object with an empty name, or a name repeated (names are case-sensitive);
  /// - a push_cost or singulate_cost below 1;
  /// - an ambiguous object with a feasible push (it is graspable only once singulated, which
  ///   no push does), or an object that is not ambiguous with singulate_feasible or a
  ///   singulate_cost other than 1 (so that every document form of a state is canonical);
  /// - in on, block_grasp, block_push, ik_unfeasible_grasp, ik_unfeasible_dir,
  ///   ik_unfeasible_singulate, removed or singulated: an object index outside
  ///   0..numObjects()-1 or a direction outside 0..3 (the message names the list, the position
  ///   and the values); in singulated, an object that is not ambiguous;
  /// - a reflexive fact: on(x, x), block_grasp(x, x) or block_push(x, x, d).
  void validate() const;
};

bool operator==(const State& a, const State& b);
inline bool operator!=(const State& a, const State& b) { return !(a == b); }

/// Fact comparisons (lexicographic), used by canonicalize().
bool operator<(const On& a, const On& b);
bool operator<(const BlockGrasp& a, const BlockGrasp& b);
bool operator<(const BlockPush& a, const BlockPush& b);
bool operator<(const IkUnfeasibleDir& a, const IkUnfeasibleDir& b);
bool operator==(const On& a, const On& b);
bool operator==(const BlockGrasp& a, const BlockGrasp& b);
bool operator==(const BlockPush& a, const BlockPush& b);
bool operator==(const IkUnfeasibleDir& a, const IkUnfeasibleDir& b);

}  // namespace tableclear::symbolic
