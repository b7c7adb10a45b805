#include "runtime/noise_likelihood.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace slp {
namespace {

constexpr double variance_floor = 1e-12;  // keeps a noise-free channel's variances positive
constexpr int prior_held_cycles =
    3;  // the prior counts until this many cycles are held (10: +17 % start-up variance in study 1)

// The level's offset from the taught value is taken up only when the fitted one is well away from 0:
// m̂² / Var m̂ above a threshold. The test is asked again after every cycle, and a fixed threshold
// asked a hundred times finds an offset in pure noise far more often than once in a hundred runs.
// The threshold is therefore a time-uniform boundary, the normal-mixture one of Robbins (1970):
// with a mixing variance of the order of the data's, the boundary on z² grows as
// 2·ln(1/α) + ln(Var₁ / Var_n), and the variance of a fitted level falls as 1/n. So z² > 9 + ln n
// (9: the 0.3 % level of a single test, kept for the first cycle). The drift is not tested but
// averaged over (predict_over_drifts; docs/model.md, "The state filter").
constexpr double single_test = 9.0;
constexpr double level_test_growth = 1.0;

double sequential_threshold(double growth, int held) {
  return single_test + growth * std::log(static_cast<double>(std::max(held, 1)));
}
// The test's statistic m̂² / Var m̂ has Var from the estimated noises, not the true
// ones: it is Student's t² with the noises' degrees of freedom d, not χ²₁, and early, with few
// cycles (and the definitions' noises still in the estimates), a t² far out in its tail is taken
// for an offset in pure noise. So the statistic is first turned into the z² with the same tail
// probability, by the normal approximation of Student's t of Wallace (1959, "Bounds on normal
// approximations to Student's and the chi-square distributions"): z = (8d + 1) / (8d + 3) ·
// √(d ln(1 + t²/d)).
double normal_equivalent(double t_squared, double freedom) {
  const double d = std::max(freedom, 1.0);
  const double factor = (8.0 * d + 1.0) / (8.0 * d + 3.0);
  return factor * factor * d * std::log1p(t_squared / d);
}
// A rise of the reading noise (add): the likelihood-ratio statistic's threshold (χ²₁ above 25 has
// probability 6e-7; eight windows a cycle, one false change in about 200,000 cycles) and how many
// of the latest cycles are tested.
constexpr double change_threshold = 25.0;
constexpr int change_window = 8;

// Σ r² over a group's cycles, r = y − m − b·τ their means' residuals from the line (m at t̄, τ = t − t̄),
// from the group's moments.
// The same from the group's sums in times centred on t̄ (Στ, Στ², Στy), which the EM computes once an
// update: one expression, so that both give the same numbers to the last bit.
double centred_residual_squares(const NoiseLikelihood::Moments& m, double tau, double tau_tau, double tau_y,
                                double level, double drift) {
  return std::max(m.yy - 2.0 * level * m.y - 2.0 * drift * tau_y + level * level * m.n +
                      2.0 * level * drift * tau + drift * drift * tau_tau,
                  0.0);
}
double residual_squares(const NoiseLikelihood::Moments& m, double t_bar, double level, double drift) {
  const double tau = m.t - m.n * t_bar;
  const double tau_tau = m.tt - 2.0 * t_bar * m.t + m.n * t_bar * t_bar;
  const double tau_y = m.ty - t_bar * m.y;
  return centred_residual_squares(m, tau, tau_tau, tau_y, level, drift);
}

// Two doubles side by side (GCC's and Clang's vector extension; SSE2's packed doubles), for the loops
// over the units whose time is their divisions: two units' quotients in one instruction. A packed
// division rounds lane by lane as the scalar one does, so the numbers are the scalar code's to the
// last bit; the sums stay in the units' order.
using Lanes = double __attribute__((vector_size(16)));
Lanes floored(Lanes x, double floor) { return Lanes{std::max(x[0], floor), std::max(x[1], floor)}; }

}  // namespace

NoiseLikelihood::NoiseLikelihood(const ChannelNoise& prior, int window, double prior_cycles)
    : prior_(prior),
      estimate_(prior),
      prior_cycles_(prior_cycles),
      ring_(static_cast<std::size_t>(std::max(window, 1))) {
  units_.reserve(std::max(ring_.size(), static_cast<std::size_t>(group_slots)));  // gather() never allocates
  em_terms_.resize(units_.capacity());
  groups_.resize(group_slots);
}

NoiseLikelihood::Group* NoiseLikelihood::group_of(int side, int readings) {
  const std::size_t slots = groups_.size();
  std::size_t i = static_cast<std::size_t>(readings * 2 + side) % slots;
  for (std::size_t probe = 0; probe < slots; ++probe, i = (i + 1) % slots) {
    Group& g = groups_[i];
    if (g.side == side && g.readings == readings) return &g;
    if (g.side < 0) {
      g.side = side, g.readings = readings;
      return &g;
    }
  }
  return nullptr;  // every slot taken by another group
}

bool NoiseLikelihood::account(const CycleSummary& c, double sign) {
  gathered_ = false;
  const bool groupable = c.readings >= 1 && !c.reading_noise;
  Group* g = groupable ? group_of(c.cycle < change_ ? 0 : 1, c.readings) : nullptr;
  if (!g) {
    ungrouped_ += sign > 0.0 ? 1 : -1;
    return !groupable;
  }
  Moments& m = g->m;
  const double t = c.cycle - t_origin_;
  const double y = c.location - y_origin_;
  m.n += sign, m.t += sign * t, m.tt += sign * t * t;
  m.y += sign * y, m.ty += sign * t * y, m.yy += sign * y * y, m.within += sign * c.within;
  return true;
}

void NoiseLikelihood::rebuild_moments() {
  for (Group& g : groups_) g = Group{};
  ungrouped_ = 0;
  since_rebuild_ = 0;
  gathered_ = false;
  if (held_ == 0) return;
  t_origin_ = held(0).cycle;
  y_origin_ = held(0).location;
  for (int i = 0; i < held_; ++i) account(held(i), 1.0);
}

void NoiseLikelihood::add(const CycleSummary& cycle, bool detect) {
  const int size = static_cast<int>(ring_.size());
  if (held_ == size) account(ring_[static_cast<std::size_t>(next_)], -1.0);  // the oldest goes
  ring_[static_cast<std::size_t>(next_)] = cycle;
  next_ = (next_ + 1) % size;
  held_ = std::min(held_ + 1, size);
  if (held_ == 1 || ++since_rebuild_ >= size) {
    rebuild_moments();
  } else if (!account(cycle, 1.0) && std::any_of(groups_.begin(), groups_.end(), [](const Group& g) {
               return g.side >= 0 && g.m.n == 0.0;
             })) {
    // No slot for the cycle's group, but some hold groups whose cycles have all left the window (a
    // servo whose number of readings varies widely meets more than group_slots numbers in a
    // window): rebuilt without them, rather than every cycle summed one by one (ten times the EM's
    // work, engine_bench) until the next rebuild.
    rebuild_moments();
  }
  if (!detect || held_ <= prior_held_cycles) return;  // while the prior counts, v is not yet the data's
  // The reading noise below which a rise does not matter to the gain: a thousandth of U.
  const double current = std::max({estimate_.reading, 1e-3 * estimate_.part_scatter, 1e-9});
  double squares = 0.0, freedom = 0.0, best = change_threshold, from = 0.0, found = 0.0;
  for (int back = 1; back <= std::min(change_window, held_ - 1); ++back) {
    const CycleSummary& c = held(held_ - back);
    if (c.cycle < change_) break;  // not before the last change
    squares += c.within;
    freedom += c.readings - 1;
    if (freedom < 1.0) continue;
    const double r = squares / freedom / current;
    if (r <= 1.0) continue;  // only a rise
    const double statistic = freedom * (r - 1.0 - std::log(r));
    if (statistic > best) best = statistic, from = c.cycle, found = squares / freedom;
  }
  if (found > 0.0) {
    earlier_ = estimate_.reading;
    change_ = from;
    estimate_.reading = found;
    rebuild_moments();  // the cycles change sides
  }
}

NoiseLikelihood::Snapshot NoiseLikelihood::snapshot() const {
  Snapshot s;
  s.prior = prior_, s.estimate = estimate_, s.prior_cycles = prior_cycles_;
  s.window = static_cast<int>(ring_.size());
  for (int i = 0; i < held_; ++i) s.cycles.push_back(held(i));
  s.level = level_, s.drift = drift_, s.change = change_, s.earlier = earlier_;
  s.t_origin = t_origin_, s.y_origin = y_origin_;
  s.ungrouped = ungrouped_, s.since_rebuild = since_rebuild_;
  for (std::size_t slot = 0; slot < groups_.size(); ++slot) {
    const Group& g = groups_[slot];
    if (g.side >= 0) s.groups.push_back({static_cast<int>(slot), g.side, g.readings, g.m});
  }
  return s;
}

NoiseLikelihood NoiseLikelihood::restore(const Snapshot& s) {
  const auto fail = [](const std::string& why) { throw std::invalid_argument(why); };
  if (s.window < 1 || s.window > max_window) {
    fail("a window of " + std::to_string(s.window) + " cycles, not 1 to " + std::to_string(max_window));
  }
  if (s.cycles.size() > static_cast<std::size_t>(s.window)) {
    fail(std::to_string(s.cycles.size()) + " cycles held, more than the window of " +
         std::to_string(s.window));
  }
  const int held = static_cast<int>(s.cycles.size());
  for (const CycleSummary& c : s.cycles) {
    if (c.readings < 1) fail("a held cycle with no readings");
  }
  if (s.ungrouped < 0 || s.ungrouped > held) fail("more ungrouped cycles than are held");
  if (s.since_rebuild < 0 || s.since_rebuild >= s.window)
    fail("a count since the moments' rebuild beyond the window");
  NoiseLikelihood likelihood(s.prior, s.window, s.prior_cycles);
  likelihood.estimate_ = s.estimate;
  for (int i = 0; i < held; ++i)
    likelihood.ring_[static_cast<std::size_t>(i)] = s.cycles[static_cast<std::size_t>(i)];
  likelihood.held_ = held;
  likelihood.next_ = held % s.window;
  likelihood.level_ = s.level, likelihood.drift_ = s.drift;
  likelihood.change_ = s.change, likelihood.earlier_ = s.earlier;
  likelihood.t_origin_ = s.t_origin, likelihood.y_origin_ = s.y_origin;
  likelihood.ungrouped_ = s.ungrouped, likelihood.since_rebuild_ = s.since_rebuild;
  for (const Snapshot::GroupMoments& g : s.groups) {
    if (g.slot < 0 || g.slot >= group_slots)
      fail("a group in slot " + std::to_string(g.slot) + ", not 0 to 127");
    if (g.side != 0 && g.side != 1) fail("a group on side " + std::to_string(g.side) + ", not 0 or 1");
    if (g.readings < 1) fail("a group of cycles with no readings");
    Group& slot = likelihood.groups_[static_cast<std::size_t>(g.slot)];
    if (slot.side >= 0) fail("two groups in slot " + std::to_string(g.slot));
    slot.side = g.side, slot.readings = g.readings, slot.m = g.m;
  }
  likelihood.gathered_ = false;
  return likelihood;
}

const CycleSummary& NoiseLikelihood::held(int i) const {
  const int size = static_cast<int>(ring_.size());
  const int oldest = held_ < size ? 0 : next_;
  return ring_[static_cast<std::size_t>((oldest + i) % size)];
}

void NoiseLikelihood::gather() const {
  // The groups' moments; or, while some held cycle does not fit a group, each cycle as a group of
  // one (the same formulas, the same numbers to rounding). Once per change of the held cycles.
  if (gathered_) return;
  gathered_ = true;
  units_.clear();
  if (grouped()) {
    for (const Group& g : groups_) {
      if (g.side >= 0 && g.m.n > 0.0) units_.push_back({g.side, g.readings, false, 0.0, g.m});
    }
    return;
  }
  for (int i = 0; i < held_; ++i) {
    const CycleSummary& c = held(i);
    const double t = c.cycle - t_origin_;
    const double y = c.location - y_origin_;
    units_.push_back({c.cycle < change_ ? 0 : 1, c.readings, c.reading_noise.has_value(),
                      c.reading_noise.value_or(0.0), Moments{1.0, t, t * t, y, t * y, y * y, c.within}});
  }
}

// The EM of update, a step a method (docs/model.md, "Estimating the noises"): the held cycles' units,
// their mean cycle t̄ and the prior's weight are fixed for one update. A point is (U, v, v before the
// change, the line's level at t̄ and its drift), one EM step maps it to the next.
class NoiseLikelihood::Em {
 public:
  struct Point {
    double U, v, v_earlier, level, drift;
  };

  Em(const NoiseLikelihood& likelihood, double t_bar)
      : l_(likelihood),
        t_bar_(t_bar),
        // The prior steadies the first cycles only: along the ridge U + v/N = const the likelihood
        // is flat where U is small, and a prior kept for ever would pull the estimates along it.
        prior_(likelihood.held_ < prior_held_cycles ? likelihood.prior_cycles_ : 0.0),
        terms_(likelihood.em_terms_.data()),
        count_(likelihood.units_.size()) {
    // What does not depend on the point, once an update rather than twice a step (the same
    // expressions, so the same numbers): the units' sums in centred times, and the line's
    // normal equations' sums that are weighted by N alone.
    for (std::size_t i = 0; i < count_; ++i) {
      const Unit& u = l_.units_[i];
      const Moments& m = u.m;
      Term& k = terms_[i];
      k.N = u.readings;
      k.tau = m.t - m.n * t_bar;
      k.tau_tau = m.tt - 2.0 * t_bar * m.t + m.n * t_bar * t_bar;
      k.tau_y = m.ty - t_bar * m.y;
      Sw_ += k.N * m.n, St_ += k.N * k.tau, Stt_ += k.N * k.tau_tau;
    }
  }

  Point step(const Point& from) const { return noises(from, line(from)); }

  // EM converges slowly where U is small against v/N (the likelihood's ridge U + v/N = const): the
  // rate is about 1 − (U / (U + v/N))², 0.97 a step for U = 1, v = 10, N = 2, and five warm-started
  // steps a cycle left U from 38 % to 100 % of the likelihood's maximum after 1000 cycles (40
  // seeds; 96 % on average). Each iteration is therefore one cycle of SQUAREM (Varadhan and Roland
  // 2008, "Simple and globally convergent methods for accelerating the convergence of any EM
  // algorithm", scheme S3): two EM steps, the squared extrapolation along their differences, and an
  // EM step from there; where the extrapolation leaves the parameter space, from the two steps'
  // point instead. Without the scheme's safeguard (a jump that lowers the likelihood is not
  // taken): measured, it cost a third of the engine's speed and the pure-noise claim
  // (docs/model.md, "EM that reaches the maximum").
  Point accelerated(Point point, int iterations) const {
    for (int iteration = 0; iteration < iterations; ++iteration) {
      const Point one = step(point);
      if (settled(point, one)) return one;
      const Point two = step(one);
      point = step(extrapolated(point, one, two));
    }
    return point;
  }

  // The log-likelihood of a point, up to a constant: each cycle's mean about the line, N(0, U + v/N),
  // and its squares within, v·χ²(N − 1).
  double log_likelihood(const Point& p) const {
    // A unit's v is one of the two sides' unless its own is known: their logarithms once, not a
    // unit each (the same numbers).
    const double v = std::max(p.v, variance_floor), v_earlier = std::max(p.v_earlier, variance_floor);
    const double log_v = std::log(v), log_v_earlier = std::log(v_earlier);
    double sum = 0.0;
    for (const Unit& u : l_.units_) {
      const Moments& m = u.m;
      const double N = u.readings;
      const double vk = u.known ? std::max(u.known_reading, variance_floor) : u.side == 0 ? v_earlier : v;
      const double rr = residual_squares(m, t_bar_, p.level, p.drift);
      const double mean_variance = p.U + vk / N;
      sum -= 0.5 * (m.n * std::log(mean_variance) + rr / mean_variance);
      if (N > 1.0) {
        const double log_vk = u.known ? std::log(vk) : u.side == 0 ? log_v_earlier : log_v;
        sum -= 0.5 * (m.n * (N - 1.0) * log_vk + m.within / vk);
      }
    }
    return sum;
  }

  // EM cannot leave U = 0 once it is there: near it each step multiplies U by about 1 + O(U), so a
  // run whose early cycles said "no part scatter" kept U at the floor for hundreds of cycles after
  // the cycles had said otherwise (5 % of 400 seeds of U = 1, v = 10 at 1000 cycles, the maximum
  // of the likelihood at 0.27 to 1.2). Where the warm start's U is far below the method of moments'
  // (the cycles' means' squares about the line less v/N, v from the squares within), update runs
  // EM from that too, and keeps the point of the higher likelihood.
  Point moments_start(const Point& from) const {
    double squares = 0.0, freedom = 0.0, scatter = 0.0, cycles_held = 0.0;
    for (const Unit& u : l_.units_) {
      if (!u.known && u.side == 1) squares += u.m.within, freedom += u.m.n * (u.readings - 1.0);
    }
    Point p = from;
    if (!(freedom > 0.0)) return p;  // no squares within: nothing new (and no restart)
    p.v = std::max(squares / freedom, variance_floor);
    for (const Unit& u : l_.units_) {
      const Moments& m = u.m;
      const double vk = reading_variance(u, p.v, p.v_earlier);
      const double rr = residual_squares(m, t_bar_, p.level, p.drift);
      scatter += rr - m.n * vk / u.readings, cycles_held += m.n;
    }
    p.U = std::max(scatter / std::max(cycles_held - 2.0, 1.0), variance_floor);
    return p;
  }

 private:
  struct Line {
    double level, drift;
  };

  // E-step: the posterior of each cycle's deviation w_k given its mean reading (its mean
  // c·r_k, c = U N / (v + N U), r_k the reading's residual from the line), then the line (m, b)
  // by least squares on the readings less that deviation, weighted by N_k (the M-step for the
  // fixed effect). Sums over a group's cycles come from its moments.
  Line line(const Point& from) const {
    // Locals, not members read through `from` and `this`: the loops are the engine's hot path.
    const double U = from.U, v = from.v, v_earlier = from.v_earlier, level = from.level, drift = from.drift;
    const double Sw = Sw_, St = St_, Stt = Stt_;
    double Sz = 0.0, Stz = 0.0;
    for (std::size_t i = 0; i < count_; ++i) {
      const Unit& u = l_.units_[i];
      const Moments& m = u.m;
      Term& k = terms_[i];
      const double N = k.N;
      const double vk = reading_variance(u, v, v_earlier);
      // The deviation's posterior factor and variance, kept for noises() from the same point.
      const double spread_of_mean = vk + N * U;
      const double c = U * N / spread_of_mean;
      k.c = c, k.w_variance = U * vk / spread_of_mean;
      const double tau = k.tau, tau_tau = k.tau_tau, tau_y = k.tau_y;
      const double r = m.y - level * m.n - drift * tau;
      const double tau_r = tau_y - level * tau - drift * tau_tau;
      Sz += N * (m.y - c * r), Stz += N * (tau_y - c * tau_r);
    }
    const double spread = Stt - St * St / Sw;
    const double next = l_.held_ >= 3 && spread > 1e-9 * Sw ? (Stz - St * Sz / Sw) / spread : 0.0;
    return {(Sz - next * St) / Sw, next};
  }

  // M-step for the noises: U and v (each side of a change of v its own) from the expected
  // complete-data squares about the new line.
  // `from` is the point line() was last run from: its factors are in the terms.
  Point noises(const Point& from, Line line) const {
    const double v = from.v, v_earlier = from.v_earlier, level = line.level, drift = line.drift;
    double U_sum = prior_ * l_.prior_.part_scatter;
    double v_sum = prior_ * l_.prior_.reading;
    double readings = prior_;
    double v_earlier_sum = 0.0, earlier_readings = 0.0;
    for (std::size_t i = 0; i < count_; ++i) {
      const Unit& u = l_.units_[i];
      const Moments& m = u.m;
      const Term& k = terms_[i];
      const double N = k.N;
      const double c = k.c, w_variance = k.w_variance;
      const double rr = centred_residual_squares(m, k.tau, k.tau_tau, k.tau_y, level, drift);
      U_sum += c * c * rr + m.n * w_variance;
      const double squares = m.within + N * ((1.0 - c) * (1.0 - c) * rr + m.n * w_variance);
      if (u.side == 0) {
        v_earlier_sum += squares, earlier_readings += N * m.n;
      } else {
        v_sum += squares, readings += N * m.n;
      }
    }
    const double U_next = std::max(U_sum / (l_.held_ + prior_), variance_floor);
    const double v_next = readings > 0.0 ? std::max(v_sum / readings, variance_floor) : v;
    const double v_earlier_next =
        earlier_readings > 0.0 ? std::max(v_earlier_sum / earlier_readings, variance_floor) : v_earlier;
    return Point{U_next, v_next, v_earlier_next, level, drift};
  }

  static bool settled(const Point& a, const Point& b) {
    return std::abs(b.U - a.U) <= 1e-10 * a.U && std::abs(b.v - a.v) <= 1e-10 * a.v &&
           std::abs(b.v_earlier - a.v_earlier) <= 1e-10 * a.v_earlier;
  }

  // SQUAREM's jump from `point` along its two steps `one` and `two`, or `two` where the jump leaves
  // the parameter space.
  static Point extrapolated(const Point& point, const Point& one, const Point& two) {
    // The steps' differences in the variances, relative to their size.
    const double r[3] = {(one.U - point.U) / point.U, (one.v - point.v) / point.v,
                         (one.v_earlier - point.v_earlier) / point.v_earlier};
    const double w[3] = {(two.U - 2.0 * one.U + point.U) / point.U, (two.v - 2.0 * one.v + point.v) / point.v,
                         (two.v_earlier - 2.0 * one.v_earlier + point.v_earlier) / point.v_earlier};
    const double r_norm = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    const double w_norm = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    const double alpha = w_norm > 0.0 ? std::min(-r_norm / w_norm, -1.0) : -1.0;
    const auto extrapolate = [&](double p0, double p1, double p2) {
      return p0 - 2.0 * alpha * (p1 - p0) + alpha * alpha * (p2 - 2.0 * p1 + p0);
    };
    const Point jump{extrapolate(point.U, one.U, two.U), extrapolate(point.v, one.v, two.v),
                     extrapolate(point.v_earlier, one.v_earlier, two.v_earlier),
                     extrapolate(point.level, one.level, two.level),
                     extrapolate(point.drift, one.drift, two.drift)};
    const bool inside = std::isfinite(jump.U) && std::isfinite(jump.v) && std::isfinite(jump.v_earlier) &&
                        std::isfinite(jump.level) && std::isfinite(jump.drift) && jump.U >= variance_floor &&
                        jump.v >= variance_floor && jump.v_earlier >= variance_floor;
    return inside ? jump : two;
  }

  const NoiseLikelihood& l_;
  double t_bar_;
  double prior_;
  Term* terms_;  // the likelihood's em_terms_, a term a unit
  std::size_t count_;
  double Sw_ = 0.0, St_ = 0.0, Stt_ = 0.0;  // Σ N·n, Σ N·τ, Σ N·τ²
};

const ChannelNoise& NoiseLikelihood::update(int iterations) {
  if (held_ == 0) return estimate_;
  gather();
  const double U = std::max(estimate_.part_scatter, variance_floor);
  const double v = std::max(estimate_.reading, variance_floor);
  const double v_earlier = std::max(earlier_, variance_floor);
  // The cycle numbers centred (τ = t − t̄), so that the line's two parameters are nearly
  // uncorrelated; times and locations from the moments' origin.
  double cycles = 0.0, t_sum = 0.0;
  for (const Unit& u : units_) cycles += u.m.n, t_sum += u.m.t;
  const double t_bar = t_sum / cycles;
  // Start from the line the cycles give (weighted least squares, the drift diffuse from three
  // cycles): along the ridge where the level and the cycles' deviations trade off the likelihood
  // is flat, and EM started from a level far from the data (the taught value, before a constant
  // offset is found) stays there, taking the offset for part scatter.
  const Prediction line = predict(t_bar + t_origin_, {U, v}, 1.0 / variance_floor,
                                  held_ >= 3 ? std::numeric_limits<double>::infinity() : 0.0);
  const Em em(*this, t_bar);
  Em::Point point = em.accelerated({U, v, v_earlier, line.level - y_origin_, line.drift}, iterations);
  if (held_ >= prior_held_cycles) {
    // Not without squares within (one reading a cycle: moments_start returns the point itself): U
    // and v are not told apart there, and the choice between two points on the likelihood's flat
    // ridge would be rounding's.
    const Em::Point moments = em.moments_start(point);
    if (point.U < 0.1 * moments.U) {
      const Em::Point other = em.accelerated(moments, iterations);
      if (em.log_likelihood(other) > em.log_likelihood(point)) point = other;
    }
  }
  level_ = point.level + y_origin_;  // the level at t̄
  drift_ = point.drift;
  estimate_ = {point.U, point.v};
  earlier_ = point.v_earlier;
  scatter_variance_ = scatter_sampling_variance(held_ >= 3 ? 2 : 1);
  return estimate_;
}

double NoiseLikelihood::scatter_sampling_variance(int fitted) const {
  // The observed cycles' Fisher information of (U, v) in the one-way model: a cycle mean of
  // variance τ = U + v/N gives ½/τ² of U, ½/(N τ²) of U and v, ½/(N² τ²) of v, and its N − 1
  // squares within ½ (N − 1)/v² of v. The line's parameters take `fitted` cycles' worth (REML's
  // count), and a v known or before a change of v is taken as given.
  const double U = std::max(estimate_.part_scatter, variance_floor);
  const double v = std::max(estimate_.reading, variance_floor);
  const double v_earlier = std::max(earlier_, variance_floor);
  double cycles = 0.0, UU = 0.0, Uv = 0.0, vv = 0.0;
  // A unit's terms: weight = ½ n / τ², weight / N, weight / N² and ½ n (N − 1) / v², summed in the
  // units' order; their divisions two units at a time.
  const auto add = [&](const Unit& u, double weight, double by_N, double by_NN, double within) {
    cycles += u.m.n;
    UU += weight;
    if (u.known || u.side != 1) return;  // v given: no information of it
    Uv += by_N;
    vv += by_NN + within;
  };
  const std::size_t count = units_.size();
  std::size_t i = 0;
  for (; i + 1 < count; i += 2) {
    const Unit& a = units_[i];
    const Unit& b = units_[i + 1];
    const Lanes N{static_cast<double>(a.readings), static_cast<double>(b.readings)};
    const Lanes n{a.m.n, b.m.n};
    const Lanes vk{reading_variance(a, v, v_earlier), reading_variance(b, v, v_earlier)};
    const Lanes tau = Lanes{U, U} + vk / N;
    const Lanes weight = Lanes{0.5, 0.5} * n / (tau * tau);
    const Lanes by_N = weight / N, by_NN = weight / (N * N);
    const Lanes within = Lanes{0.5, 0.5} * n * (N - Lanes{1.0, 1.0}) / Lanes{v * v, v * v};
    add(a, weight[0], by_N[0], by_NN[0], within[0]);
    add(b, weight[1], by_N[1], by_NN[1], within[1]);
  }
  if (i < count) {
    const Unit& u = units_[i];
    const double N = u.readings;
    const double tau = U + reading_variance(u, v, v_earlier) / N;
    const double weight = 0.5 * u.m.n / (tau * tau);
    add(u, weight, weight / N, weight / (N * N), 0.5 * u.m.n * (N - 1.0) / (v * v));
  }
  if (!(cycles > 0.0) || !(UU > 0.0)) return std::numeric_limits<double>::infinity();
  const double share = std::max(cycles - fitted, 1.0) / cycles;
  UU *= share, Uv *= share;
  const double det = UU * vv - Uv * Uv;
  // Without squares within (one reading a cycle) U and v are not told apart: U's information alone.
  if (!(det > 1e-9 * UU * vv)) return 1.0 / UU;
  return vv / det;
}

double NoiseLikelihood::scatter_posterior_mean() const {
  // The posterior mean of U under a flat prior on U ≥ 0 and the normal approximation of the
  // likelihood about Û: a normal truncated at 0, mean Û + s·φ(a)/Φ(a), a = Û/s (docs/model.md, "An
  // uncertainty that is true").
  const double U = estimate_.part_scatter;
  const double s = std::sqrt(scatter_variance_);
  if (!std::isfinite(s) || !(s > 0.0)) return U;
  const double a = U / s;
  if (a > 8.0) return U;  // φ(a)/Φ(a) below 1e-14
  constexpr double inverse_sqrt_2pi = 0.3989422804014327;
  const double density = inverse_sqrt_2pi * std::exp(-0.5 * a * a);
  const double below = 0.5 * std::erfc(-a / std::sqrt(2.0));
  return U + s * density / below;
}

NoiseLikelihood::Prediction NoiseLikelihood::predict(double next, const ChannelNoise& noise,
                                                     double level_prior, double drift_prior) const {
  return solve(fit_sums(next, noise), next, level_prior, drift_prior);
}

NoiseLikelihood::FitSums NoiseLikelihood::fit_sums(double next, const ChannelNoise& noise) const {
  // Times τ = k − next (= t' − d from the moments' origin), so that the level at τ = 0 is the
  // prediction.
  gather();
  const double U = std::max(noise.part_scatter, 0.0);
  const double v = std::max(noise.reading, 0.0);
  const double d = next - t_origin_;
  FitSums f;
  const auto add = [&](const Moments& m, double w) {
    const double tau = m.t - d * m.n;
    const double tau_tau = m.tt - 2.0 * d * m.t + d * d * m.n;
    const double y = m.y + y_origin_ * m.n;
    const double tau_y = (m.ty - d * m.y) + y_origin_ * tau;
    f.S0 += w * m.n, f.S1 += w * tau, f.S2 += w * tau_tau, f.Y0 += w * y, f.Y1 += w * tau_y;
  };
  // Each unit's weight 1 / max(U + v/N, floor), two units at a time.
  const std::size_t count = units_.size();
  std::size_t i = 0;
  for (; i + 1 < count; i += 2) {
    const Unit& a = units_[i];
    const Unit& b = units_[i + 1];
    const Lanes vk{reading_variance(a, v, earlier_), reading_variance(b, v, earlier_)};
    const Lanes N{static_cast<double>(a.readings), static_cast<double>(b.readings)};
    const Lanes w = Lanes{1.0, 1.0} / floored(Lanes{U, U} + vk / N, variance_floor);
    add(a.m, w[0]);
    add(b.m, w[1]);
  }
  if (i < count) {
    const Unit& u = units_[i];
    add(u.m, 1.0 / std::max(U + reading_variance(u, v, earlier_) / u.readings, variance_floor));
  }
  return f;
}

NoiseLikelihood::Prediction NoiseLikelihood::solve(const FitSums& sums, double next, double level_prior,
                                                   double drift_prior, bool evidence) const {
  const double S0 = sums.S0, S1 = sums.S1, S2 = sums.S2, Y0 = sums.Y0, Y1 = sums.Y1;
  const double level_information = level_prior > 0.0 ? 1.0 / level_prior : 1.0 / variance_floor;
  const double tau_prior = 1.0 - next;  // the level prior is at cycle 1
  Prediction p;
  const auto constant_level = [&] {
    // No drift: the level is a constant; its information is the prior's plus the cycles'.
    const double information = S0 + level_information;
    p.level = Y0 / information;
    p.variance = 1.0 / information;
    if (evidence) p.log_evidence = 0.5 * (p.level * Y0 - std::log(information) + std::log(level_information));
    return p;
  };
  if (!(drift_prior > 0.0)) return constant_level();
  const double A00 = S0 + level_information;
  const double A01 = S1 + level_information * tau_prior;
  const double A11 =
      S2 + level_information * tau_prior * tau_prior + (std::isinf(drift_prior) ? 0.0 : 1.0 / drift_prior);
  const double det = A00 * A11 - A01 * A01;
  // Too few cycles to tell a drift (diffuse drift, one cycle): the constant level.
  if (!(det > 0.0)) return constant_level();
  p.variance = A11 / det;
  p.drift_variance = A00 / det;
  p.covariance = -A01 / det;
  p.level = p.variance * Y0 + p.covariance * Y1;
  p.drift = p.covariance * Y0 + p.drift_variance * Y1;
  if (!evidence) return p;
  // ½ Yᵀ A⁻¹ Y − ½ log det A + ½ log det Λ, Λ the priors' information (det Λ = L / σ_b²).
  p.log_evidence = std::isinf(drift_prior) ? -std::numeric_limits<double>::infinity()
                                           : 0.5 * (p.level * Y0 + p.drift * Y1 - std::log(det) +
                                                    std::log(level_information) - std::log(drift_prior));
  return p;
}

NoiseLikelihood::Averaged NoiseLikelihood::predict_over_drifts(double next, const ChannelNoise& noise,
                                                               std::optional<double> level_prior,
                                                               std::optional<double> drift_prior) const {
  const double scale = std::max(noise.part_scatter + noise.reading, variance_floor);
  // 10^−8, 10^−7.5 … 10^−1, computed once (by the same std::pow, so the same numbers).
  static const std::array<double, drift_models> drift_grid = [] {
    std::array<double, drift_models> grid{};
    for (int i = 0; i < drift_models; ++i) grid[static_cast<std::size_t>(i)] = std::pow(10.0, -8.0 + 0.5 * i);
    return grid;
  }();
  std::array<Prediction, drift_models + 1> models;
  std::array<double, drift_models + 1> reported{};
  std::array<double, drift_models + 1> weight{};
  double best = -std::numeric_limits<double>::infinity();
  // The fit's sums are the same under every prior: computed once (and once more for the level's
  // test when it is asked of another cycle than `next`).
  const FitSums sums = fit_sums(next, noise);
  const double test_next = held_ > 0 ? held(held_ - 1).cycle + 1.0 : next;
  const FitSums test_sums = test_next == next ? sums : fit_sums(test_next, noise);
  const double level_freedom = held_ > 0 ? noise_freedom(noise, 1) : 0.0;
  const double line_freedom = held_ > 0 ? noise_freedom(noise, 2) : 0.0;
  // A given drift prior (the oracle's) is the one model, of weight 1.
  const int count = drift_prior ? 1 : drift_models + 1;
  for (int i = 0; i < count; ++i) {
    const double drift = drift_prior ? *drift_prior
                         : i == 0    ? 0.0
                                     : scale * drift_grid[static_cast<std::size_t>(i - 1)];
    const double level =
        level_prior ? *level_prior
        : held_ < 1 ? 0.0
                    : level_test(test_sums, test_next, drift > 0.0 ? line_freedom : level_freedom, drift);
    Prediction& model = models[static_cast<std::size_t>(i)];
    model = solve(sums, next, level, drift);
    reported[static_cast<std::size_t>(i)] =
        !level_prior && !(level > 0.0) ? solve(sums, next, diffuse_level_variance, drift, false).variance
                                       : model.variance;
    const double prior = drift_prior ? 1.0
                         : i == 0    ? 1.0 - drift_model_weight
                                     : drift_model_weight / drift_models;
    weight[static_cast<std::size_t>(i)] = model.log_evidence + std::log(prior);
    best = std::max(best, weight[static_cast<std::size_t>(i)]);
  }
  double total = 0.0;
  const auto used = static_cast<std::size_t>(count);
  for (std::size_t i = 0; i < used; ++i) weight[i] = std::exp(weight[i] - best), total += weight[i];
  if (!std::isfinite(best) || !(total > 0.0) || !std::isfinite(total)) {
    // No evidence to weight by (a degenerate fit): the no-drift model alone.
    weight.fill(0.0);
    weight[0] = total = 1.0;
    best = models[0].log_evidence;
  }
  Averaged a;
  Prediction& p = a.prediction;
  for (std::size_t i = 0; i < used; ++i) {
    weight[i] /= total;
    if (weight[i] > 0.0) p.level += weight[i] * models[i].level, p.drift += weight[i] * models[i].drift;
  }
  for (std::size_t i = 0; i < used; ++i) {
    if (!(weight[i] > 0.0)) continue;  // a model of no weight adds nothing, not even 0 · ∞
    const double level = models[i].level - p.level, drift = models[i].drift - p.drift;
    p.variance += weight[i] * (models[i].variance + level * level);
    p.drift_variance += weight[i] * (models[i].drift_variance + drift * drift);
    p.covariance += weight[i] * (models[i].covariance + level * drift);
    a.reported_variance += weight[i] * (reported[i] + level * level);
  }
  p.log_evidence = best + std::log(total);
  a.no_drift_weight = drift_prior ? (*drift_prior > 0.0 ? 0.0 : 1.0) : weight[0];
  return a;
}

double NoiseLikelihood::level_prior_variance(const ChannelNoise& noise, double drift_prior) const {
  if (held_ < 1) return 0.0;
  const double next = held(held_ - 1).cycle + 1.0;
  return level_test(fit_sums(next, noise), next, noise_freedom(noise, drift_prior > 0.0 ? 2 : 1),
                    drift_prior);
}

double NoiseLikelihood::level_test(const FitSums& sums, double next, double freedom,
                                   double drift_prior) const {
  const Prediction fit = solve(sums, next, 1.0 / variance_floor, drift_prior, false);
  // The level at cycle 1, where the taught value stands.
  const double tau = 1.0 - next;
  const double level = fit.level + fit.drift * tau;
  const double variance = fit.variance + 2.0 * tau * fit.covariance + tau * tau * fit.drift_variance;
  const double squared = level * level;
  const double t_squared = variance > 0.0 ? squared / variance : 0.0;
  if (normal_equivalent(t_squared, freedom) <= sequential_threshold(level_test_growth, held_)) return 0.0;
  return std::max(squared - variance, 0.0);
}

}  // namespace slp

namespace slp {

double NoiseLikelihood::noise_freedom(const ChannelNoise& noise, int fitted) const {
  // Satterthwaite's degrees of freedom of the cycle means' variance U + v/N̄ in the balanced
  // one-way model: estimated from the cycles' means about the line (n − fitted) where U dominates,
  // from every reading's squares too (Σ(N_k − 1) more) where v/N̄ does (where Û is 0 the estimate
  // pools them); in between in proportion to v/N̄'s share.
  gather();
  double cycles = 0.0, readings = 0.0;
  for (const Unit& u : units_) cycles += u.m.n, readings += u.m.n * u.readings;
  if (cycles <= 0.0) return 1.0;
  const double per_cycle = readings / cycles;
  const double U = std::max(noise.part_scatter, 0.0);
  const double v = std::max(noise.reading, 0.0) / per_cycle;
  const double share = U + v > 0.0 ? v / (U + v) : 1.0;
  return std::max(cycles - fitted, 0.0) + share * (readings - cycles);
}

}  // namespace slp
