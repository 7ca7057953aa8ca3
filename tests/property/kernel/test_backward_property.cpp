// SPDX-License-Identifier: Apache-2.0
// Backward (projection) operators: points that satisfy the relation are never
// removed. For z = f(x, y): draw boxes [x], [y], draw points x0, y0 (and x1, y1)
// inside them, take [z] = f([x0], [y0]) ∪ f([x1], [y1]) computed by the kernel's
// forward operation on point intervals (which encloses the exact f(x0, y0), as the
// forward property tests show), contract, and require x0, y0, x1, y1 to survive.
// Where the tight projection is easy (add, sub, sqr, sqrt, exp, log, abs), the
// contracted box must also contain MPFI's enclosure of x ∩ f^-1(z).
#include "oracle.hpp"

namespace {

using namespace boundloc;
using namespace boundloc::prop;

/// A point inside a (non-empty) interval, finite when possible.
double pick(Gen& g, const Interval& a) {
  double lo = a.lb(), hi = a.ub();
  if (lo == -kInf) lo = hi == kInf ? -1e6 : std::min(hi, 0.0) - 1e6;
  if (hi == kInf) hi = std::max(lo, 0.0) + 1e6;
  const int k = g.irange(0, 9);
  if (k == 0) return lo;
  if (k == 1) return hi;
  double v = lo + (hi - lo) * g.uni(0.0, 1.0);
  if (!(v >= lo)) v = lo;
  if (!(v <= hi)) v = hi;
  if (!std::isfinite(hi - lo)) v = g.coin(0.5) ? lo : hi;
  return v;
}

struct Survival {
  std::string name;
  long n = 0, lost = 0, contracted = 0;
  explicit Survival(std::string s) : name(std::move(s)) {}
  ~Survival() {
    std::printf("[backward] %-6s n=%8ld lost=%ld contracted=%.3f\n", name.c_str(), n, lost,
                n ? static_cast<double>(contracted) / static_cast<double>(n) : 0.0);
  }
  template <class What>
  void keep(bool ok, What&& what) {
    if (!ok) {
      ++lost;
      if (lost <= 10) ADD_FAILURE() << name << ": removed a solution, " << what();
    }
  }
};

using Fwd2 = Interval (*)(const Interval&, const Interval&);
using Bwd2 = bool (*)(const Interval&, Interval&, Interval&);

void run_bwd2(const char* name, Fwd2 f, Bwd2 b, Profile p, long n) {
  Gen g(seed() ^ std::hash<std::string>{}(std::string("bwd") + name));
  Survival s(name);
  for (long t = 0; t < n; ++t) {
    const Interval x = g.interval(p), y = g.interval(p);
    const double x0 = pick(g, x), y0 = pick(g, y), x1 = pick(g, x), y1 = pick(g, y);
    Interval z = hull(f(Interval(x0), Interval(y0)), f(Interval(x1), Interval(y1)));
    if (g.coin(0.1)) z = hull(z, g.interval(p));
    Interval cx = x, cy = y;
    const bool ok = b(z, cx, cy);
    ++s.n;
    if (!(cx == x && cy == y)) ++s.contracted;
    // A solution exists unless f is undefined at both samples (z empty).
    const bool need0 = !f(Interval(x0), Interval(y0)).is_empty(), need1 = !f(Interval(x1), Interval(y1)).is_empty();
    auto what = [&] {
      return "z=" + str(z) + " x=" + str(x) + " y=" + str(y) + " -> " + str(cx) + " , " + str(cy) + " samples " +
             Stats::hex(x0) + "," + Stats::hex(y0) + " " + Stats::hex(x1) + "," + Stats::hex(y1);
    };
    if (need0) s.keep(ok && cx.contains(x0) && cy.contains(y0), what);
    if (need1) s.keep(ok && cx.contains(x1) && cy.contains(y1), what);
    if (s.lost > 50) break;
  }
  EXPECT_EQ(s.lost, 0);
}

Interval f_add(const Interval& a, const Interval& b) { return a + b; }
Interval f_sub(const Interval& a, const Interval& b) { return a - b; }
Interval f_mul(const Interval& a, const Interval& b) { return a * b; }
Interval f_div(const Interval& a, const Interval& b) { return a / b; }
Interval f_atan2(const Interval& a, const Interval& b) { return atan2(a, b); }
bool b_add(const Interval& z, Interval& x, Interval& y) { return bwd_add(z, x, y); }
bool b_sub(const Interval& z, Interval& x, Interval& y) { return bwd_sub(z, x, y); }
bool b_mul(const Interval& z, Interval& x, Interval& y) { return bwd_mul(z, x, y); }
bool b_div(const Interval& z, Interval& x, Interval& y) { return bwd_div(z, x, y); }
bool b_atan2(const Interval& z, Interval& y, Interval& x) {
  Interval th = z;
  return bwd_atan2(th, y, x);
}

TEST(KernelBackward, Add) { run_bwd2("add", f_add, b_add, Profile::General, count(200000)); }
TEST(KernelBackward, Sub) { run_bwd2("sub", f_sub, b_sub, Profile::General, count(200000)); }
TEST(KernelBackward, Mul) { run_bwd2("mul", f_mul, b_mul, Profile::General, count(200000)); }
TEST(KernelBackward, Div) { run_bwd2("div", f_div, b_div, Profile::General, count(200000)); }
TEST(KernelBackward, Atan2) { run_bwd2("atan2", f_atan2, b_atan2, Profile::General, count(200000)); }

// Unary relations z = f(x).
using Fwd1 = Interval (*)(const Interval&);
using Bwd1 = bool (*)(const Interval&, Interval&);
using Tight = Oracle (*)(const Interval& z, const Interval& x);  // enclosure of x ∩ f^-1(z), or nullptr

void run_bwd1(const char* name, Fwd1 f, Bwd1 b, Profile p, long n, Tight tight = nullptr) {
  Gen g(seed() ^ std::hash<std::string>{}(std::string("bwd1") + name));
  Survival s(name);
  Stats st(std::string(name) + "^-1");
  for (long t = 0; t < n; ++t) {
    const Interval x = g.interval(p);
    const double x0 = pick(g, x), x1 = pick(g, x);
    Interval z = hull(f(Interval(x0)), f(Interval(x1)));
    if (g.coin(0.1)) z = hull(z, g.interval(p));
    if (g.coin(0.05)) z = g.interval(p);  // unrelated z: no sample to keep, tight check only
    Interval cx = x;
    const bool ok = b(z, cx);
    ++s.n;
    if (!(cx == x)) ++s.contracted;
    auto what = [&] { return "z=" + str(z) + " x=" + str(x) + " -> " + str(cx); };
    for (double v : {x0, x1}) {
      // v is a solution when the exact f(v) lies in z; the kernel's f([v]) encloses
      // it, so survival is required whenever that (non-empty) enclosure is inside z.
      const Interval fv = f(Interval(v));
      if (!fv.is_empty() && fv.is_subset(z))
        s.keep(ok && cx.contains(v), [&] { return what() + " sample " + Stats::hex(v); });
    }
    if (tight) st.check(cx, tight(z, x), what);
    if (s.lost > 50 || st.failures() > 50) break;
  }
  EXPECT_EQ(s.lost, 0);
  EXPECT_EQ(st.failures(), 0);
}

Interval u_sqr(const Interval& a) { return sqr(a); }
Interval u_sqrt(const Interval& a) { return sqrt(a); }
Interval u_abs(const Interval& a) { return abs(a); }
Interval u_exp(const Interval& a) { return exp(a); }
Interval u_log(const Interval& a) { return log(a); }
Interval u_sin(const Interval& a) { return sin(a); }
Interval u_cos(const Interval& a) { return cos(a); }
Interval u_tan(const Interval& a) { return tan(a); }
Interval u_atan(const Interval& a) { return atan(a); }
Interval u_neg(const Interval& a) { return -a; }
template <int N>
Interval u_pow(const Interval& a) {
  return pow(a, N);
}
bool v_sqr(const Interval& z, Interval& x) { return bwd_sqr(z, x); }
bool v_sqrt(const Interval& z, Interval& x) { return bwd_sqrt(z, x); }
bool v_abs(const Interval& z, Interval& x) { return bwd_abs(z, x); }
bool v_exp(const Interval& z, Interval& x) { return bwd_exp(z, x); }
bool v_log(const Interval& z, Interval& x) { return bwd_log(z, x); }
bool v_sin(const Interval& z, Interval& x) { return bwd_sin(z, x); }
bool v_cos(const Interval& z, Interval& x) { return bwd_cos(z, x); }
bool v_tan(const Interval& z, Interval& x) { return bwd_tan(z, x); }
bool v_atan(const Interval& z, Interval& x) { return bwd_atan(z, x); }
bool v_neg(const Interval& z, Interval& x) { return bwd_neg(z, x); }
template <int N>
bool v_pow(const Interval& z, Interval& x) {
  return bwd_pow(z, x, N);
}

/// Hull of x ∩ (r ∪ -r), r = MPFI sqrt(z ∩ [0, inf)).
Oracle t_sqr(const Interval& z, const Interval& x) {
  const Interval zz = intersect(z, Interval(0.0, kInf));
  if (zz.is_empty()) return Oracle::none();
  Mi a(zz), r;
  mpfi_sqrt(r.v, a.v);
  const Oracle o = Oracle::of(r);
  const Interval pos = intersect(x, Interval(o.lo, o.hi)), neg = intersect(x, Interval(-o.hi, -o.lo));
  const Interval h = hull(pos, neg);
  return h.is_empty() ? Oracle::none() : Oracle::of(h.lb(), h.ub());
}
Oracle t_sqrt(const Interval& z, const Interval& x) {  // x ∩ sqr(z ∩ [0, inf))
  const Interval zz = intersect(z, Interval(0.0, kInf));
  if (zz.is_empty()) return Oracle::none();
  Mi a(zz), r;
  mpfi_sqr(r.v, a.v);
  const Oracle o = Oracle::of(r);
  const Interval h = intersect(x, Interval(o.lo, o.hi));
  return h.is_empty() ? Oracle::none() : Oracle::of(h.lb(), h.ub());
}
Oracle t_exp(const Interval& z, const Interval& x) {  // x ∩ log(z ∩ (0, inf))
  const Interval zz = intersect(z, Interval(0.0, kInf));
  if (zz.is_empty() || zz.ub() == 0.0) return Oracle::none();
  Mi a(zz), r;
  mpfi_log(r.v, a.v);
  const Oracle o = Oracle::of(r);
  const Interval h = intersect(x, Interval(o.lo, o.hi));
  return h.is_empty() ? Oracle::none() : Oracle::of(h.lb(), h.ub());
}
Oracle t_log(const Interval& z, const Interval& x) {  // x ∩ exp(z), x > 0
  Mi a(z), r;
  mpfi_exp(r.v, a.v);
  const Oracle o = Oracle::of(r);
  const Interval h = intersect(intersect(x, Interval(o.lo, o.hi)), Interval(0.0, kInf));
  if (h.is_empty() || h.ub() == 0.0) return Oracle::none();
  return Oracle::of(h.lb(), h.ub());
}

TEST(KernelBackward, Neg) { run_bwd1("neg", u_neg, v_neg, Profile::General, count(200000)); }
TEST(KernelBackward, Sqr) { run_bwd1("sqr", u_sqr, v_sqr, Profile::General, count(200000), t_sqr); }
TEST(KernelBackward, Sqrt) { run_bwd1("sqrt", u_sqrt, v_sqrt, Profile::Positive, count(200000), t_sqrt); }
TEST(KernelBackward, Abs) { run_bwd1("abs", u_abs, v_abs, Profile::General, count(200000)); }
TEST(KernelBackward, Exp) { run_bwd1("exp", u_exp, v_exp, Profile::Exp, count(120000), t_exp); }
TEST(KernelBackward, Log) { run_bwd1("log", u_log, v_log, Profile::Positive, count(120000), t_log); }
TEST(KernelBackward, Sin) { run_bwd1("sin", u_sin, v_sin, Profile::Trig, count(200000)); }
TEST(KernelBackward, Cos) { run_bwd1("cos", u_cos, v_cos, Profile::Trig, count(200000)); }
TEST(KernelBackward, Tan) { run_bwd1("tan", u_tan, v_tan, Profile::Trig, count(200000)); }
TEST(KernelBackward, Atan) { run_bwd1("atan", u_atan, v_atan, Profile::General, count(200000)); }
TEST(KernelBackward, Pow) {
  run_bwd1("pow2", u_pow<2>, v_pow<2>, Profile::General, count(100000));
  run_bwd1("pow3", u_pow<3>, v_pow<3>, Profile::General, count(100000));
  run_bwd1("pow4", u_pow<4>, v_pow<4>, Profile::General, count(100000));
  run_bwd1("pow7", u_pow<7>, v_pow<7>, Profile::General, count(100000));
  run_bwd1("pow-1", u_pow<-1>, v_pow<-1>, Profile::General, count(100000));
  run_bwd1("pow-2", u_pow<-2>, v_pow<-2>, Profile::General, count(100000));
  run_bwd1("pow-3", u_pow<-3>, v_pow<-3>, Profile::General, count(100000));
  run_bwd1("pow0", u_pow<0>, v_pow<0>, Profile::General, count(50000));
}

// mul_rev and div_to_pair: {v in x : v * b in c for some b}; sample v, b.
TEST(KernelBackward, MulRevAndPairs) {
  Gen g(seed() ^ 0x3e7u);
  Survival s("mulrev");
  for (long t = 0; t < count(200000); ++t) {
    const Interval x = g.interval(Profile::General), b = g.interval(Profile::General);
    const double v = pick(g, x), bv = pick(g, b);
    const Interval c = hull(Interval(v) * Interval(bv), g.coin(0.2) ? g.interval(Profile::General) : Interval::empty());
    ++s.n;
    const Interval r = mul_rev(b, c, x);
    if (!(r == x)) ++s.contracted;
    s.keep(r.contains(v),
           [&] { return "mul_rev b=" + str(b) + " c=" + str(c) + " x=" + str(x) + " v=" + Stats::hex(v); });
    Interval r1, r2;
    mul_rev_to_pair(b, c, r1, r2);
    s.keep(r1.contains(v) || r2.contains(v), [&] { return "mul_rev_to_pair b=" + str(b) + " c=" + str(c); });
    if (bv != 0.0) {
      div_to_pair(c, b, r1, r2);
      s.keep(r1.contains(v) || r2.contains(v), [&] { return "div_to_pair c=" + str(c) + " b=" + str(b); });
    }
    if (s.lost > 50) break;
  }
  EXPECT_EQ(s.lost, 0);
}

}  // namespace

// ------------------------------------------------------- libm error on this host
// The widening rnd::kLibmUlps rests on glibc's documented maximum errors; measure
// the actual error of the C library here against correctly rounded MPFR (in ulps of
// the result, as a fraction) and require it to stay below the margin.
namespace {

using boundloc::prop::Gen;
using boundloc::prop::Profile;

double ulp_error(double got, mpfr_srcptr exact) {
  // |got - exact| / ulp(exact), ulp taken at the double nearest exact.
  mpfr_t d;
  mpfr_init2(d, 256);
  mpfr_sub_d(d, exact, got, MPFR_RNDN);
  mpfr_abs(d, d, MPFR_RNDN);
  const double near = mpfr_get_d(exact, MPFR_RNDN);
  const double u = std::isinf(near) ? 0.0 : std::nextafter(std::fabs(near), INFINITY) - std::fabs(near);
  double e = 0.0;
  if (u > 0.0) {
    mpfr_div_d(d, d, u, MPFR_RNDN);  // in MPFR: a tiny |got - exact| must not round up to denorm_min
    e = mpfr_get_d(d, MPFR_RNDN);
  }
  mpfr_clear(d);
  return e;
}

using Mf = int (*)(mpfr_ptr, mpfr_srcptr, mpfr_rnd_t);
double max_err(const char* name, double (*f)(double), Mf mf, Profile p, long n, std::uint64_t s) {
  Gen g(s);
  mpfr_t x, y;
  mpfr_init2(x, 53);
  mpfr_init2(y, 256);
  double worst = 0.0, at = 0.0;
  for (long i = 0; i < n; ++i) {
    const double v = g.value(p, false);
    const double r = f(v);
    if (std::isnan(r) || std::isinf(r)) continue;
    mpfr_set_d(x, v, MPFR_RNDN);
    mf(y, x, MPFR_RNDN);
    const double e = ulp_error(r, y);
    if (e > worst) {
      worst = e;
      at = v;
    }
  }
  mpfr_clears(x, y, static_cast<mpfr_ptr>(nullptr));
  std::printf("[libm] %-5s max error %.3f ulp (at %a) over %ld inputs\n", name, worst, at, n);
  return worst;
}

TEST(LibmErrors, BelowTheKernelMargin) {
  const long n = boundloc::prop::count(100000);
  const double m = boundloc::rnd::kLibmUlps;
  const std::uint64_t s = boundloc::prop::seed();
  EXPECT_LT(max_err(
                "exp", [](double v) { return std::exp(v); }, mpfr_exp, Profile::Exp, n, s + 1),
            m);
  EXPECT_LT(max_err(
                "log", [](double v) { return std::log(v); }, mpfr_log, Profile::Positive, n, s + 2),
            m);
  EXPECT_LT(max_err(
                "sin", [](double v) { return std::sin(v); }, mpfr_sin, Profile::Trig, n, s + 3),
            m);
  EXPECT_LT(max_err(
                "cos", [](double v) { return std::cos(v); }, mpfr_cos, Profile::Trig, n, s + 4),
            m);
  EXPECT_LT(max_err(
                "tan", [](double v) { return std::tan(v); }, mpfr_tan, Profile::Trig, n, s + 5),
            m);
  EXPECT_LT(max_err(
                "asin", [](double v) { return std::asin(v); }, mpfr_asin, Profile::Unit, n, s + 6),
            m);
  EXPECT_LT(max_err(
                "acos", [](double v) { return std::acos(v); }, mpfr_acos, Profile::Unit, n, s + 7),
            m);
  EXPECT_LT(max_err(
                "atan", [](double v) { return std::atan(v); }, mpfr_atan, Profile::General, n, s + 8),
            m);
  // atan2 over random pairs
  Gen g(s + 9);
  mpfr_t a, b, y;
  mpfr_inits2(53, a, b, static_cast<mpfr_ptr>(nullptr));
  mpfr_init2(y, 256);
  double worst = 0.0;
  for (long i = 0; i < n; ++i) {
    const double yv = g.value(Profile::General, false), xv = g.value(Profile::General, false);
    mpfr_set_d(a, yv, MPFR_RNDN);
    mpfr_set_d(b, xv, MPFR_RNDN);
    mpfr_atan2(y, a, b, MPFR_RNDN);
    worst = std::max(worst, ulp_error(std::atan2(yv, xv), y));
  }
  mpfr_clears(a, b, y, static_cast<mpfr_ptr>(nullptr));
  std::printf("[libm] atan2 max error %.3f ulp over %ld inputs\n", worst, n);
  EXPECT_LT(worst, m);
}

}  // namespace
