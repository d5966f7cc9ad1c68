// Tests of rollout/rollout: episode logic of Section III-A on batches run in lockstep.
#include <algorithm>
#include <bit>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "core/rng.hpp"
#include "plant/cart_pole.hpp"
#include "plant/cart_pole_config.hpp"
#include "registry/registry.hpp"
#include "registry/run_config.hpp"
#include "rollout/rollout.hpp"

using pgbench::CartPole;
using pgbench::CartPoleConfig;
using pgbench::CartPoleState;
using pgbench::EpisodeSpec;
using pgbench::Region;
using pgbench::StartConfig;
using pgbench::State;
using pgbench::Trajectory;
using Vec4 = Eigen::Matrix<double, 4, 1>;

namespace {

const Vec4 kStabilising(30.61, 7.77, 0.45, 1.72);
// the cart-pole's state components: a recorded trajectory holds (length + 1) x kDim doubles
constexpr std::size_t kDim = 4;

// The cart-pole state stored at x[0 .. 4).
CartPoleState cp(const double* x) { return {x[0], x[1], x[2], x[3]}; }
Vec4 to_vec(const State& x) { return Vec4(x[0], x[1], x[2], x[3]); }
double mean_action(const Vec4& gains, const double* x) { return pgbench::policy_mean(gains.data(), x, kDim); }

EpisodeSpec spec(const Vec4& gains, const State& start, double sigma = 0.0, std::uint64_t policy_seed = 0,
                 std::uint64_t plant_seed = 0) {
  EpisodeSpec e;
  e.gains = gains;
  e.start = start;
  e.sigma = sigma;
  e.policy_seed = policy_seed;
  e.plant_seed = plant_seed;
  return e;
}

Trajectory run_one(const pgbench::Plant& plant, const EpisodeSpec& e, int steps, bool record = true) {
  std::vector<Trajectory> out;
  rollout(plant, std::span<const EpisodeSpec>(&e, 1), steps, record, out);
  REQUIRE(out.size() == 1);
  return out[0];
}

double sum(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return s;
}

// Checks the invariants every recorded trajectory satisfies.
void check_consistent(const CartPole& plant, const EpisodeSpec& e, const Trajectory& tr, int steps) {
  const auto len = static_cast<std::size_t>(tr.length);
  REQUIRE(tr.state_dim == kDim);
  REQUIRE(tr.action_dim == 1);
  REQUIRE(tr.states.size() == (len + 1) * kDim);
  REQUIRE(tr.actions.size() == len);
  REQUIRE(tr.forces.size() == len);
  REQUIRE(tr.rewards.size() == len);
  CHECK(State(tr.state(0), tr.state(0) + kDim) == e.start);
  CHECK(tr.ret == sum(tr.rewards));
  for (std::size_t t = 0; t < len; ++t) {
    const Region region = plant.judge(cp(tr.state(t + 1)));
    CHECK(tr.rewards[t] == pgbench::step_reward(region, static_cast<int>(t), steps));
    CHECK(tr.forces[t] == plant.applied_force(tr.actions[t]));
    // only the last state may be failed
    if (t + 1 < len) CHECK(region != Region::kFailed);
  }
  CHECK(tr.failed == (plant.judge(cp(tr.state(len))) == Region::kFailed));
  CHECK(tr.length == (tr.failed ? tr.length : steps));
}

}  // namespace

TEST_CASE("rollout: a stabilising controller runs the full episode into the target", "[rollout]") {
  const CartPoleConfig p;
  const CartPole plant{p};
  const EpisodeSpec e = spec(kStabilising, State{0.1, 0.0, 0.3, 0.0});
  const int steps = 500;
  const Trajectory tr = run_one(plant, e, steps);
  check_consistent(plant, e, tr, steps);
  CHECK_FALSE(tr.failed);
  CHECK(tr.length == steps);
  CHECK(tr.states.size() == (static_cast<std::size_t>(tr.length) + 1) * kDim);
  CHECK(plant.judge(cp(tr.state(static_cast<std::size_t>(tr.length)))) == Region::kTarget);
  CHECK(tr.rewards.back() == 0.0);
  // the cost is the number of steps spent outside the target: between 1 and N - 1
  CHECK(tr.ret < -1.0);
  CHECK(tr.ret > -static_cast<double>(steps));
  CHECK(tr.ret == std::floor(tr.ret));
  // the deterministic policy applies exactly its mean, and the plant follows the RK4 model
  for (std::size_t t = 0; t < 5; ++t) {
    CHECK(tr.actions[t] == mean_action(kStabilising, tr.state(t)));
    // the batched kernel agrees with the scalar reference to a few ulp (tests/test_batch_kernel.cpp)
    const CartPoleState ref = pgbench::cart_pole_interval(p, cp(tr.state(t)), tr.forces[t]);
    for (std::size_t k = 0; k < 4; ++k) CHECK(tr.state(t + 1)[k] == Approx(ref[k]).margin(1e-14));
  }
}

TEST_CASE("rollout: a failing episode stops with the failure penalty", "[rollout]") {
  const CartPole plant{CartPoleConfig{}};
  const EpisodeSpec e = spec(Vec4::Zero(), State{0.6, 0.0, 0.0, 0.0});
  const int steps = 200;
  const Trajectory tr = run_one(plant, e, steps);
  check_consistent(plant, e, tr, steps);
  CHECK(tr.failed);
  REQUIRE(tr.length > 1);
  CHECK(tr.length < steps);
  const int t_fail = tr.length - 1;
  CHECK(std::abs(tr.state(static_cast<std::size_t>(tr.length))[0]) > 0.7);
  CHECK(std::abs(tr.state(static_cast<std::size_t>(tr.length) - 1)[0]) <= 0.7);
  CHECK(tr.rewards.back() == -2.0 * (steps - t_fail));
  // every earlier step is outside the target (|angle| >= 0.6) and costs -1
  CHECK(tr.ret == -static_cast<double>(t_fail) - 2.0 * (steps - t_fail));
  // the unrecorded fast path agrees
  const Trajectory fast = run_one(plant, e, steps, false);
  CHECK(fast.failed);
  CHECK(fast.length == tr.length);
  CHECK(fast.ret == tr.ret);
}

TEST_CASE("rollout: a failure on the first step costs -2N", "[rollout]") {
  const CartPole plant{CartPoleConfig{}};
  // fast enough to leave [-0.7, 0.7] within one 0.02 s interval
  const EpisodeSpec e = spec(Vec4::Zero(), State{0.69, 5.0, 0.0, 0.0});
  const int steps = 300;
  const Trajectory tr = run_one(plant, e, steps);
  CHECK(tr.failed);
  CHECK(tr.length == 1);
  CHECK(tr.ret == -600.0);
  CHECK(tr.states.size() == 2 * kDim);
}

TEST_CASE("rollout: rewards are judged on the state after each step, not the start", "[rollout]") {
  const CartPole plant{CartPoleConfig{}};
  const int steps = 3;
  // start inside the target, moving out of it within one interval
  {
    const EpisodeSpec e = spec(Vec4::Zero(), State{0.04, 2.0, 0.0, 0.0});
    REQUIRE(plant.judge(cp(e.start.data())) == Region::kTarget);
    const Trajectory tr = run_one(plant, e, steps);
    check_consistent(plant, e, tr, steps);
    REQUIRE(plant.judge(cp(tr.state(1))) == Region::kOther);
    CHECK(tr.rewards[0] == -1.0);
  }
  // start outside the target, moving into it within one interval
  {
    const EpisodeSpec e = spec(Vec4::Zero(), State{0.06, -2.0, 0.0, 0.0});
    REQUIRE(plant.judge(cp(e.start.data())) == Region::kOther);
    const Trajectory tr = run_one(plant, e, steps);
    check_consistent(plant, e, tr, steps);
    REQUIRE(plant.judge(cp(tr.state(1))) == Region::kTarget);
    CHECK(tr.rewards[0] == 0.0);
  }
  // a start at rest on the equilibrium stays in the target: cost 0
  {
    const Trajectory tr = run_one(plant, spec(Vec4::Zero(), State(kDim, 0.0)), 50);
    CHECK(tr.ret == 0.0);
    CHECK(tr.length == 50);
    CHECK_FALSE(tr.failed);
  }
}

TEST_CASE("rollout: record=false gives the same results as record=true", "[rollout]") {
  CartPoleConfig p;
  p.noise_level = 0.05;
  const CartPole plant{p};
  std::vector<EpisodeSpec> specs{
      spec(kStabilising, State{0.1, 0.0, 0.3, 0.0}, 1.0, 3, 4),
      spec(Vec4::Zero(), State{0.5, 0.0, 0.0, 0.0}, 1.0, 5, 6),
      spec(Vec4(20.0, 5.0, 0.2, 1.0), State{-0.15, 0.0, -0.4, 0.0}, 0.5, 7, 8),
  };
  std::vector<Trajectory> with, without;
  rollout(plant, specs, 200, true, with);
  rollout(plant, specs, 200, false, without);
  REQUIRE(with.size() == specs.size());
  REQUIRE(without.size() == specs.size());
  for (std::size_t i = 0; i < specs.size(); ++i) {
    INFO("episode " << i);
    CHECK(with[i].ret == without[i].ret);
    CHECK(with[i].length == without[i].length);
    CHECK(with[i].failed == without[i].failed);
    CHECK(without[i].states.empty());
    CHECK(without[i].actions.empty());
    CHECK(without[i].forces.empty());
    CHECK(without[i].rewards.empty());
  }
  // the zero controller from 0.5 fails, so both paths saw an early stop
  CHECK(with[1].failed);
}

TEST_CASE("rollout: recorded arrays end at the episode's length, and every step is counted", "[rollout]") {
  const CartPole plant{CartPoleConfig{}};
  std::vector<EpisodeSpec> specs{
      spec(kStabilising, State{0.1, 0.0, 0.3, 0.0}, 1.0, 3, 4),
      spec(Vec4::Zero(), State{0.5, 0.0, 0.0, 0.0}, 1.0, 5, 6),  // fails early
      spec(Vec4(20.0, 5.0, 0.2, 1.0), State{-0.15, 0.0, -0.4, 0.0}, 0.5, 7, 8),
  };
  for (const bool record : {true, false}) {
    INFO("record " << record);
    std::vector<Trajectory> out;
    const std::uint64_t before = pgbench::plant_steps_taken();
    rollout(plant, specs, 200, record, out);
    std::uint64_t sum = 0;
    for (const Trajectory& tr : out) {
      sum += static_cast<std::uint64_t>(tr.length);
      if (!record) continue;
      const auto len = static_cast<std::size_t>(tr.length);
      CHECK(tr.states.size() == (len + 1) * kDim);
      CHECK(tr.actions.size() == len);
      CHECK(tr.forces.size() == len);
      CHECK(tr.rewards.size() == len);
      if (tr.failed)  // the failure penalty -2 (N - t) of the last step, t = length - 1
        CHECK(tr.rewards.back() == -2.0 * (200 - (tr.length - 1)));
      else
        CHECK((tr.rewards.back() == 0.0 || tr.rewards.back() == -1.0));
    }
    CHECK(out[1].failed);
    CHECK(out[1].length < 200);
    CHECK(pgbench::plant_steps_taken() - before == sum);
  }
}

TEST_CASE("rollout: episodes of a batch are independent of each other", "[rollout]") {
  CartPoleConfig p;
  p.noise_level = 0.01;
  const CartPole plant{p};
  const int steps = 300;
  std::vector<EpisodeSpec> specs;
  pgbench::Rng r(2007);
  for (std::uint64_t i = 0; i < 12; ++i) {
    // braced lists fix the order of the draws (function arguments would not)
    const State k{r.uniform(0.0, 40.0), r.uniform(0.0, 10.0), r.uniform(0.0, 3.0), r.uniform(0.0, 6.0)};
    const Vec4 g = to_vec(k);
    const State x{r.uniform(-0.2, 0.2), 0.0, r.uniform(-0.5, 0.5), 0.0};
    specs.push_back(spec(g, x, i % 3 == 0 ? 0.0 : 0.5 * static_cast<double>(i % 3), 100 + i, 200 + i));
  }
  specs.push_back(spec(Vec4::Zero(), State{0.6, 0.0, 0.0, 0.0}, 1.0, 1, 2));   // fails early
  specs.push_back(spec(kStabilising, State{0.1, 0.0, 0.3, 0.0}, 0.0, 3, 4));   // runs on
  specs.push_back(spec(kStabilising, State{-0.1, 0.0, 0.2, 0.0}, 0.3, 5, 6));  // runs on

  std::vector<Trajectory> batch;
  rollout(plant, specs, steps, true, batch);
  REQUIRE(batch.size() == specs.size());
  int failed = 0, full = 0;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    INFO("episode " << i);
    const Trajectory alone = run_one(plant, specs[i], steps);
    check_consistent(plant, specs[i], batch[i], steps);
    CHECK(batch[i].ret == alone.ret);
    CHECK(batch[i].length == alone.length);
    CHECK(batch[i].failed == alone.failed);
    CHECK(batch[i].states == alone.states);
    CHECK(batch[i].actions == alone.actions);
    CHECK(batch[i].rewards == alone.rewards);
    failed += batch[i].failed ? 1 : 0;
    full += batch[i].length == steps ? 1 : 0;
  }
  INFO(failed << " of " << specs.size() << " failed, " << full << " ran all steps");
  // the batch really mixes episodes that stop early with ones that run on
  CHECK(failed >= 1);
  CHECK(full >= 1);

  // the order of the batch does not matter either
  std::vector<EpisodeSpec> reversed(specs.rbegin(), specs.rend());
  std::vector<Trajectory> rev;
  rollout(plant, reversed, steps, false, rev);
  for (std::size_t i = 0; i < specs.size(); ++i) {
    CHECK(rev[specs.size() - 1 - i].ret == batch[i].ret);
    CHECK(rev[specs.size() - 1 - i].length == batch[i].length);
  }
  // and an output vector that held an earlier result is overwritten, not appended to
  rollout(plant, specs, steps, true, rev);
  for (std::size_t i = 0; i < specs.size(); ++i) {
    CHECK(rev[i].ret == batch[i].ret);
    CHECK(rev[i].states.size() == batch[i].states.size());
  }
}

TEST_CASE("rollout: sampled actions explore around the mean and forces are clipped", "[rollout]") {
  const CartPole plant{CartPoleConfig{}};
  const double sigma = 20.0;
  const EpisodeSpec e = spec(kStabilising, State{0.0, 0.0, 0.0, 0.0}, sigma, 4242, 0);
  const int steps = 40;
  const Trajectory tr = run_one(plant, e, steps);
  check_consistent(plant, e, tr, steps);
  REQUIRE(tr.length > 5);
  // the exploration noise is sigma times the policy stream's normals
  pgbench::Rng explore(4242);
  int clipped = 0;
  double max_force = 0.0;
  for (std::size_t t = 0; t < static_cast<std::size_t>(tr.length); ++t) {
    const double mean = mean_action(kStabilising, tr.state(t));
    CHECK(tr.actions[t] != mean);
    CHECK(tr.actions[t] - mean == Approx(sigma * explore.normal()).margin(1e-9));
    max_force = std::max(max_force, std::abs(tr.forces[t]));
    if (std::abs(tr.actions[t]) > 10.0) {
      ++clipped;
      CHECK(std::abs(tr.forces[t]) == 10.0);
      CHECK(std::signbit(tr.forces[t]) == std::signbit(tr.actions[t]));
    } else {
      CHECK(tr.forces[t] == tr.actions[t]);
    }
  }
  CHECK(clipped > 0);
  CHECK(max_force == 10.0);

  // a different policy seed explores differently; the same seed repeats the episode
  const Trajectory again = run_one(plant, e, steps);
  CHECK(again.actions == tr.actions);
  EpisodeSpec e2 = e;
  e2.policy_seed = 4243;
  const Trajectory other = run_one(plant, e2, steps);
  CHECK(other.actions[0] != tr.actions[0]);
}

TEST_CASE("rollout: zero steps and an empty batch", "[rollout]") {
  const CartPole plant{CartPoleConfig{}};
  std::vector<Trajectory> out(3);
  rollout(plant, std::span<const EpisodeSpec>(), 100, true, out);
  CHECK(out.empty());
  const EpisodeSpec e = spec(kStabilising, State{0.1, 0.0, 0.0, 0.0});
  const Trajectory tr = run_one(plant, e, 0);
  CHECK(tr.length == 0);
  CHECK(tr.ret == 0.0);
  CHECK_FALSE(tr.failed);
  CHECK(tr.states.size() == 1 * kDim);
}

namespace {
// The cart-pole without its fused pass: the rollout then takes the per-pass path (the policy,
// then step_lanes), the reference the fused path must reproduce bit for bit.
class Unfused final : public pgbench::Plant {
 public:
  explicit Unfused(const CartPole& p) : p_(p) {}
  const pgbench::PlantSpec& spec() const override { return p_.spec(); }
  bool noisy() const override { return p_.noisy(); }
  void draw_start(pgbench::Rng& rng, double* x) const override { p_.draw_start(rng, x); }
  std::size_t step_lanes(pgbench::BatchState& s, std::size_t n, const double* u, pgbench::RngLanes* noise, int t,
                         int steps, const pgbench::StepOutput& out) const override {
    return p_.step_lanes(s, n, u, noise, t, steps, out);
  }
  void interval(const double* x, const double* f, double* next) const override { p_.interval(x, f, next); }
  double worst_return(int steps) const override { return p_.worst_return(steps); }
  std::vector<pgbench::Level> levels(int steps) const override { return p_.levels(steps); }

 private:
  const CartPole& p_;
};

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::bit_cast<std::uint64_t>(a[i]) != std::bit_cast<std::uint64_t>(b[i])) return false;
  return true;
}
}  // namespace

TEST_CASE("rollout: the fused block path gives bit for bit what the per-pass path gives", "[rollout]") {
  // 600 episodes: three blocks of 200 lanes (kMaxBlockLanes is 256). Stabilising, random and violent gains (an
  // unbounded force then throws the pole far past pi/4 and 2^19 rad within a step: every sin/cos tier), exploring and
  // deterministic lanes, affine lanes, episodes that fail at every step of the horizon, so that lanes leave their
  // blocks all the time.
  CartPoleConfig clipped, noisy, unbounded;
  noisy.noise_level = 0.05;
  unbounded.clip_force = false;
  for (const CartPoleConfig& cfg : {clipped, noisy, unbounded}) {
    const CartPole fused(cfg);
    const Unfused reference(fused);
    REQUIRE(fused.steps_linear());
    REQUIRE_FALSE(reference.steps_linear());
    STATIC_REQUIRE(pgbench::kMaxBlockLanes == 256);  // so that 600 lanes make three blocks
    pgbench::Rng rng(77);
    for (const bool explore : {false, true})
      for (const bool affine : {false, true}) {
        std::vector<EpisodeSpec> specs(600);
        for (std::size_t i = 0; i < specs.size(); ++i) {
          EpisodeSpec& e = specs[i];
          e.gains = kStabilising;
          if (i % 3 == 1)
            for (int k = 0; k < 4; ++k) e.gains[k] = rng.uniform(-40.0, 40.0);
          if (i % 10 == 2) e.gains *= 1.0e4;
          e.start = State{rng.uniform(-0.2, 0.2), 0.0, rng.uniform(-0.5, 0.5), 0.0};
          e.sigma = explore && i % 4 != 0 ? rng.uniform(0.1, 3.0) : 0.0;
          if (affine && i % 2 == 0) e.offset = Vec4(rng.uniform(-2.0, 2.0), 0, 0, 0).head(1);
          e.policy_seed = 1000 + i;
          e.plant_seed = 5000 + i;
        }
        for (const bool record : {false, true}) {
          CAPTURE(cfg.noise_level, cfg.clip_force, explore, affine, record);
          std::vector<Trajectory> a, b;
          pgbench::rollout(fused, specs, 200, record, a);
          pgbench::rollout(reference, specs, 200, record, b);
          REQUIRE(a.size() == b.size());
          int differ = 0, failed = 0;
          for (std::size_t i = 0; i < a.size(); ++i) {
            failed += a[i].failed ? 1 : 0;
            const bool same = a[i].length == b[i].length && a[i].failed == b[i].failed &&
                              std::bit_cast<std::uint64_t>(a[i].ret) == std::bit_cast<std::uint64_t>(b[i].ret) &&
                              same_bits(a[i].states, b[i].states) && same_bits(a[i].actions, b[i].actions) &&
                              same_bits(a[i].forces, b[i].forces) && same_bits(a[i].rewards, b[i].rewards);
            differ += same ? 0 : 1;
          }
          CHECK(differ == 0);
          CHECK(failed > 20);   // lanes left their blocks
          CHECK(failed < 600);  // and others ran the whole horizon
        }
      }
  }
}

TEST_CASE("rollout: on the engine's own policy path, blocks and packing change no bit of a multi-action noisy plant",
          "[rollout]") {
  // The LQR of Dean et al. (3 states, 3 inputs, process noise W = I): no fused pass, so the engine computes
  // u = K x (+ u_0) (+ sigma eps) itself and the plant steps given it. 600 episodes make three blocks; violent gains
  // diverge within a few steps, so lanes leave their blocks all the time.
  pgbench::Config cfg = pgbench::load_config("", {"plant.name=lqr"});
  pgbench::resolve(cfg);
  const auto plant = pgbench::make_plant(cfg);
  REQUIRE(plant->noisy());
  REQUIRE_FALSE(plant->steps_linear());
  const std::size_t dim = 3, m = 3;
  const int steps = 60;
  pgbench::Rng rng(31);
  std::vector<EpisodeSpec> specs(600);
  for (std::size_t i = 0; i < specs.size(); ++i) {
    EpisodeSpec& e = specs[i];
    e.gains = pgbench::Vec::Zero(static_cast<Eigen::Index>(dim * m));
    for (Eigen::Index c = 0; c < e.gains.size(); ++c) e.gains[c] = rng.uniform(-0.5, 0.5);
    if (i % 7 == 3) e.gains *= 1.0e3;  // diverges
    e.start = State{rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)};
    e.sigma = i % 3 == 0 ? 0.0 : rng.uniform(0.1, 1.0);
    if (i % 2 == 1) e.offset = pgbench::Vec::Constant(static_cast<Eigen::Index>(m), rng.uniform(-0.3, 0.3));
    e.policy_seed = 700 + i;
    e.plant_seed = 9700 + i;
  }
  std::vector<Trajectory> batch;
  pgbench::rollout(*plant, specs, steps, true, batch);
  int differ = 0, ended = 0, policy_off = 0;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const Trajectory alone = run_one(*plant, specs[i], steps);
    const Trajectory& b = batch[i];
    differ += b.length == alone.length && b.failed == alone.failed &&
                      std::bit_cast<std::uint64_t>(b.ret) == std::bit_cast<std::uint64_t>(alone.ret) &&
                      same_bits(b.states, alone.states) && same_bits(b.actions, alone.actions) &&
                      same_bits(b.forces, alone.forces)
                  ? 0
                  : 1;
    ended += b.failed ? 1 : 0;
    // every action is the policy of the recorded state, summed as policy_mean, plus the offset, plus sigma times the
    // episode's exploration normals drawn action by action, step by step, from its own stream
    const EpisodeSpec& e = specs[i];
    pgbench::Rng explore(e.policy_seed);
    for (std::size_t t = 0; t < static_cast<std::size_t>(b.length); ++t)
      for (std::size_t a = 0; a < m; ++a) {
        double u = pgbench::policy_mean(e.gains.data() + a * dim, b.state(t), dim);
        if (e.offset.size() > 0) u = u + e.offset[static_cast<Eigen::Index>(a)];
        const double eps = e.sigma > 0.0 ? explore.normal() : 0.0;
        if (e.sigma > 0.0) u = u + e.sigma * eps;
        policy_off += std::bit_cast<std::uint64_t>(u) == std::bit_cast<std::uint64_t>(b.action(t)[a]) ? 0 : 1;
      }
  }
  CHECK(differ == 0);
  CHECK(policy_off == 0);
  CHECK(ended > 20);   // lanes left their blocks
  CHECK(ended < 600);  // and others ran the whole horizon
}
