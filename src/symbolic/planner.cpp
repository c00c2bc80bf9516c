#include "tableclear/symbolic/planner.hpp"

#include <algorithm>
#include <limits>
#include <queue>
#include <tuple>
#include <unordered_map>

#include "tableclear/core/error.hpp"

namespace tableclear::symbolic {
namespace {

using Mask = std::uint64_t;
constexpr int kInf = std::numeric_limits<int>::max() / 4;
constexpr int kMaxObjects = 64;

Mask bit(int i) { return Mask{1} << i; }
bool has(Mask m, int i) { return (m >> i) & 1u; }

/// The state's facts compiled into per-object masks: the search never touches fact lists.
struct Compiled {
  int n = 0;
  Mask all = 0;
  Mask goal = 0;
  Mask removed0 = 0;  ///< removed before the plan (their facts stay; see planner.hpp)
  std::vector<Mask> grasp_blockers;  ///< x with block_grasp(x, o)
  std::vector<Mask> tops;            ///< x with on(x, o)
  std::vector<Mask> bottoms;         ///< x with on(o, x): o can never be pushed
  std::vector<std::array<Mask, kNumDirections>> push_blockers;
  std::vector<char> grasp_ok;  ///< a grasp action exists
  std::vector<char> ik_grasp;  ///< ik_unfeasible_grasp (deleted by pushing o)
  std::vector<std::array<char, kNumDirections>> push_ok;  ///< feasible and no ik flag
  std::vector<std::array<int, kNumDirections>> cost;
  /// Ambiguous and not singulated before the plan: grasped only after singulate(o).
  std::vector<char> needs_singulation;
  std::vector<char> singulate_ok;  ///< singulate(o) exists and has no ik flag
  std::vector<int> singulate_cost;
  /// Cheapest push ignoring blockers (for an object that needs singulation, the singulation);
  /// kInf if none possible.
  std::vector<int> min_push;
  std::vector<char> self_loop;  ///< direct grasp impossible until o is pushed (or singulated)
  std::vector<char> never;      ///< can never be removed

  explicit Compiled(const State& s) : n(s.numObjects()) {
    all = n == kMaxObjects ? ~Mask{0} : bit(n) - 1;
    grasp_blockers.assign(static_cast<size_t>(n), 0);
    tops.assign(static_cast<size_t>(n), 0);
    bottoms.assign(static_cast<size_t>(n), 0);
    push_blockers.assign(static_cast<size_t>(n), {0, 0, 0, 0});
    grasp_ok.assign(static_cast<size_t>(n), 0);
    ik_grasp.assign(static_cast<size_t>(n), 0);
    push_ok.assign(static_cast<size_t>(n), {0, 0, 0, 0});
    cost.assign(static_cast<size_t>(n), {1, 1, 1, 1});
    for (int o = 0; o < n; ++o) {
      const auto& info = s.objects[static_cast<size_t>(o)];
      if (info.in_goal) goal |= bit(o);
      grasp_ok[static_cast<size_t>(o)] = info.grasp_feasible;
      for (int d = 0; d < kNumDirections; ++d) {
        push_ok[static_cast<size_t>(o)][static_cast<size_t>(d)] =
            info.push_feasible[static_cast<size_t>(d)];
        cost[static_cast<size_t>(o)][static_cast<size_t>(d)] =
            info.push_cost[static_cast<size_t>(d)];
      }
    }
    for (ObjectId o : s.removed) removed0 |= bit(o);
    for (const auto& f : s.block_grasp)
      grasp_blockers[static_cast<size_t>(f.blocked)] |= bit(f.blocker);
    for (const auto& f : s.on) {
      tops[static_cast<size_t>(f.bottom)] |= bit(f.top);
      bottoms[static_cast<size_t>(f.top)] |= bit(f.bottom);
    }
    for (const auto& f : s.block_push) {
      push_blockers[static_cast<size_t>(f.pushed)][static_cast<size_t>(f.dir)] |= bit(f.blocker);
    }
    for (ObjectId o : s.ik_unfeasible_grasp) ik_grasp[static_cast<size_t>(o)] = 1;
    for (const auto& f : s.ik_unfeasible_dir)
      push_ok[static_cast<size_t>(f.object)][static_cast<size_t>(f.dir)] = 0;
    compileSingulations(s);
    min_push.assign(static_cast<size_t>(n), kInf);
    self_loop.assign(static_cast<size_t>(n), 0);
    never.assign(static_cast<size_t>(n), 0);
    for (int o = 0; o < n; ++o) {
      const size_t i = static_cast<size_t>(o);
      if (bottoms[i] == 0) {
        for (int d = 0; d < kNumDirections; ++d) {
          if (push_ok[i][static_cast<size_t>(d)])
            min_push[i] = std::min(min_push[i], cost[i][static_cast<size_t>(d)]);
        }
        // An ambiguous object has no push (State::validate): its singulation is its push.
        if (singulate_ok[i]) min_push[i] = std::min(min_push[i], singulate_cost[i]);
      }
      // A blocker removed before the plan can never be handled: only pushing o clears it.
      self_loop[i] = ik_grasp[i] || (grasp_blockers[i] & removed0) != 0 || needs_singulation[i];
      // A top removed before the plan keeps its on fact forever.
      never[i] = !grasp_ok[i] || (tops[i] & removed0) != 0 ||
                 (needs_singulation[i] && min_push[i] >= kInf);
    }
  }

  void compileSingulations(const State& s) {
    needs_singulation.assign(static_cast<size_t>(n), 0);
    singulate_ok.assign(static_cast<size_t>(n), 0);
    singulate_cost.assign(static_cast<size_t>(n), 1);
    for (int o = 0; o < n; ++o) {
      const auto& info = s.objects[static_cast<size_t>(o)];
      needs_singulation[static_cast<size_t>(o)] = info.ambiguous;
      singulate_ok[static_cast<size_t>(o)] = info.ambiguous && info.singulate_feasible;
      singulate_cost[static_cast<size_t>(o)] = info.singulate_cost;
    }
    for (ObjectId o : s.singulated) {
      needs_singulation[static_cast<size_t>(o)] = 0;
      singulate_ok[static_cast<size_t>(o)] = 0;
    }
    for (ObjectId o : s.ik_unfeasible_singulate) singulate_ok[static_cast<size_t>(o)] = 0;
  }
};

/// Search state: objects removed by the plan (R) and pushed and still present (P).
struct Key {
  Mask removed, pushed;
  bool operator==(const Key& k) const { return removed == k.removed && pushed == k.pushed; }
};
struct KeyHash {
  size_t operator()(const Key& k) const {
    std::uint64_t h = k.removed * 0x9E3779B97F4A7C15ull;
    h ^= k.pushed + 0x632BE59BD9B4E019ull + (h << 6) + (h >> 2);
    return static_cast<size_t>(h);
  }
};

/// Two objects that must each be handled before the other's direct grasp (see heuristic()).
struct CyclePair {
  int cost, u, v;
};

class Search {
 public:
  Search(const Compiled& c, const PlannerOptions& o) : c_(c), options_(o) {}

  bool present(const Key& k, int o) const { return !has(k.removed | c_.removed0, o); }

  bool graspApplicable(const Key& k, int o) const {
    const size_t i = static_cast<size_t>(o);
    if (!present(k, o) || !c_.grasp_ok[i]) return false;
    if ((c_.tops[i] & ~k.removed) != 0) return false;
    if (has(k.pushed, o)) return true;  // pushing o deleted every block_grasp(·, o) and its ik flag
    if (c_.needs_singulation[i]) return false;
    return !c_.ik_grasp[i] && (c_.grasp_blockers[i] & ~(k.removed | k.pushed)) == 0;
  }

  /// singulate(o) applies: o needs it, it exists, o stands on nothing and nothing on it.
  bool singulateApplicable(const Key& k, int o) const {
    const size_t i = static_cast<size_t>(o);
    if (!present(k, o) || has(k.pushed, o) || !c_.singulate_ok[i]) return false;
    return c_.bottoms[i] == 0 && (c_.tops[i] & ~k.removed) == 0;
  }

  /// Cheapest applicable push direction of o, or −1.
  int bestPush(const Key& k, int o) const {
    const size_t i = static_cast<size_t>(o);
    if (!present(k, o) || has(k.pushed, o) || c_.bottoms[i] != 0) return -1;
    if ((c_.tops[i] & ~k.removed) != 0) return -1;
    const Mask handled = k.removed | k.pushed;
    int best = -1;
    for (int d = 0; d < kNumDirections; ++d) {
      if (!c_.push_ok[i][static_cast<size_t>(d)]) continue;
      if ((c_.push_blockers[i][static_cast<size_t>(d)] & ~handled) != 0) continue;
      if (best < 0 || c_.cost[i][static_cast<size_t>(d)] < c_.cost[i][static_cast<size_t>(best)])
        best = d;
    }
    return best;
  }

  /// Grasps every goal object whose grasp is applicable, until none is (exact: planner.hpp).
  /// Appends the grasps to `grasps` in plan order: within a round, objects not pushed first,
  /// then pushed ones, each by index.
  void closeGoalGrasps(Key& k, std::vector<ObjectId>& grasps) const {
    for (bool changed = true; changed;) {
      changed = false;
      Mask round = 0;
      for (int o = 0; o < c_.n; ++o) {
        if (has(c_.goal, o) && graspApplicable(k, o)) round |= bit(o);
      }
      if (round == 0) break;
      for (int pass = 0; pass < 2; ++pass) {
        for (int o = 0; o < c_.n; ++o) {
          if (has(round, o) && has(k.pushed, o) == (pass == 1)) grasps.push_back(o);
        }
      }
      k.removed |= round;
      k.pushed &= ~round;
      changed = true;
    }
  }

  /// Objects that are the blocker or top of a fact that still holds on a present object.
  Mask blockingObjects(const Key& k) const {
    const Mask present_mask = c_.all & ~(k.removed | c_.removed0);
    const Mask unhandled = present_mask & ~k.pushed;
    Mask blocking = 0;
    for (int o = 0; o < c_.n; ++o) {
      if (!has(present_mask, o)) continue;
      const size_t i = static_cast<size_t>(o);
      blocking |= c_.tops[i] & present_mask;
      if (has(k.pushed, o)) continue;  // pushing o deleted the facts with o as target
      blocking |= c_.grasp_blockers[i] & unhandled;
      for (const Mask m : c_.push_blockers[i]) blocking |= m & unhandled;
    }
    return blocking;
  }

  bool isGoal(const Key& k) const { return (c_.goal & ~(k.removed | c_.removed0)) == 0; }

  /// Admissible estimate of the remaining cost (planner.hpp); kInf for a dead end.
  int heuristic(const Key& k) const {
    if (options_.heuristic == PlannerOptions::Heuristic::kBlind) return 0;
    const Mask present_mask = c_.all & ~(k.removed | c_.removed0);
    // Objects that must still be grasped: the goal, and whatever stands on them (transitively).
    Mask must = c_.goal & present_mask;
    for (Mask frontier = must; frontier != 0;) {
      Mask next = 0;
      for (int o = 0; o < c_.n; ++o) {
        if (has(frontier, o)) next |= c_.tops[static_cast<size_t>(o)] & present_mask & ~must;
      }
      must |= next;
      frontier = next;
    }
    int h = 0;
    for (int o = 0; o < c_.n; ++o) {
      if (!has(must, o)) continue;
      if (c_.never[static_cast<size_t>(o)]) return kInf;
      ++h;
    }
    // Cycles of "must be handled before a direct grasp" among present, unpushed objects.
    const Mask unpushed = present_mask & ~k.pushed;
    Mask used = 0;
    for (int o = 0; o < c_.n; ++o) {  // self-loops
      if (!has(must & unpushed, o) || !c_.self_loop[static_cast<size_t>(o)]) continue;
      if (c_.min_push[static_cast<size_t>(o)] >= kInf) return kInf;
      h += c_.min_push[static_cast<size_t>(o)];
      used |= bit(o);
    }
    // Two-cycles u ⇄ v with at least one must-object; the first handled was pushed, and it
    // must be one whose incoming edge is a block_grasp (an object under another cannot be
    // pushed). Greedy packing, most expensive pair first.
    pairs_.clear();
    for (int u = 0; u < c_.n; ++u) {
      if (!has(unpushed & ~used, u)) continue;
      const size_t ui = static_cast<size_t>(u);
      const Mask preds_grasp = c_.grasp_blockers[ui] & unpushed;
      const Mask preds_on = c_.tops[ui] & present_mask;
      for (int v = u + 1; v < c_.n; ++v) {
        if (!has(unpushed & ~used, v) || (!has(must, u) && !has(must, v))) continue;
        const size_t vi = static_cast<size_t>(v);
        const bool v_to_u = has(preds_grasp, v) || has(preds_on, v);
        if (!v_to_u) continue;
        const bool u_to_v =
            has(c_.grasp_blockers[vi] & unpushed, u) || has(c_.tops[vi] & present_mask, u);
        if (!u_to_v) continue;
        int cost = kInf;
        if (has(preds_grasp, v)) cost = std::min(cost, c_.min_push[ui]);
        if (has(c_.grasp_blockers[vi], u)) cost = std::min(cost, c_.min_push[vi]);
        if (cost >= kInf) return kInf;
        pairs_.push_back({cost, u, v});
      }
    }
    std::sort(pairs_.begin(), pairs_.end(), [](const CyclePair& a, const CyclePair& b) {
      return a.cost != b.cost ? a.cost > b.cost : (a.u != b.u ? a.u < b.u : a.v < b.v);
    });
    for (const auto& p : pairs_) {
      if (has(used, p.u) || has(used, p.v)) continue;
      used |= bit(p.u) | bit(p.v);
      h += p.cost;
    }
    return h;
  }

  PlanResult run() {
    const auto start = std::chrono::steady_clock::now();
    PlanResult result;
    nodes_.clear();
    Key root{0, 0};
    Node root_node;
    closeGoalGrasps(root, root_node.grasps);
    root_node.key = root;
    root_node.g = static_cast<int>(root_node.grasps.size());
    root_node.h = heuristic(root);
    auto finish = [&](PlanStatus status, const std::string& message) {
      result.status = status;
      result.message = message;
      result.time_ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
              .count();
      return result;
    };
    if (options_.stop()) return finish(PlanStatus::kTimeout, kStoppedByTheCaller);
    if (root_node.h >= kInf)
      return finish(PlanStatus::kUnsolvable, "no plan removes every goal object");
    nodes_.push_back(root_node);
    best_g_.clear();
    best_g_[root] = root_node.g;
    using Entry = std::tuple<int, int, std::int64_t>;  // f, −g, id (min-heap via greater)
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
    open.emplace(root_node.g + root_node.h, -root_node.g, 0);
    result.generated = 1;

    while (!open.empty()) {
      const auto [f, neg_g, id] = open.top();
      open.pop();
      const Node node = nodes_[static_cast<size_t>(id)];
      if (best_g_[node.key] < node.g) continue;  // a cheaper path to this state was found
      if (isGoal(node.key)) {
        extractPlan(id, result.plan);
        result.cost = node.g;
        return finish(PlanStatus::kSolved, "");
      }
      ++result.expanded;
      if ((result.expanded & 255) == 0) {
        if (std::chrono::steady_clock::now() - start > options_.deadline) {
          return finish(PlanStatus::kTimeout, "deadline reached");
        }
        if (options_.stop()) return finish(PlanStatus::kTimeout, kStoppedByTheCaller);
      }
      if (options_.max_expansions > 0 && result.expanded >= options_.max_expansions) {
        return finish(PlanStatus::kTimeout, "expansion limit reached");
      }
      const Mask blocking = blockingObjects(node.key);
      for (int o = 0; o < c_.n; ++o) {
        if (!present(node.key, o)) continue;
        // Acting on an object out of the goal only helps if it still blocks something.
        if (!has(c_.goal, o) && !has(blocking, o)) continue;
        // Out of the goal: grasping (cost 1) dominates pushing when it is applicable.
        if (!has(c_.goal, o) && graspApplicable(node.key, o)) {
          Key k = node.key;
          k.removed |= bit(o);
          k.pushed &= ~bit(o);
          generate(id, node.g + 1, Action::grasp(o), k, open, result);
          continue;
        }
        if (c_.needs_singulation[static_cast<size_t>(o)]) {  // its only push (State::validate)
          if (!singulateApplicable(node.key, o)) continue;
          Key k = node.key;
          k.pushed |= bit(o);
          generate(id, node.g + c_.singulate_cost[static_cast<size_t>(o)], Action::singulate(o), k,
                   open, result);
          continue;
        }
        const int d = bestPush(node.key, o);
        if (d < 0) continue;
        Key k = node.key;
        k.pushed |= bit(o);
        generate(id, node.g + c_.cost[static_cast<size_t>(o)][static_cast<size_t>(d)],
                 Action::push(o, d), k, open, result);
      }
    }
    return finish(PlanStatus::kUnsolvable, "no plan removes every goal object");
  }

 private:
  struct Node {
    Key key{0, 0};
    int g = 0, h = 0;
    std::int64_t parent = -1;
    Action action;
    std::vector<ObjectId> grasps;  ///< goal grasps closed after `action`
  };

  template <typename Open>
  void generate(std::int64_t parent, int g, const Action& action, Key k, Open& open,
                PlanResult& result) {
    Node child;
    child.parent = parent;
    child.action = action;
    closeGoalGrasps(k, child.grasps);
    child.key = k;
    child.g = g + static_cast<int>(child.grasps.size());
    ++result.generated;
    auto it = best_g_.find(k);
    if (it != best_g_.end() && it->second <= child.g) return;
    child.h = heuristic(k);
    if (child.h >= kInf) return;
    best_g_[k] = child.g;
    nodes_.push_back(std::move(child));
    const auto id = static_cast<std::int64_t>(nodes_.size()) - 1;
    open.emplace(nodes_.back().g + nodes_.back().h, -nodes_.back().g, id);
  }

  void extractPlan(std::int64_t id, std::vector<Action>& plan) const {
    std::vector<std::int64_t> chain;
    for (std::int64_t i = id; i >= 0; i = nodes_[static_cast<size_t>(i)].parent) chain.push_back(i);
    std::reverse(chain.begin(), chain.end());
    for (std::int64_t i : chain) {
      const Node& node = nodes_[static_cast<size_t>(i)];
      if (node.parent >= 0) plan.push_back(node.action);
      for (ObjectId o : node.grasps) plan.push_back(Action::grasp(o));
    }
  }

  const Compiled& c_;
  const PlannerOptions& options_;
  std::vector<Node> nodes_;
  std::unordered_map<Key, int, KeyHash> best_g_;
  mutable std::vector<CyclePair> pairs_;  // scratch of heuristic()
};

/// Erases every element matching `pred`.
template <typename T, typename Pred>
void eraseIf(std::vector<T>& v, Pred pred) {
  v.erase(std::remove_if(v.begin(), v.end(), pred), v.end());
}

}  // namespace

const char* planStatusName(PlanStatus status) {
  switch (status) {
    case PlanStatus::kSolved:
      return "solved";
    case PlanStatus::kUnsolvable:
      return "unsolvable";
    case PlanStatus::kTimeout:
      return "timeout";
  }
  return "?";
}

std::string toString(const Action& action, const State& state) {
  const std::string& name = state.objects.at(static_cast<size_t>(action.object)).name;
  if (action.kind == Action::Kind::kGrasp) return "(grasp " + name + ")";
  if (action.kind == Action::Kind::kSingulate) return "(singulate " + name + ")";
  return "(push " + name + " " + directionName(action.dir) + ")";
}

int actionCost(const Action& action, const State& state) {
  if (action.kind == Action::Kind::kGrasp) return 1;
  const ObjectInfo& info = state.objects.at(static_cast<size_t>(action.object));
  if (action.kind == Action::Kind::kSingulate) return info.singulate_cost;
  return info.push_cost.at(static_cast<size_t>(action.dir));
}

void PlannerOptions::validate() const {
  if (deadline.count() <= 0) {
    throw InvalidArgument("PlannerOptions::deadline must be > 0 ms, got " +
                          std::to_string(deadline.count()));
  }
  if (max_expansions < 0) {
    throw InvalidArgument("PlannerOptions::max_expansions must be >= 0, got " +
                          std::to_string(max_expansions));
  }
}

PlanResult plan(const State& state, const PlannerOptions& options) {
  options.validate();
  state.validate();
  if (state.numObjects() > kMaxObjects) {
    throw InvalidArgument("plan: at most " + std::to_string(kMaxObjects) + " objects, got " +
                          std::to_string(state.numObjects()));
  }
  // Objects that share no fact never interact: each connected component of the fact graph is
  // planned on its own and the plans are concatenated (costs add up, so this stays optimal).
  const int n = state.numObjects();
  std::vector<int> parent(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) parent[static_cast<size_t>(i)] = i;
  auto find = [&](int x) {
    while (parent[static_cast<size_t>(x)] != x) {
      parent[static_cast<size_t>(x)] = parent[static_cast<size_t>(parent[static_cast<size_t>(x)])];
      x = parent[static_cast<size_t>(x)];
    }
    return x;
  };
  auto unite = [&](int a, int b) { parent[static_cast<size_t>(find(a))] = find(b); };
  for (const auto& f : state.on) unite(f.top, f.bottom);
  for (const auto& f : state.block_grasp) unite(f.blocker, f.blocked);
  for (const auto& f : state.block_push) unite(f.blocker, f.pushed);
  std::vector<std::vector<ObjectId>> components;
  {
    std::vector<int> component_of_root(static_cast<size_t>(n), -1);
    for (int o = 0; o < n; ++o) {
      const int r = find(o);
      if (component_of_root[static_cast<size_t>(r)] < 0) {
        component_of_root[static_cast<size_t>(r)] = static_cast<int>(components.size());
        components.emplace_back();
      }
      components[static_cast<size_t>(component_of_root[static_cast<size_t>(r)])].push_back(o);
    }
  }
  if (components.size() <= 1) {
    const Compiled compiled(state);
    Search search(compiled, options);
    return search.run();
  }

  const auto start = std::chrono::steady_clock::now();
  PlanResult total;
  total.status = PlanStatus::kSolved;
  for (const auto& members : components) {
    std::vector<int> local(static_cast<size_t>(n), -1);
    State sub;
    bool has_goal = false;
    for (ObjectId o : members) {
      local[static_cast<size_t>(o)] = sub.numObjects();
      sub.objects.push_back(state.objects[static_cast<size_t>(o)]);
      has_goal = has_goal || state.objects[static_cast<size_t>(o)].in_goal;
    }
    if (!has_goal) continue;
    auto in = [&](ObjectId o) { return local[static_cast<size_t>(o)] >= 0; };
    auto at = [&](ObjectId o) { return local[static_cast<size_t>(o)]; };
    for (const auto& f : state.on)
      if (in(f.top)) sub.on.push_back({at(f.top), at(f.bottom)});
    for (const auto& f : state.block_grasp)
      if (in(f.blocked)) sub.block_grasp.push_back({at(f.blocker), at(f.blocked)});
    for (const auto& f : state.block_push)
      if (in(f.pushed)) sub.block_push.push_back({at(f.blocker), at(f.pushed), f.dir});
    for (ObjectId o : state.ik_unfeasible_grasp)
      if (in(o)) sub.ik_unfeasible_grasp.push_back(at(o));
    for (const auto& f : state.ik_unfeasible_dir)
      if (in(f.object)) sub.ik_unfeasible_dir.push_back({at(f.object), f.dir});
    for (ObjectId o : state.ik_unfeasible_singulate)
      if (in(o)) sub.ik_unfeasible_singulate.push_back(at(o));
    for (ObjectId o : state.removed)
      if (in(o)) sub.removed.push_back(at(o));
    for (ObjectId o : state.singulated)
      if (in(o)) sub.singulated.push_back(at(o));

    PlannerOptions sub_options = options;
    const auto used = std::chrono::duration_cast<std::chrono::milliseconds>(
        std::chrono::steady_clock::now() - start);
    sub_options.deadline = std::max(std::chrono::milliseconds(1), options.deadline - used);
    const Compiled compiled(sub);
    Search search(compiled, sub_options);
    const PlanResult r = search.run();
    total.expanded += r.expanded;
    total.generated += r.generated;
    if (r.status != PlanStatus::kSolved) {
      total.status = r.status;
      total.message = r.message + " (component of " +
                      state.objects[static_cast<size_t>(members.front())].name + ")";
      total.plan.clear();
      total.cost = 0;
      break;
    }
    for (Action a : r.plan) {
      a.object = members[static_cast<size_t>(a.object)];
      total.plan.push_back(a);
    }
    total.cost += r.cost;
  }
  total.time_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return total;
}

bool applyAction(State& s, const Action& a, std::string* why) {
  auto fail = [&](const std::string& reason) {
    if (why) *why = toString(a, s) + ": " + reason;
    return false;
  };
  const ObjectId o = a.object;
  if (o < 0 || o >= s.numObjects()) {
    if (why) *why = "action on object index " + std::to_string(o) + " out of range";
    return false;
  }
  const auto& info = s.objects[static_cast<size_t>(o)];
  auto contains = [](const std::vector<ObjectId>& v, ObjectId x) {
    return std::find(v.begin(), v.end(), x) != v.end();
  };
  if (contains(s.removed, o)) return fail("already removed");
  for (const auto& f : s.on) {
    if (f.bottom == o) return fail("an object is on it");
  }
  if (a.kind == Action::Kind::kGrasp) {
    if (!info.grasp_feasible) return fail("the gripper does not fit");
    if (info.ambiguous && !contains(s.singulated, o)) return fail("ambiguous, not singulated");
    if (contains(s.ik_unfeasible_grasp, o)) return fail("ik_unfeasible_grasp");
    for (const auto& f : s.block_grasp) {
      if (f.blocked == o)
        return fail("block_grasp by " + s.objects[static_cast<size_t>(f.blocker)].name);
    }
    s.removed.push_back(o);
    std::sort(s.removed.begin(), s.removed.end());
    eraseIf(s.on, [&](const On& f) { return f.top == o; });
    eraseIf(s.block_grasp, [&](const BlockGrasp& f) { return f.blocker == o; });
    eraseIf(s.block_push, [&](const BlockPush& f) { return f.blocker == o; });
    return true;
  }
  if (a.kind == Action::Kind::kSingulate) {
    if (!info.ambiguous) return fail("not ambiguous");
    if (contains(s.singulated, o)) return fail("already singulated");
    if (!info.singulate_feasible) return fail("singulation infeasible");
    if (contains(s.ik_unfeasible_singulate, o)) return fail("ik_unfeasible_singulate");
  } else {
    if (a.dir < 0 || a.dir >= kNumDirections) return fail("direction out of range");
    if (!info.push_feasible[static_cast<size_t>(a.dir)]) return fail("push infeasible");
    for (const auto& f : s.ik_unfeasible_dir) {
      if (f.object == o && f.dir == a.dir) return fail("ik_unfeasible_dir");
    }
    for (const auto& f : s.block_push) {
      if (f.pushed == o && f.dir == a.dir) {
        return fail("block_push by " + s.objects[static_cast<size_t>(f.blocker)].name);
      }
    }
  }
  for (const auto& f : s.on) {
    if (f.top == o) return fail("it is on another object");
  }
  // A push and a singulation delete the same facts; a singulation also its own ik flag, and
  // adds singulated(o).
  eraseIf(s.block_grasp, [&](const BlockGrasp& f) { return f.blocker == o || f.blocked == o; });
  eraseIf(s.block_push, [&](const BlockPush& f) { return f.blocker == o || f.pushed == o; });
  eraseIf(s.ik_unfeasible_grasp, [&](ObjectId x) { return x == o; });
  eraseIf(s.ik_unfeasible_dir, [&](const IkUnfeasibleDir& f) { return f.object == o; });
  if (a.kind == Action::Kind::kSingulate) {
    eraseIf(s.ik_unfeasible_singulate, [&](ObjectId x) { return x == o; });
    s.singulated.push_back(o);
    std::sort(s.singulated.begin(), s.singulated.end());
  }
  return true;
}

bool validatePlan(const State& state, const std::vector<Action>& plan, std::string* why) {
  State s = state;
  for (size_t i = 0; i < plan.size(); ++i) {
    std::string reason;
    if (!applyAction(s, plan[i], &reason)) {
      if (why) *why = "action " + std::to_string(i + 1) + " " + reason;
      return false;
    }
  }
  for (ObjectId o : s.goalObjects()) {
    if (std::find(s.removed.begin(), s.removed.end(), o) == s.removed.end()) {
      if (why) *why = "goal object " + s.objects[static_cast<size_t>(o)].name + " is not removed";
      return false;
    }
  }
  return true;
}

}  // namespace tableclear::symbolic
